// The experiment report, part three: rendering it (experiment.md, the CSV tables and the
// plots).

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pipeline/app/experiment_report.hpp"
#include "pipeline/app/experiment_report_detail.hpp"
#include "pipeline/app/output_set.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/number_text.hpp"
#include "semex/io/line_plot.hpp"

namespace semex::app {

using experiment_detail::is_finite;
using experiment_detail::kNan;

namespace {

namespace fs = std::filesystem;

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
  const std::string target = report.options.target_class;
  md << "![total coverage](coverage_total.png)\n\n"
     << "![coverage of the observable " << target << "](coverage_observable_" << target
     << ".png)\n\n"
     << "![total coverage of the observable surface](coverage_observable_total.png)\n\n"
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
  PlotOptions observable_class = total;
  const std::string& target = report.options.target_class;
  observable_class.title =
      "coverage of the observable " + target + " (mean over seeds, band: min..max)";
  observable_class.y_label = "fraction of the observable " + target;
  write_curve_plot(out / ("coverage_observable_" + target + ".png"), report,
                   "coverage_observable_" + target, true, observable_class);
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
