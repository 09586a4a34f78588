// The experiment report, part two: aggregating the runs (statistics, targets, curves,
// per-method results).

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>

#include "pipeline/app/experiment_report.hpp"
#include "pipeline/app/experiment_report_detail.hpp"
#include "pipeline/app/output_set.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/number_text.hpp"

namespace semex::app {

using experiment_detail::is_finite;
using experiment_detail::kNan;

namespace {

namespace fs = std::filesystem;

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

std::string method_rank_key(const std::string& name, const std::vector<std::string>& order) {
  const auto it = std::find(order.begin(), order.end(), name);
  const std::size_t rank = it == order.end() ? order.size() : std::size_t(it - order.begin());
  std::array<char, 24> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), rank);
  std::string key(buf.data(), r.ptr);
  return std::string(20 - key.size(), '0') + key + "/" + name;
}

std::vector<std::string> curve_metrics(const std::vector<std::string>& classes,
                                       const std::string& target_class) {
  std::vector<std::string> metrics;
  for (const std::string& c : classes) metrics.push_back("coverage_" + c);
  metrics.push_back("coverage_total");
  metrics.push_back("coverage_observable_" + target_class);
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

}  // namespace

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
  const std::vector<std::string> metrics = curve_metrics(report.classes, options.target_class);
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

}  // namespace semex::app
