// The experiment report, part one: reading the runs (summary.json, metrics.csv, the run
// directories).

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "pipeline/app/experiment_report.hpp"
#include "pipeline/app/experiment_report_detail.hpp"
#include "pipeline/app/output_set.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"
#include "semex/core/text_trim.hpp"

namespace semex::app {

using experiment_detail::kNan;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::string_view kSeedPrefix = "seed_";

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, "cannot open for reading");
  std::string text{std::istreambuf_iterator<char>(in), {}};
  if (in.bad()) throw IoError(file, "read failed");
  return text;
}

// --- summary.json ----------------------------------------------------------------------------

json read_json(const fs::path& file) {
  try {
    return json::parse(read_text(file));
  } catch (const json::exception& e) {
    throw IoError(file, std::string("not valid JSON: ") + e.what());
  }
}

const json& require_key(const json& doc, const fs::path& file, const std::string& key) {
  if (!doc.is_object() || !doc.contains(key)) throw IoError(file, "missing key '" + key + "'");
  return doc.at(key);
}

// JSON has no NaN: a writer may store a missing number as null.
double number_at(const json& doc, const fs::path& file, const std::string& key) {
  const json& v = require_key(doc, file, key);
  if (v.is_null()) return kNan;
  if (!v.is_number()) throw IoError(file, "key '" + key + "' must be a number");
  return v.get<double>();
}

}  // namespace

// --- metrics.csv ------------------------------------------------------------------------------

const std::vector<double>* MetricsTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return &columns[i];
  }
  return nullptr;
}

const std::vector<double>& MetricsTable::column(std::string_view name) const {
  const std::vector<double>* c = find(name);
  if (c == nullptr) throw IoError(file, "has no column '" + std::string(name) + "'");
  return *c;
}

std::vector<std::string> MetricsTable::classes_of(std::string_view prefix) const {
  std::vector<std::string> classes;
  // coverage_observable_<class> is another measure, not a class named observable_<class>.
  const std::string observable = std::string(prefix) + "observable_";
  for (const std::string& name : names) {
    if (name.rfind(observable, 0) == 0) continue;
    if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0) {
      std::string cls = name.substr(prefix.size());
      if (cls != "total") classes.push_back(std::move(cls));
    }
  }
  return classes;
}

const std::vector<std::string>& required_metrics_columns() {
  static const std::vector<std::string> kRequired = {
      "iteration",      "entropy_total", "view_gain", "occupied_total",
      "coverage_total", "planning_ms",   "mapping_ms"};
  return kRequired;
}

namespace {

// The columns of the contract with `semex run` must hold numbers; a writer may add others
// (e.g. a text `action`), which read as NaN where they are not numbers.
bool is_contract_column(std::string_view name) {
  static constexpr std::array<std::string_view, 14> kNumeric = {
      "iteration",        "sim_time_s",  "path_length_m", "entropy_total", "occupancy_entropy",
      "semantic_entropy", "view_gain",   "best_gain",     "nodes",         "occupied_total",
      "coverage_total",   "planning_ms", "mapping_ms",    "frames"};
  return std::find(kNumeric.begin(), kNumeric.end(), name) != kNumeric.end() ||
         name.rfind("occupied_", 0) == 0 || name.rfind("coverage_", 0) == 0;
}

}  // namespace

MetricsTable read_metrics_csv(const fs::path& file) {
  const std::string text = read_text(file);
  MetricsTable table;
  table.file = file;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  double previous_iteration = -1.0;
  std::size_t iteration_column = 0;
  std::vector<bool> numeric;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view content = trim_whitespace(line);
    if (line_no == 1) {
      for (std::string_view field : split_at_commas(content)) {
        const std::string name(field);
        if (name.empty()) throw IoError(file, 1, "empty column name in the header");
        if (std::find(table.names.begin(), table.names.end(), name) != table.names.end()) {
          throw IoError(file, 1, "column '" + name + "' appears twice in the header");
        }
        table.names.push_back(name);
      }
      for (const std::string& required : required_metrics_columns()) {
        if (std::find(table.names.begin(), table.names.end(), required) == table.names.end()) {
          throw IoError(file, 1, "the header has no column '" + required + "'");
        }
      }
      iteration_column = static_cast<std::size_t>(
          std::find(table.names.begin(), table.names.end(), "iteration") - table.names.begin());
      table.columns.resize(table.names.size());
      for (const std::string& name : table.names) numeric.push_back(is_contract_column(name));
      continue;
    }
    if (content.empty()) continue;
    const std::vector<std::string_view> fields = split_at_commas(content);
    if (fields.size() != table.names.size()) {
      throw IoError(file, line_no,
                    "has " + std::to_string(fields.size()) + " fields, the header has " +
                        std::to_string(table.names.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::optional<double> value = parse_double(fields[c]);
      if (!value && !numeric[c]) {
        table.columns[c].push_back(kNan);
        continue;
      }
      if (!value) {
        throw IoError(
            file, line_no,
            "column '" + table.names[c] + "': '" + std::string(fields[c]) + "' is not a number");
      }
      table.columns[c].push_back(*value);
    }
    const double iteration = table.columns[iteration_column].back();
    if (!(std::isfinite(iteration) && iteration >= 0.0 && iteration == std::floor(iteration) &&
          iteration > previous_iteration)) {
      throw IoError(file, line_no,
                    "iteration '" + std::string(fields[iteration_column]) +
                        "' is not a whole number above the previous row's");
    }
    previous_iteration = iteration;
  }
  if (line_no == 0) throw IoError(file, "is empty (no header line)");
  return table;
}

// --- run directories --------------------------------------------------------------------------

fs::path run_directory(const fs::path& root, std::string_view method, std::uint64_t seed) {
  return root / "runs" / std::string(method) / (std::string(kSeedPrefix) + std::to_string(seed));
}

std::optional<std::string> run_incomplete_reason(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) return "no summary.json (not finished)";
  try {
    const json doc = read_json(summary);
    if (doc.is_object() && doc.contains("termination") && doc["termination"] == "stopped") {
      return "stopped before its end (termination \"stopped\")";
    }
    if (doc.is_object() && doc.contains("outputs_failed") && doc["outputs_failed"].is_array() &&
        !doc["outputs_failed"].empty()) {
      return "some outputs could not be written: " + doc["outputs_failed"].dump();
    }
  } catch (const IoError& e) {
    return e.what();
  }
  return std::nullopt;
}

std::vector<RunLocation> find_runs(const std::vector<fs::path>& roots) {
  std::map<std::pair<std::string, std::uint64_t>, RunLocation> found;
  std::set<std::pair<std::string, std::uint64_t>> complete;
  for (const fs::path& root : roots) {
    const fs::path runs = root / "runs";
    std::error_code ec;
    if (!fs::is_directory(runs, ec)) continue;
    for (const fs::directory_entry& method : fs::directory_iterator(runs)) {
      if (!method.is_directory()) continue;
      for (const fs::directory_entry& seed_dir : fs::directory_iterator(method.path())) {
        const std::string name = seed_dir.path().filename().string();
        if (!seed_dir.is_directory() || name.rfind(kSeedPrefix, 0) != 0) continue;
        const std::optional<long long> seed = parse_integer(name.substr(kSeedPrefix.size()));
        if (!seed || *seed < 0) continue;
        const std::pair<std::string, std::uint64_t> key{method.path().filename().string(),
                                                        static_cast<std::uint64_t>(*seed)};
        if (complete.count(key) != 0) continue;
        const bool is_complete = !run_incomplete_reason(seed_dir.path());
        if (found.count(key) != 0 && !is_complete) continue;
        found[key] = RunLocation{key.first, key.second, seed_dir.path()};
        if (is_complete) complete.insert(key);
      }
    }
  }
  std::vector<RunLocation> out;
  out.reserve(found.size());
  for (auto& [key, where] : found) out.push_back(std::move(where));
  return out;
}

RunData load_run(const RunLocation& where) {
  RunData run;
  run.where = where;
  run.metrics = read_metrics_csv(where.dir / "metrics.csv");
  const fs::path summary_file = where.dir / "summary.json";
  const json summary = read_json(summary_file);
  const json& termination = require_key(summary, summary_file, "termination");
  if (!termination.is_string()) throw IoError(summary_file, "key 'termination' must be a string");
  run.termination = termination.get<std::string>();
  run.iterations = number_at(summary, summary_file, "iterations");
  run.path_length_m = number_at(summary, summary_file, "path_length_m");
  run.final_coverage_total = number_at(summary, summary_file, "coverage_total");
  const json& coverage = require_key(summary, summary_file, "coverage");
  if (!coverage.is_object()) throw IoError(summary_file, "key 'coverage' must be an object");
  for (const auto& [cls, value] : coverage.items()) {
    if (!value.is_number() && !value.is_null()) {
      throw IoError(summary_file, "key 'coverage." + cls + "' must be a number");
    }
    run.final_coverage[cls] = value.is_null() ? kNan : value.get<double>();
  }
  // Optional: runs written before the observable ground truth existed lack them.
  if (summary.contains("coverage_observable_total")) {
    const json& total = summary["coverage_observable_total"];
    if (!total.is_number() && !total.is_null()) {
      throw IoError(summary_file, "key 'coverage_observable_total' must be a number");
    }
    run.final_coverage_observable_total = total.is_null() ? kNan : total.get<double>();
  }
  if (summary.contains("coverage_observable")) {
    const json& observable = summary["coverage_observable"];
    if (!observable.is_object()) {
      throw IoError(summary_file, "key 'coverage_observable' must be an object");
    }
    for (const auto& [cls, value] : observable.items()) {
      if (!value.is_number() && !value.is_null()) {
        throw IoError(summary_file, "key 'coverage_observable." + cls + "' must be a number");
      }
      run.final_coverage_observable[cls] = value.is_null() ? kNan : value.get<double>();
    }
  }
  return run;
}

}  // namespace semex::app
