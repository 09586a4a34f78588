#include "pipeline/app/experiment_report.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "pipeline/app/output_set.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"
#include "semex/core/text_trim.hpp"
#include "semex/io/line_plot.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr std::string_view kSeedPrefix = "seed_";

// A CSV row's fields, split at every comma and trimmed; an empty field is kept (a missing
// value), unlike the TUM index files' fields (runs of separators, semex/io).
std::vector<std::string_view> split_csv_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim_whitespace(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, "cannot open for reading");
  std::string text{std::istreambuf_iterator<char>(in), {}};
  if (in.bad()) throw IoError(file, "read failed");
  return text;
}

bool is_finite(double v) { return std::isfinite(v); }

double mean_of_finite(const std::vector<double>& values, const std::vector<bool>& use) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (use[i] && is_finite(values[i])) {
      sum += values[i];
      ++n;
    }
  }
  return n == 0 ? kNan : sum / static_cast<double>(n);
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

// --- formatting --------------------------------------------------------------------------------

// "n/a" for a figure that is undefined (a mean of no runs, say).
std::string fixed(double v, int decimals) { return format_fixed(v, decimals, "n/a"); }

// About four significant digits, never scientific (the tables are read by people).
int decimals_for(double v) {
  if (!std::isfinite(v) || v == 0.0) return 2;
  return std::clamp(3 - static_cast<int>(std::floor(std::log10(std::abs(v)))), 0, 6);
}

std::string stat_text(const Stat& s, std::optional<int> decimals = std::nullopt) {
  if (s.n == 0) return "n/a";
  const int d = decimals.value_or(decimals_for(s.mean));
  if (!std::isfinite(s.std)) return fixed(s.mean, d);
  return fixed(s.mean, d) + " ± " + fixed(s.std, d);
}

std::string csv_number(double v) { return format_double(v); }

std::string csv_stat(const Stat& s) {
  return csv_number(s.n == 0 ? kNan : s.mean) + "," + csv_number(s.std);
}

std::string method_rank_key(const std::string& name, const std::vector<std::string>& order) {
  const auto it = std::find(order.begin(), order.end(), name);
  const std::size_t rank = it == order.end() ? order.size() : std::size_t(it - order.begin());
  std::array<char, 24> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), rank);
  std::string key(buf.data(), r.ptr);
  return std::string(20 - key.size(), '0') + key + "/" + name;
}

std::vector<std::string> curve_metrics(const std::vector<std::string>& classes) {
  std::vector<std::string> metrics;
  for (const std::string& c : classes) metrics.push_back("coverage_" + c);
  metrics.push_back("coverage_total");
  metrics.push_back("coverage_observable_total");
  metrics.push_back("entropy_total");
  return metrics;
}

std::vector<CurvePoint> curve_of(const std::vector<const RunData*>& runs, const std::string& name) {
  std::map<double, std::vector<double>> by_iteration;
  for (const RunData* run : runs) {
    const std::vector<double>* values = run->metrics.find(name);
    if (values == nullptr) continue;
    const std::vector<double>& iteration = run->metrics.column("iteration");
    for (std::size_t i = 0; i < values->size(); ++i) {
      if (is_finite((*values)[i])) by_iteration[iteration[i]].push_back((*values)[i]);
    }
  }
  std::vector<CurvePoint> curve;
  curve.reserve(by_iteration.size());
  for (const auto& [iteration, values] : by_iteration) {
    CurvePoint p;
    p.iteration = iteration;
    p.runs = values.size();
    p.mean = mean_and_std(values).mean;
    p.min = *std::min_element(values.begin(), values.end());
    p.max = *std::max_element(values.begin(), values.end());
    curve.push_back(p);
  }
  return curve;
}

std::string class_target_name(const ReportOptions& o) {
  return "coverage_observable_" + o.target_class + ">=" + csv_number(o.target_class_fraction);
}

std::string total_target_name(const ReportOptions& o) {
  return "coverage_observable_total>=" + csv_number(o.target_total_fraction);
}

// Whole iterations print without decimals; the median of an even count may end in .5.
std::string iterations_text(double v) {
  return fixed(v, is_finite(v) && v == std::floor(v) ? 0 : 1);
}

std::string iteration_cap_text(const ReportOptions& o) {
  if (!o.iteration_cap) return "";
  return " (" + iterations_text(*o.iteration_cap) + ")";
}

void write_target_table(std::ostringstream& md, const ExperimentReport& report,
                        const std::string& target, TargetResult MethodResult::*field,
                        bool with_reference) {
  md << "**" << target << "**\n\n";
  md << "| method | runs | reached | median iterations | median path m | median sim time s |"
     << (with_reference ? " path / L* |" : "") << "\n| --- | --- | ---: | ---: | ---: | ---: |"
     << (with_reference ? " ---: |" : "") << "\n";
  for (const MethodResult& m : report.methods) {
    const TargetResult& t = m.*field;
    md << "| " << m.name << " | " << m.runs.size() << " | " << t.reached << " / " << t.runs << " | "
       << iterations_text(t.median_iterations) << " | " << fixed(t.median_path_m, 1) << " | "
       << fixed(t.median_sim_time_s, 1) << " |";
    if (with_reference) {
      md << " "
         << (is_finite(t.path_over_reference) ? fixed(t.path_over_reference, 2) + " x L*"
                                              : std::string("n/a"))
         << " |";
    }
    md << "\n";
  }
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
      for (std::string_view field : split_csv_fields(content)) {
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
    const std::vector<std::string_view> fields = split_csv_fields(content);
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

// --- statistics -------------------------------------------------------------------------------

Stat mean_and_std(const std::vector<double>& values) {
  Stat s;
  double sum = 0.0;
  for (double v : values) {
    if (is_finite(v)) {
      sum += v;
      ++s.n;
    }
  }
  if (s.n == 0) return {kNan, kNan, 0};
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) {
    s.std = kNan;
    return s;
  }
  double squares = 0.0;
  for (double v : values) {
    if (is_finite(v)) squares += (v - s.mean) * (v - s.mean);
  }
  s.std = std::sqrt(squares / static_cast<double>(s.n - 1));
  return s;
}

// --- aggregation ------------------------------------------------------------------------------

namespace {

bool ran_out_of_iterations(const RunData& run) { return run.termination == "iterations"; }

// A run that ran out was given exactly the iterations it flew; one that ended early (complete,
// stuck) could have flown up to the experiment's cap, and not reaching a target costs it that.
double run_iteration_cap(const RunData& run, const ReportOptions& options) {
  if (ran_out_of_iterations(run) || !options.iteration_cap) return run.iterations;
  return *options.iteration_cap;
}

// Older runs and hand-written tables may lack a column: NaN there.
double value_at_row(const MetricsTable& metrics, std::string_view column, std::size_t row) {
  const std::vector<double>* values = metrics.find(column);
  return values != nullptr && row < values->size() ? (*values)[row] : kNan;
}

TargetResult target_over_runs(const std::vector<RunScalars>& runs,
                              TargetCrossing RunScalars::*target) {
  TargetResult result;
  std::vector<double> iterations, paths, times;
  for (const RunScalars& run : runs) {
    const TargetCrossing& crossing = run.*target;
    if (!crossing.measured) continue;
    ++result.runs;
    iterations.push_back(crossing.iteration.value_or(run.iteration_cap));
    if (!crossing.iteration) continue;
    ++result.reached;
    paths.push_back(crossing.path_length_m);
    times.push_back(crossing.sim_time_s);
  }
  result.median_iterations = median_of(iterations);
  result.median_path_m = median_of(paths);
  result.median_sim_time_s = median_of(times);
  return result;
}

std::vector<double> planning_ms_after_start(const std::vector<const RunData*>& runs) {
  std::vector<double> planning;
  for (const RunData* run : runs) {
    const std::vector<double>& iteration = run->metrics.column("iteration");
    const std::vector<double>& ms = run->metrics.column("planning_ms");
    for (std::size_t row = 0; row < ms.size(); ++row) {
      if (iteration[row] >= 1.0) planning.push_back(ms[row]);
    }
  }
  return planning;
}

}  // namespace

bool ExperimentReport::has_failures() const {
  return std::any_of(issues.begin(), issues.end(), [](const RunIssue& i) { return i.is_failure; });
}

TargetCrossing first_crossing(const MetricsTable& metrics, std::string_view column,
                              double fraction) {
  TargetCrossing crossing;
  const std::vector<double>* coverage = metrics.find(column);
  if (coverage == nullptr) return crossing;
  crossing.measured = true;
  const std::vector<double>& iteration = metrics.column("iteration");
  for (std::size_t row = 0; row < coverage->size(); ++row) {
    if (!((*coverage)[row] >= fraction)) continue;  // NaN: not measured at this row
    crossing.iteration = iteration[row];
    crossing.path_length_m = value_at_row(metrics, "path_length_m", row);
    crossing.sim_time_s = value_at_row(metrics, "sim_time_s", row);
    break;
  }
  return crossing;
}

std::optional<double> experiment_iteration_cap(const std::vector<RunData>& runs,
                                               const ReportOptions& options) {
  if (options.iteration_cap) return options.iteration_cap;
  std::optional<double> cap;
  for (const RunData& run : runs) {
    if (ran_out_of_iterations(run) && is_finite(run.iterations) &&
        !(cap && *cap >= run.iterations)) {
      cap = run.iterations;
    }
  }
  return cap;
}

RunScalars run_scalars(const RunData& run, const std::vector<std::string>& classes,
                       const ReportOptions& options) {
  const MetricsTable& m = run.metrics;
  RunScalars s;
  s.seed = run.where.seed;
  s.termination = run.termination;
  s.iterations = run.iterations;
  s.path_length_m = run.path_length_m;
  const std::vector<double>& iteration = m.column("iteration");
  std::vector<bool> after_start(iteration.size()), every(iteration.size(), true);
  for (std::size_t i = 0; i < iteration.size(); ++i) after_start[i] = iteration[i] >= 1.0;
  s.planning_ms = mean_of_finite(m.column("planning_ms"), after_start);
  s.mapping_ms = mean_of_finite(m.column("mapping_ms"), after_start);
  s.view_gain = mean_of_finite(m.column("view_gain"), after_start);
  s.occupied_total = mean_of_finite(m.column("occupied_total"), every);
  for (const std::string& c : classes) {
    const std::vector<double>* occupied = m.find("occupied_" + c);
    s.occupied.push_back(occupied ? mean_of_finite(*occupied, every) : kNan);
    const auto final_coverage = run.final_coverage.find(c);
    s.coverage.push_back(final_coverage == run.final_coverage.end() ? kNan
                                                                    : final_coverage->second);
    const auto observable = run.final_coverage_observable.find(c);
    s.coverage_observable.push_back(
        observable == run.final_coverage_observable.end() ? kNan : observable->second);
  }
  s.coverage_total = run.final_coverage_total;
  s.coverage_observable_total = run.final_coverage_observable_total;
  s.iteration_cap = run_iteration_cap(run, options);
  s.class_target = first_crossing(m, "coverage_observable_" + options.target_class,
                                  options.target_class_fraction);
  s.total_target = first_crossing(m, "coverage_observable_total", options.target_total_fraction);
  return s;
}

ExperimentReport aggregate_runs(const std::vector<RunData>& runs,
                                const ReportOptions& given_options) {
  ExperimentReport report;
  report.options = given_options;
  report.options.iteration_cap = experiment_iteration_cap(runs, given_options);
  const ReportOptions& options = report.options;
  for (const RunData& run : runs) {
    for (const std::string& c : run.metrics.classes_of("coverage_")) {
      if (std::find(report.classes.begin(), report.classes.end(), c) == report.classes.end()) {
        report.classes.push_back(c);
      }
    }
  }
  std::map<std::string, std::vector<const RunData*>> by_method;
  for (const RunData& run : runs) {
    by_method[method_rank_key(run.where.method, options.method_order)].push_back(&run);
  }
  const std::vector<std::string> metrics = curve_metrics(report.classes);
  for (auto& [key, method_runs] : by_method) {
    std::sort(method_runs.begin(), method_runs.end(),
              [](const RunData* a, const RunData* b) { return a->where.seed < b->where.seed; });
    MethodResult r;
    r.name = method_runs.front()->where.method;
    for (const RunData* run : method_runs) {
      r.runs.push_back(run_scalars(*run, report.classes, options));
    }
    const auto gather = [&](auto field) {
      std::vector<double> values;
      for (const RunScalars& s : r.runs) values.push_back(field(s));
      return mean_and_std(values);
    };
    r.planning_ms = gather([](const RunScalars& s) { return s.planning_ms; });
    r.mapping_ms = gather([](const RunScalars& s) { return s.mapping_ms; });
    r.view_gain = gather([](const RunScalars& s) { return s.view_gain; });
    r.occupied_total = gather([](const RunScalars& s) { return s.occupied_total; });
    r.coverage_total = gather([](const RunScalars& s) { return s.coverage_total; });
    r.coverage_observable_total =
        gather([](const RunScalars& s) { return s.coverage_observable_total; });
    for (std::size_t c = 0; c < report.classes.size(); ++c) {
      r.occupied.push_back(gather([c](const RunScalars& s) { return s.occupied[c]; }));
      r.coverage.push_back(gather([c](const RunScalars& s) { return s.coverage[c]; }));
      r.coverage_observable.push_back(
          gather([c](const RunScalars& s) { return s.coverage_observable[c]; }));
    }
    for (const RunScalars& s : r.runs) ++r.terminations[s.termination];
    const std::vector<double> planning = planning_ms_after_start(method_runs);
    r.planning_ms_median = median_of(planning);
    r.planning_ms_p99 = percentile_of(planning, 0.99);
    r.class_target = target_over_runs(r.runs, &RunScalars::class_target);
    r.total_target = target_over_runs(r.runs, &RunScalars::total_target);
    if (options.reference_path_m) {
      r.class_target.path_over_reference = r.class_target.median_path_m / *options.reference_path_m;
    }
    for (const std::string& metric : metrics) r.curves[metric] = curve_of(method_runs, metric);
    report.methods.push_back(std::move(r));
  }
  return report;
}

void add_issue(ExperimentReport& report, RunIssue issue) {
  for (RunIssue& existing : report.issues) {
    if (existing.where.dir == issue.where.dir) {
      existing = std::move(issue);
      return;
    }
  }
  report.issues.push_back(std::move(issue));
}

ExperimentReport collect_experiment(const std::vector<fs::path>& roots,
                                    const ReportOptions& options) {
  std::vector<RunData> runs;
  std::vector<RunIssue> issues;
  for (const RunLocation& where : find_runs(roots)) {
    if (const std::optional<std::string> reason = run_incomplete_reason(where.dir)) {
      issues.push_back({where, *reason, false});
      continue;
    }
    try {
      runs.push_back(load_run(where));
    } catch (const Error& e) {
      spdlog::error("run {} seed {} left out of the report: {}", where.method, where.seed,
                    e.what());
      issues.push_back({where, std::string("unreadable: ") + e.what(), true});
    }
  }
  ExperimentReport report = aggregate_runs(runs, options);
  for (RunIssue& issue : issues) add_issue(report, std::move(issue));
  return report;
}

// --- output -----------------------------------------------------------------------------------

std::string experiment_markdown(const ExperimentReport& report) {
  const ReportOptions& o = report.options;
  std::ostringstream md;
  std::size_t complete = 0;
  for (const MethodResult& m : report.methods) complete += m.runs.size();
  md << "# Experiment: next-best-view gains compared\n\n";
  md << complete << " complete run" << (complete == 1 ? "" : "s") << " in " << report.methods.size()
     << " method" << (report.methods.size() == 1 ? "" : "s")
     << "; each table gives the mean ± sample standard deviation over a method's runs (seeds). "
        "Per-run values are in runs.csv, the tables in the CSV files beside this one.\n\n";
  if (report.methods.empty()) md << "**No complete runs yet.**\n\n";

  // The first `text_columns` are left-aligned, the numbers after them right-aligned.
  const auto header = [&](const std::vector<std::string>& columns, std::size_t text_columns = 2) {
    md << "|";
    for (const std::string& c : columns) md << " " << c << " |";
    md << "\n|";
    for (std::size_t i = 0; i < columns.size(); ++i) {
      md << (i < text_columns ? " --- |" : " ---: |");
    }
    md << "\n";
  };

  md << "## (a) Time per iteration (iterations >= 1)\n\n";
  md << "Planning and mapping ms: the mean over a run's iterations, then mean ± sample standard "
        "deviation over runs. The planning median and p99 are over every iteration of every run "
        "of the method, the tail a per-iteration budget is about.\n\n";
  header({"method", "runs", "planning ms", "mapping ms", "planning ms median", "planning ms p99"});
  for (const MethodResult& m : report.methods) {
    md << "| " << m.name << " | " << m.runs.size() << " | " << stat_text(m.planning_ms, 1) << " | "
       << stat_text(m.mapping_ms, 1) << " | " << fixed(m.planning_ms_median, 1) << " | "
       << fixed(m.planning_ms_p99, 1) << " |\n";
  }
  md << "\nThe paper (Figueiredo et al.) reports, per iteration: mapping 170.2 ms, planning "
        "101.5 ms.\n\n";

  md << "## (b) Information gain per iteration (view_gain of the executed view, iterations "
        ">= 1)\n\n";
  header({"method", "runs", "view gain"});
  for (const MethodResult& m : report.methods) {
    md << "| " << m.name << " | " << m.runs.size() << " | " << stat_text(m.view_gain) << " |\n";
  }
  md << "\nGains of different methods are in different units (bircher counts unknown voxels, the "
        "others sum entropies): compare a method's runs with each other, not across methods.\n\n";

  md << "## (c) Occupied voxels per iteration (mean over all iterations of the run)\n\n";
  std::vector<std::string> columns = {"method", "runs", "total"};
  for (const std::string& c : report.classes) columns.push_back(c);
  header(columns);
  for (const MethodResult& m : report.methods) {
    md << "| " << m.name << " | " << m.runs.size() << " | " << stat_text(m.occupied_total, 0)
       << " |";
    for (const Stat& s : m.occupied) md << " " << stat_text(s, 0) << " |";
    md << "\n";
  }

  md << "\n## (d) Final coverage of the ground-truth surface (fraction)\n\n";
  columns = {"method", "runs"};
  for (const std::string& c : report.classes) columns.push_back(c);
  columns.push_back("total");
  header(columns);
  for (const MethodResult& m : report.methods) {
    md << "| " << m.name << " | " << m.runs.size() << " |";
    for (const Stat& s : m.coverage) md << " " << stat_text(s, 3) << " |";
    md << " " << stat_text(m.coverage_total, 3) << " |\n";
  }

  md << "\n## (d2) Final coverage of the observable surface (fraction)\n\n";
  md << "The ground-truth voxels some pose inside planner.bounds sees (`semex observable`): the "
        "share of those a run can reach; n/a for a class with none, or for runs that predate "
        "it.\n\n";
  header(columns);
  for (const MethodResult& m : report.methods) {
    md << "| " << m.name << " | " << m.runs.size() << " |";
    for (const Stat& s : m.coverage_observable) md << " " << stat_text(s, 3) << " |";
    md << " " << stat_text(m.coverage_observable_total, 3) << " |\n";
  }

  md << "\n## (e) Iterations, path length and simulated time to the targets\n\n";
  md << "On the observable surface, where 1.0 is a complete inspection: the first iteration "
        "whose metrics row reaches the target. Median iterations over the seeds that measure "
        "it, a seed that does not reach it counting as its run's iteration cap"
     << iteration_cap_text(o)
     << "; path length and simulated time: median over the seeds that reach it (n/a when none "
        "does).";
  if (o.reference_path_m) {
    md << " L* = " << fixed(*o.reference_path_m, 1)
       << " m, the path length at which the hand-made survey first reaches the " << o.target_class
       << " target.";
  }
  md << "\n\n";
  write_target_table(md, report, class_target_name(o), &MethodResult::class_target,
                     o.reference_path_m.has_value());
  md << "\n";
  write_target_table(md, report, total_target_name(o), &MethodResult::total_target, false);
  md << "\n## Runs\n\n";
  header({"method", "runs", "seeds", "termination", "iterations", "path length m"}, 4);
  for (const MethodResult& m : report.methods) {
    std::string seeds, terminations;
    std::vector<double> iterations, lengths;
    for (const RunScalars& s : m.runs) {
      seeds += (seeds.empty() ? "" : ",") + std::to_string(s.seed);
      iterations.push_back(s.iterations);
      lengths.push_back(s.path_length_m);
    }
    for (const auto& [name, count] : m.terminations) {
      terminations += (terminations.empty() ? "" : ", ") + name + " " + std::to_string(count);
    }
    md << "| " << m.name << " | " << m.runs.size() << " | " << seeds << " | " << terminations
       << " | " << stat_text(mean_and_std(iterations), 0) << " | "
       << stat_text(mean_and_std(lengths), 1) << " |\n";
  }

  md << "\n## Plots\n\nMean over a method's runs; the band spans their minimum to maximum. Each "
        "iteration is averaged over the runs that reached it.\n\n";
  for (const std::string& c : report.classes) {
    md << "![coverage of " << c << "](coverage_" << c << ".png)\n\n";
  }
  md << "![total coverage](coverage_total.png)\n\n"
        "![total coverage of the observable surface](coverage_observable_total.png)\n\n"
        "![entropy](entropy.png)\n";

  if (!report.issues.empty()) {
    md << "\n## Runs not in the tables\n\n";
    for (const RunIssue& issue : report.issues) {
      md << "- " << issue.where.method << " seed " << issue.where.seed << " (`"
         << issue.where.dir.string() << "`): " << issue.problem << "\n";
    }
  }
  return md.str();
}

namespace {

std::string runs_csv(const ExperimentReport& report) {
  std::ostringstream csv;
  csv << "method,seed,termination,iterations,path_length_m,planning_ms,mapping_ms,view_gain,"
         "occupied_total";
  for (const std::string& c : report.classes) csv << ",occupied_" << c;
  for (const std::string& c : report.classes) csv << ",coverage_" << c;
  csv << ",coverage_total,iteration_cap";
  for (const char* target : {"target_class", "target_total"}) {
    csv << "," << target << "_iteration," << target << "_path_m," << target << "_sim_time_s";
  }
  for (const std::string& c : report.classes) csv << ",coverage_observable_" << c;
  csv << ",coverage_observable_total\n";
  for (const MethodResult& m : report.methods) {
    for (const RunScalars& s : m.runs) {
      csv << m.name << "," << s.seed << "," << s.termination << "," << csv_number(s.iterations)
          << "," << csv_number(s.path_length_m) << "," << csv_number(s.planning_ms) << ","
          << csv_number(s.mapping_ms) << "," << csv_number(s.view_gain) << ","
          << csv_number(s.occupied_total);
      for (double v : s.occupied) csv << "," << csv_number(v);
      for (double v : s.coverage) csv << "," << csv_number(v);
      csv << "," << csv_number(s.coverage_total) << "," << csv_number(s.iteration_cap);
      for (const TargetCrossing* t : {&s.class_target, &s.total_target}) {
        csv << "," << csv_number(t->iteration.value_or(kNan)) << "," << csv_number(t->path_length_m)
            << "," << csv_number(t->sim_time_s);
      }
      for (double v : s.coverage_observable) csv << "," << csv_number(v);
      csv << "," << csv_number(s.coverage_observable_total) << "\n";
    }
  }
  return csv.str();
}

std::string timing_csv(const ExperimentReport& report) {
  std::ostringstream csv;
  csv << "method,runs,planning_ms_mean,planning_ms_std,mapping_ms_mean,mapping_ms_std,"
         "planning_ms_median,planning_ms_p99\n";
  for (const MethodResult& m : report.methods) {
    csv << m.name << "," << m.runs.size() << "," << csv_stat(m.planning_ms) << ","
        << csv_stat(m.mapping_ms) << "," << csv_number(m.planning_ms_median) << ","
        << csv_number(m.planning_ms_p99) << "\n";
  }
  return csv.str();
}

std::string gain_csv(const ExperimentReport& report) {
  std::ostringstream csv;
  csv << "method,runs,view_gain_mean,view_gain_std\n";
  for (const MethodResult& m : report.methods) {
    csv << m.name << "," << m.runs.size() << "," << csv_stat(m.view_gain) << "\n";
  }
  return csv.str();
}

std::string occupancy_csv(const ExperimentReport& report) {
  std::ostringstream csv;
  csv << "method,runs,occupied_total_mean,occupied_total_std";
  for (const std::string& c : report.classes)
    csv << ",occupied_" << c << "_mean,occupied_" << c << "_std";
  csv << "\n";
  for (const MethodResult& m : report.methods) {
    csv << m.name << "," << m.runs.size() << "," << csv_stat(m.occupied_total);
    for (const Stat& s : m.occupied) csv << "," << csv_stat(s);
    csv << "\n";
  }
  return csv.str();
}

std::string coverage_csv(const ExperimentReport& report) {
  std::ostringstream csv;
  csv << "method,runs";
  for (const std::string& c : report.classes)
    csv << ",coverage_" << c << "_mean,coverage_" << c << "_std";
  csv << ",coverage_total_mean,coverage_total_std";
  for (const std::string& c : report.classes)
    csv << ",coverage_observable_" << c << "_mean,coverage_observable_" << c << "_std";
  csv << ",coverage_observable_total_mean,coverage_observable_total_std\n";
  for (const MethodResult& m : report.methods) {
    csv << m.name << "," << m.runs.size();
    for (const Stat& s : m.coverage) csv << "," << csv_stat(s);
    csv << "," << csv_stat(m.coverage_total);
    for (const Stat& s : m.coverage_observable) csv << "," << csv_stat(s);
    csv << "," << csv_stat(m.coverage_observable_total) << "\n";
  }
  return csv.str();
}

// One row per method and target; `target` names the column and the fraction, e.g.
// coverage_observable_vessel>=0.95.
std::string target_csv(const ExperimentReport& report) {
  std::ostringstream csv;
  csv << "method,target,reached,runs,median_iterations,median_path_m,median_sim_time_s,"
         "path_over_reference\n";
  const std::pair<std::string, TargetResult MethodResult::*> targets[] = {
      {class_target_name(report.options), &MethodResult::class_target},
      {total_target_name(report.options), &MethodResult::total_target}};
  for (const MethodResult& m : report.methods) {
    for (const auto& [name, field] : targets) {
      const TargetResult& t = m.*field;
      csv << m.name << "," << name << "," << t.reached << "," << t.runs << ","
          << csv_number(t.median_iterations) << "," << csv_number(t.median_path_m) << ","
          << csv_number(t.median_sim_time_s) << "," << csv_number(t.path_over_reference) << "\n";
    }
  }
  return csv.str();
}

std::string curves_csv(const ExperimentReport& report) {
  std::ostringstream csv;
  csv << "method,metric,iteration,runs,mean,min,max\n";
  for (const MethodResult& m : report.methods) {
    for (const auto& [metric, curve] : m.curves) {
      for (const CurvePoint& p : curve) {
        csv << m.name << "," << metric << "," << csv_number(p.iteration) << "," << p.runs << ","
            << csv_number(p.mean) << "," << csv_number(p.min) << "," << csv_number(p.max) << "\n";
      }
    }
  }
  return csv.str();
}

// Colour by the method's place in the preferred order, so a method keeps its colour in every
// plot and in every report, whichever methods a report happens to hold.
RgbColour method_colour(const std::string& name, const ExperimentReport& report) {
  const std::vector<std::string>& order = report.options.method_order;
  const auto it = std::find(order.begin(), order.end(), name);
  if (it != order.end()) return plot_palette(static_cast<std::size_t>(it - order.begin()));
  std::size_t extra = 0;
  for (const MethodResult& m : report.methods) {
    if (m.name == name) break;
    if (std::find(order.begin(), order.end(), m.name) == order.end()) ++extra;
  }
  return plot_palette(order.size() + extra);
}

void write_curve_plot(const fs::path& png, const ExperimentReport& report,
                      const std::string& metric, bool with_band, PlotOptions options) {
  std::vector<PlotSeries> series;
  for (const MethodResult& m : report.methods) {
    PlotSeries s;
    s.label = m.name;
    s.colour = method_colour(m.name, report);
    const auto curve = m.curves.find(metric);
    if (curve != m.curves.end()) {
      for (const CurvePoint& p : curve->second) {
        s.x.push_back(p.iteration);
        s.y.push_back(p.mean);
        if (with_band) {
          s.y_low.push_back(p.min);
          s.y_high.push_back(p.max);
        }
      }
    }
    series.push_back(std::move(s));
  }
  options.x_label = "iteration";
  write_line_plot(png, series, options);
}

}  // namespace

void write_experiment_report(const fs::path& out, const ExperimentReport& report) {
  create_output_directory(out);
  write_file_atomically(out / "runs.csv", runs_csv(report));
  write_file_atomically(out / "timing.csv", timing_csv(report));
  write_file_atomically(out / "gain.csv", gain_csv(report));
  write_file_atomically(out / "occupancy.csv", occupancy_csv(report));
  write_file_atomically(out / "coverage.csv", coverage_csv(report));
  write_file_atomically(out / "target_coverage.csv", target_csv(report));
  write_file_atomically(out / "curves.csv", curves_csv(report));
  for (const std::string& c : report.classes) {
    PlotOptions options;
    options.title = "coverage of " + c + " (mean over seeds, band: min..max)";
    options.y_label = "fraction of the ground-truth surface";
    options.y_min = 0.0;
    options.y_max = 1.0;
    write_curve_plot(out / ("coverage_" + c + ".png"), report, "coverage_" + c, true, options);
  }
  PlotOptions total;
  total.title = "total coverage (mean over seeds, band: min..max)";
  total.y_label = "fraction of the ground-truth surface";
  total.y_min = 0.0;
  total.y_max = 1.0;
  write_curve_plot(out / "coverage_total.png", report, "coverage_total", true, total);
  PlotOptions observable = total;
  observable.title = "total coverage of the observable surface (mean over seeds, band: min..max)";
  observable.y_label = "fraction of the observable surface";
  write_curve_plot(out / "coverage_observable_total.png", report, "coverage_observable_total", true,
                   observable);
  PlotOptions entropy;
  entropy.title = "total map entropy (mean over seeds)";
  entropy.y_label = "entropy (nats)";
  write_curve_plot(out / "entropy.png", report, "entropy_total", false, entropy);
  // Last, so that a reader who sees experiment.md finds the files it links.
  write_file_atomically(out / "experiment.md", experiment_markdown(report));
}

}  // namespace semex::app
