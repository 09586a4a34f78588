#pragma once
// Hand-made run directories as `semex run` writes them (metrics.csv, summary.json), for the
// experiment report and command tests. Three classes (sky, floor, vessel) keep rows short.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "support/temp_dir.hpp"

namespace semex::test {

inline constexpr const char* kMetricsHeader =
    "iteration,sim_time_s,path_length_m,entropy_total,occupancy_entropy,semantic_entropy,"
    "view_gain,best_gain,nodes,occupied_total,occupied_sky,occupied_floor,occupied_vessel,"
    "coverage_total,coverage_sky,coverage_floor,coverage_vessel,planning_ms,mapping_ms,frames";

// The numbers of one metrics row that the report reads; the rest are filler.
struct MetricsRow {
  int iteration = 0;
  double entropy_total = 0.0;
  double view_gain = 0.0;
  double occupied_total = 0.0;
  double occupied_vessel = 0.0;
  double coverage_total = 0.0;
  double coverage_vessel = 0.0;
  double planning_ms = 0.0;
  double mapping_ms = 0.0;
};

inline std::string number(double v) {
  if (std::isnan(v)) return "nan";
  return std::to_string(v);  // fixed, 6 decimals: exact for the test values
}

inline std::string metrics_csv(const std::vector<MetricsRow>& rows) {
  std::string csv = std::string(kMetricsHeader) + "\n";
  for (const MetricsRow& r : rows) {
    csv += std::to_string(r.iteration) + ",0.5,1.0," + number(r.entropy_total) + ",1,1," +
           number(r.view_gain) + ",9,100," + number(r.occupied_total) + ",0,1," +
           number(r.occupied_vessel) + "," + number(r.coverage_total) + ",0,0.1," +
           number(r.coverage_vessel) + "," + number(r.planning_ms) + "," + number(r.mapping_ms) +
           ",4\n";
  }
  return csv;
}

// A row for the coverage targets: the observable coverage columns, and path length and sim
// time that vary by row (metrics_csv writes them constant).
struct ObservableRow {
  int iteration = 0;
  double sim_time_s = 0.0;
  double path_length_m = 0.0;
  double planning_ms = 0.0;
  double coverage_observable_vessel = 0.0;
  double coverage_observable_total = 0.0;
};

inline std::string observable_metrics_csv(const std::vector<ObservableRow>& rows) {
  std::string csv =
      std::string(kMetricsHeader) + ",coverage_observable_vessel,coverage_observable_total\n";
  for (const ObservableRow& r : rows) {
    csv += std::to_string(r.iteration) + "," + number(r.sim_time_s) + "," +
           number(r.path_length_m) + ",1,1,1,1,9,100,1,0,1,1,0.1,0,0.1,0.1," +
           number(r.planning_ms) + ",10,4," + number(r.coverage_observable_vessel) + "," +
           number(r.coverage_observable_total) + "\n";
  }
  return csv;
}

inline std::string summary_json(double coverage_vessel, double coverage_total,
                                const std::string& termination = "iterations", int iterations = 3) {
  return "{\"iterations\": " + std::to_string(iterations) + ", \"termination\": \"" + termination +
         "\", \"coverage\": {\"sky\": 0.0, \"floor\": 0.1, \"vessel\": " + number(coverage_vessel) +
         "}, \"coverage_total\": " + number(coverage_total) +
         ", \"occupied\": {\"sky\": 0, \"floor\": 1, \"vessel\": 5}, \"entropy_final\": 1.0, "
         "\"path_length_m\": 12.5, \"planning_ms_median\": 100, \"mapping_ms_median\": 150, "
         "\"seed\": 0, \"gain\": \"semantic\", \"class_weights\": [0.1, 0.1, 0.8]}\n";
}

// Writes <root>/runs/<method>/seed_<seed>/{metrics.csv, summary.json} (summary only when
// not empty) and returns the run directory.
inline std::filesystem::path write_run(const TempDir& temp, const std::string& root,
                                       const std::string& method, std::uint64_t seed,
                                       const std::string& metrics, const std::string& summary) {
  const std::string dir = root + "/runs/" + method + "/seed_" + std::to_string(seed);
  temp.write(dir + "/metrics.csv", metrics);
  if (!summary.empty()) temp.write(dir + "/summary.json", summary);
  return temp.path() / dir;
}

}  // namespace semex::test
