#pragma once
// The report of `semex experiment`: reads the run directories <root>/runs/<method>/seed_<S>/
// that `semex run` wrote (metrics.csv, summary.json), aggregates them per method over seeds
// and writes experiment.md, CSV tables and coverage / entropy plots. The tables: time per
// iteration (mean, and the median and p99 of planning over every iteration), information
// gain and occupied voxels per iteration (the paper's Tables IV and V), final coverage of the
// ground-truth and of the observable surface, and the iterations, path length and simulated
// time to the targets on the observable surface (95 % of the vessel, 90 % of the total), the
// path also as a multiple of a hand-made survey's (L*) when one is given. Separate from the
// process handling so that it can be tested on hand-made run directories.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semex/core/sample_statistics.hpp"

namespace semex::app {

// metrics.csv of one run, by column. Every value is a double ("nan" allowed). Columns beyond
// the contract (a writer may add some, e.g. a text `action`) read as NaN where they hold text.
struct MetricsTable {
  std::filesystem::path file;
  std::vector<std::string> names;            // header order
  std::vector<std::vector<double>> columns;  // columns[c][row]

  [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  [[nodiscard]] const std::vector<double>* find(std::string_view name) const;
  // Throws IoError naming the file when the column is missing.
  [[nodiscard]] const std::vector<double>& column(std::string_view name) const;
  // The class names of the per-class columns `<prefix><class>` (e.g. "coverage_"), in header
  // order, without "<prefix>total".
  [[nodiscard]] std::vector<std::string> classes_of(std::string_view prefix) const;
};

// Columns every metrics.csv must have (the contract with `semex run`).
[[nodiscard]] const std::vector<std::string>& required_metrics_columns();

// Reads metrics.csv. Throws IoError naming the file (and the 1-based line) when it cannot be
// read, lacks a required column, repeats a column, or has a row with the wrong number of
// fields, a contract column's field that is not a number, or an iteration that is not a whole
// number above the previous row's.
[[nodiscard]] MetricsTable read_metrics_csv(const std::filesystem::path& file);

// Where a run is: <root>/runs/<method>/seed_<seed>/.
struct RunLocation {
  std::string method;
  std::uint64_t seed = 0;
  std::filesystem::path dir;
};

[[nodiscard]] std::filesystem::path run_directory(const std::filesystem::path& root,
                                                  std::string_view method, std::uint64_t seed);

// The run directories under each root's runs/ (method folders, then seed_<S> folders; other
// names are ignored), sorted by method then seed. A (method, seed) found under several roots
// is taken from the first root where it is complete (else the first where it is found).
[[nodiscard]] std::vector<RunLocation> find_runs(const std::vector<std::filesystem::path>& roots);

// Why a run directory does not count (yet): nullopt when complete, i.e. summary.json exists,
// is JSON, and its termination is not "stopped" (an interrupted run is redone on resume).
[[nodiscard]] std::optional<std::string> run_incomplete_reason(const std::filesystem::path& dir);

// One complete run, read.
struct RunData {
  RunLocation where;
  MetricsTable metrics;
  std::string termination;  // summary.json
  double iterations = 0.0;
  double path_length_m = 0.0;
  std::map<std::string, double> final_coverage;  // summary.json coverage{}
  double final_coverage_total = 0.0;
  // summary.json coverage_observable{} and coverage_observable_total (NaN: a run written
  // before they existed).
  std::map<std::string, double> final_coverage_observable;
  double final_coverage_observable_total = std::numeric_limits<double>::quiet_NaN();
};

// Reads metrics.csv and summary.json of a complete run. Throws IoError naming the file (and
// key or line) on anything malformed or missing.
[[nodiscard]] RunData load_run(const RunLocation& where);

struct Stat {
  double mean = 0.0;
  double std = 0.0;   // sample standard deviation (n - 1); NaN for fewer than two values
  std::size_t n = 0;  // finite values it is computed from (mean is NaN when 0)
};
// Over the finite values; NaNs (missing data) are left out.
[[nodiscard]] Stat mean_and_std(const std::vector<double>& values);
// Median and percentiles of the finite values, NaN if none: the core's rule (linear
// interpolation between the closest ranks), named here for the report's readers.
using semex::median_of;
using semex::percentile_of;

struct ReportOptions {
  // The targets are on the observable coverage (of the voxels some allowed pose sees), where
  // 1.0 is a complete inspection: coverage_observable_<target_class> >= target_class_fraction
  // and coverage_observable_total >= target_total_fraction.
  std::string target_class = "vessel";
  double target_class_fraction = 0.95;
  double target_total_fraction = 0.90;
  // The yardstick L*: the path length (m) at which a hand-made survey first reaches the class
  // target. When set, each method's median path to the class target is also given as a
  // multiple of it.
  std::optional<double> reference_path_m;
  // The iterations each run was given (`semex experiment --iterations`). A seed that does not
  // reach a target counts as its run's cap: a run that ran out (termination "iterations") has
  // its own; one that ended early without reaching it (complete, stuck) takes this value, or,
  // when unset, the most iterations among the report's runs that ran out.
  std::optional<double> iteration_cap;
  // Methods in this order come first in every table and keep their plot colours; others
  // follow alphabetically.
  std::vector<std::string> method_order;
};

// Where a run first reaches a coverage target: the first metrics row at or above it.
struct TargetCrossing {
  bool measured = false;            // the run has the target's column (older runs lack it)
  std::optional<double> iteration;  // nullopt: never reached
  double path_length_m = std::numeric_limits<double>::quiet_NaN();  // at that row
  double sim_time_s = std::numeric_limits<double>::quiet_NaN();     // at that row
};

// A target over a method's runs.
struct TargetResult {
  std::size_t runs = 0;     // runs that measure it
  std::size_t reached = 0;  // of those, the ones that reach it
  // Over the runs that measure it, a run that does not reach it counting as its iteration cap.
  double median_iterations = std::numeric_limits<double>::quiet_NaN();
  // Over the runs that reach it; NaN when none does.
  double median_path_m = std::numeric_limits<double>::quiet_NaN();
  double median_sim_time_s = std::numeric_limits<double>::quiet_NaN();
  // median_path_m / ReportOptions::reference_path_m; NaN without a reference, and for the
  // total target, which the yardstick does not measure.
  double path_over_reference = std::numeric_limits<double>::quiet_NaN();
};

// The numbers of one run that the tables aggregate.
struct RunScalars {
  std::uint64_t seed = 0;
  std::string termination;
  double iterations = 0.0;
  double path_length_m = 0.0;
  double planning_ms = 0.0;      // mean over iterations >= 1
  double mapping_ms = 0.0;       // mean over iterations >= 1
  double view_gain = 0.0;        // mean over iterations >= 1
  double occupied_total = 0.0;   // mean over all rows (iteration 0 included: a real map state)
  std::vector<double> occupied;  // per report class
  std::vector<double> coverage;  // final, per report class (summary.json)
  double coverage_total = 0.0;
  std::vector<double> coverage_observable;  // final, of the observable surface, per class
  double coverage_observable_total = 0.0;
  double iteration_cap = 0.0;  // what a target it does not reach counts as
  TargetCrossing class_target, total_target;
};

// Mean, min and max over the runs that have this iteration (runs end at different points).
struct CurvePoint {
  double iteration = 0.0;
  std::size_t runs = 0;
  double mean = 0.0, min = 0.0, max = 0.0;
};

struct MethodResult {
  std::string name;
  std::vector<RunScalars> runs;
  Stat planning_ms, mapping_ms, view_gain, occupied_total, coverage_total;
  std::vector<Stat> occupied, coverage;  // per report class
  Stat coverage_observable_total;
  std::vector<Stat> coverage_observable;  // per report class
  // planning_ms over every iteration >= 1 of every run: the per-iteration budget is about the
  // tail of single iterations, which the per-run means hide.
  double planning_ms_median = std::numeric_limits<double>::quiet_NaN();
  double planning_ms_p99 = std::numeric_limits<double>::quiet_NaN();
  TargetResult class_target, total_target;
  std::map<std::string, std::size_t> terminations;
  // Keyed by metrics column: coverage_<class>, coverage_total, entropy_total.
  std::map<std::string, std::vector<CurvePoint>> curves;
};

// A run that is not in the tables, and why (incomplete, unreadable, failed).
struct RunIssue {
  RunLocation where;
  std::string problem;
  bool is_failure = false;  // failed or unreadable (the experiment exits non-zero); not
                            // merely incomplete
};

struct ExperimentReport {
  std::vector<std::string> classes;  // from the first run's metrics.csv header
  ReportOptions options;             // iteration_cap filled in from the runs when it was not given
  std::vector<MethodResult> methods;
  std::vector<RunIssue> issues;
  [[nodiscard]] bool has_failures() const;
};

// The first row where the column reaches `fraction`; not measured when the run lacks it.
[[nodiscard]] TargetCrossing first_crossing(const MetricsTable& metrics, std::string_view column,
                                            double fraction);

// ReportOptions::iteration_cap, or when unset the most iterations among the runs that ran out
// (termination "iterations"); nullopt when neither says.
[[nodiscard]] std::optional<double> experiment_iteration_cap(const std::vector<RunData>& runs,
                                                             const ReportOptions& options);

[[nodiscard]] RunScalars run_scalars(const RunData& run, const std::vector<std::string>& classes,
                                     const ReportOptions& options);

// Aggregates complete runs per method.
[[nodiscard]] ExperimentReport aggregate_runs(const std::vector<RunData>& runs,
                                              const ReportOptions& options);

// find_runs + load_run + aggregate_runs: incomplete runs and runs that cannot be read become
// issues (with the reason) instead of stopping the report.
[[nodiscard]] ExperimentReport collect_experiment(const std::vector<std::filesystem::path>& roots,
                                                  const ReportOptions& options);

// Adds (or replaces, for the same run directory) an issue.
void add_issue(ExperimentReport& report, RunIssue issue);

[[nodiscard]] std::string experiment_markdown(const ExperimentReport& report);

// Writes, atomically, into `out`: experiment.md, runs.csv (one row per run), timing.csv,
// gain.csv, occupancy.csv, coverage.csv, target_coverage.csv (one row per method and target:
// method, target, reached, runs, median_iterations, median_path_m, median_sim_time_s,
// path_over_reference), curves.csv (method, metric, iteration, runs, mean, min, max) and the plots
// coverage_<class>.png, coverage_total.png, entropy.png. Throws IoError naming the file.
void write_experiment_report(const std::filesystem::path& out, const ExperimentReport& report);

}  // namespace semex::app
