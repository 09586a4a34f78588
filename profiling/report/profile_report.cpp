#include "profiling/report/profile_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "profiling/recorder/stage_names.hpp"
#include "semex/core/atomic_file.hpp"
#include "semex/core/json_number.hpp"
#include "semex/core/number_text.hpp"
#include "semex/io/bar_plot.hpp"
#include "semex/io/line_plot.hpp"

namespace semex::profiling {
namespace {

using nlohmann::json;

constexpr double kMsPerNs = 1e-6;

// A summary's figures in ms; nothing when it has no samples.
std::optional<double> p50_ms(const LatencySummary& s) {
  return s.count == 0 ? std::nullopt : std::optional(s.p50_ns * kMsPerNs);
}
std::optional<double> p95_ms(const LatencySummary& s) {
  return s.count == 0 ? std::nullopt : std::optional(s.p95_ns * kMsPerNs);
}
std::optional<double> p99_ms(const LatencySummary& s) {
  return s.count == 0 ? std::nullopt : std::optional(s.p99_ns * kMsPerNs);
}
std::optional<double> max_ms(const LatencySummary& s) {
  return s.count == 0 ? std::nullopt : std::optional(static_cast<double>(s.max_ns) * kMsPerNs);
}

std::optional<double> ratio(std::optional<double> num, double den) {
  if (!num || !(den > 0.0)) return std::nullopt;
  return *num / den;
}

std::optional<double> sum(std::initializer_list<std::optional<double>> parts) {
  double total = 0.0;
  for (const auto& p : parts) {
    if (!p) return std::nullopt;
    total += *p;
  }
  return total;
}

json summary_json(const LatencySummary& s) {
  return {{"count", s.count},
          {"p50_ms", number_or_null<json>(p50_ms(s))},
          {"p95_ms", number_or_null<json>(p95_ms(s))},
          {"p99_ms", number_or_null<json>(p99_ms(s))},
          {"max_ms", number_or_null<json>(max_ms(s))}};
}

const StageReport& stage_of(const ProfileInputs& in, Stage stage) {
  return in.recorder.stages[static_cast<std::size_t>(stage)];
}

std::optional<double> cpu_of(const ProfileInputs& in, const std::string& name) {
  const auto it = in.thread_cpu_s.find(name);
  if (it == in.thread_cpu_s.end()) return std::nullopt;
  return it->second;
}

std::uint64_t dropped_of(const ProfileInputs& in, const std::string& name) {
  const auto it = in.dropped_by_stage.find(name);
  return it == in.dropped_by_stage.end() ? 0 : it->second;
}

void check_inputs(const ProfileInputs& in) {
  for (const auto& [name, n] : in.dropped_by_stage) {
    if (std::find(kStageNames.begin(), kStageNames.end(), name) == kStageNames.end()) {
      throw std::invalid_argument("profile: dropped_by_stage names '" + name +
                                  "', which is no stage");
    }
  }
  if (!in.extra.is_null() && !in.extra.is_object()) {
    throw std::invalid_argument("profile: extra must be a JSON object or null");
  }
}

bool accounting_holds(const ProfileInputs& in) {
  return in.captured == in.completed + in.dropped + in.rejected + in.in_flight;
}

// "12.34" with `decimals` decimals; "-" when there is no value.
std::string fixed(std::optional<double> v, int decimals = 2) {
  return format_fixed(v.value_or(std::numeric_limits<double>::quiet_NaN()), decimals, "-");
}

std::string ms_text(std::optional<double> v) { return v ? fixed(v) + " ms" : "no samples"; }

// Three significant digits for the histogram's bin labels: 0.00112, 0.0126, 1.26, 12.6, 126.
std::string bin_label(double value_ms) {
  if (value_ms <= 0.0) return "0";
  const int magnitude = static_cast<int>(std::floor(std::log10(value_ms) + 1e-9));
  return fixed(value_ms, std::max(0, 2 - magnitude));
}

struct PaperFigures {
  std::optional<double> map_p50, map_p99, mapping_service_p50, mapping_service_p99;
  std::optional<double> planning_p50, planning_p99;
};

PaperFigures paper_figures(const ProfileInputs& in) {
  const LatencySummary& seg = stage_of(in, Stage::kSegmentation).service;
  const LatencySummary& proj = stage_of(in, Stage::kProjection).service;
  const LatencySummary& fusion = stage_of(in, Stage::kFusion).service;
  const LatencySummary& planning = stage_of(in, Stage::kPlanning).service;
  return {p50_ms(in.recorder.capture_to_map),
          p99_ms(in.recorder.capture_to_map),
          sum({p50_ms(seg), p50_ms(proj), p50_ms(fusion)}),
          sum({p99_ms(seg), p99_ms(proj), p99_ms(fusion)}),
          p50_ms(planning),
          p99_ms(planning)};
}

json paper_json(const ProfileInputs& in) {
  const PaperFigures f = paper_figures(in);
  return {
      {"mapping",
       {{"paper_ms", kPaperMappingMs},
        {"capture_to_map_p50_ms", number_or_null<json>(f.map_p50)},
        {"capture_to_map_p99_ms", number_or_null<json>(f.map_p99)},
        {"service_p50_ms", number_or_null<json>(f.mapping_service_p50)},
        {"service_p99_ms", number_or_null<json>(f.mapping_service_p99)},
        {"capture_to_map_p50_over_paper", number_or_null<json>(ratio(f.map_p50, kPaperMappingMs))},
        {"capture_to_map_p99_over_paper", number_or_null<json>(ratio(f.map_p99, kPaperMappingMs))},
        {"service_p50_over_paper",
         number_or_null<json>(ratio(f.mapping_service_p50, kPaperMappingMs))},
        {"service_p99_over_paper",
         number_or_null<json>(ratio(f.mapping_service_p99, kPaperMappingMs))}}},
      {"planning",
       {{"paper_ms", kPaperPlanningMs},
        {"service_p50_ms", number_or_null<json>(f.planning_p50)},
        {"service_p99_ms", number_or_null<json>(f.planning_p99)},
        {"service_p50_over_paper", number_or_null<json>(ratio(f.planning_p50, kPaperPlanningMs))},
        {"service_p99_over_paper", number_or_null<json>(ratio(f.planning_p99, kPaperPlanningMs))}}},
      {"note",
       "mapping service = segmentation + projection + fusion service times, the sum of the "
       "stages' percentiles (not the percentile of the sum); *_over_paper < 1 is faster than "
       "the paper"}};
}

TargetCheck latency_target(std::string name, std::optional<double> value_ms, double limit_ms) {
  TargetCheck t;
  t.name = std::move(name);
  t.requirement = "<= " + fixed(limit_ms, 0) + " ms";
  t.measured = ms_text(value_ms);
  t.met = value_ms.has_value() && *value_ms <= limit_ms;
  return t;
}

TargetCheck no_drops_target(const std::string& backend, const ProfileInputs& in) {
  return {backend + ": no dropped frames", "0 dropped", std::to_string(in.dropped) + " dropped",
          in.dropped == 0};
}

TargetCheck conditions_target(const std::string& backend, const ProfileInputs& in, double rate_hz) {
  constexpr double kTargetDurationS = 60.0;
  TargetCheck t;
  t.name = backend + ": run at the target's rate and duration";
  t.requirement = fixed(rate_hz, 0) + " Hz requested for >= " + fixed(kTargetDurationS, 0) + " s";
  t.measured = fixed(in.rate_hz_requested, 1) + " Hz for " + fixed(in.duration_s, 1) + " s";
  t.met =
      std::abs(in.rate_hz_requested - rate_hz) < 1e-9 && in.duration_s >= 0.99 * kTargetDurationS;
  return t;
}

std::string markdown_row(const std::vector<std::string>& cells) {
  std::string row = "|";
  for (const std::string& c : cells) row += " " + c + " |";
  return row + "\n";
}

std::string markdown_header(const std::vector<std::string>& cells) {
  std::string rule = "|";
  for (std::size_t i = 0; i < cells.size(); ++i) rule += " --- |";
  return markdown_row(cells) + rule + "\n";
}

double seconds_since(std::int64_t origin_ns, std::int64_t t_ns) {
  return static_cast<double>(t_ns - origin_ns) * 1e-9;
}

PlotSeries latency_series(const LatencySeriesReport& r, std::int64_t origin_ns,
                          const std::string& label, std::size_t colour) {
  PlotSeries s;
  s.label = label;
  s.colour = plot_palette(colour);
  for (const LatencySample& p : r.series) {
    s.x.push_back(seconds_since(origin_ns, p.t_ns));
    s.y.push_back(static_cast<double>(p.latency_ns) * kMsPerNs);
  }
  return s;
}

void write_stage_histogram(const std::filesystem::path& png, const std::string& name,
                           const StageReport& stage) {
  std::vector<std::string> labels;
  std::vector<double> counts;
  const auto& bins = stage.service_bins.counts;
  const auto nonzero = [](std::uint64_t c) { return c != 0; };
  const auto first = std::find_if(bins.begin(), bins.end(), nonzero);
  if (first != bins.end()) {
    const auto last = std::find_if(bins.rbegin(), bins.rend(), nonzero).base();
    for (auto it = first; it != last; ++it) {
      const auto i = static_cast<std::size_t>(it - bins.begin());
      labels.push_back(bin_label(static_cast<double>(latency_bin_lower_ns(i)) * kMsPerNs));
      counts.push_back(static_cast<double>(*it));
    }
  }
  BarPlotOptions o;
  o.width = kProfilePlotWidth;
  o.height = kProfilePlotHeight;
  o.title = name + " service time (" + std::to_string(stage.service.count) + " samples";
  if (stage.service.count > 0) {
    o.title +=
        ", p50 " + ms_text(p50_ms(stage.service)) + ", p99 " + ms_text(p99_ms(stage.service));
  }
  o.title += ")";
  o.x_label = "service time, ms (lower bin edge; log bins, 20 per decade)";
  o.y_label = "frames";
  o.empty_note = "no samples";
  write_bar_plot(png, labels, counts, o);
}

}  // namespace

std::vector<TargetCheck> profile_targets(const ProfileInputs& in) {
  std::vector<TargetCheck> targets;
  const std::string& backend = in.segmentation_backend;
  if (backend == "oracle") {
    targets.push_back(conditions_target(backend, in, 30.0));
    targets.push_back(no_drops_target(backend, in));
    TargetCheck rate;
    rate.name = backend + ": achieved capture rate";
    rate.requirement = ">= 99 % of the request";
    rate.measured = fixed(in.rate_hz_achieved, 2) + " of " + fixed(in.rate_hz_requested, 2) + " Hz";
    rate.met = in.rate_hz_requested > 0.0 && std::isfinite(in.rate_hz_achieved) &&
               in.rate_hz_achieved >= 0.99 * in.rate_hz_requested;
    targets.push_back(rate);
    targets.push_back(
        latency_target(backend + ": capture->map p99", p99_ms(in.recorder.capture_to_map), 50.0));
  } else if (backend == "onnx") {
    targets.push_back(conditions_target(backend, in, 10.0));
    targets.push_back(no_drops_target(backend, in));
    targets.push_back(
        latency_target(backend + ": capture->map p99", p99_ms(in.recorder.capture_to_map), 100.0));
  }
  targets.push_back(
      latency_target("fusion service p99", p99_ms(stage_of(in, Stage::kFusion).service), 10.0));
  targets.push_back(
      latency_target("planning service p99", p99_ms(stage_of(in, Stage::kPlanning).service), 30.0));
  return targets;
}

json profile_json(const ProfileInputs& in) {
  check_inputs(in);
  json stages = json::object();
  for (std::size_t i = 0; i < in.recorder.stages.size(); ++i) {
    const StageReport& s = in.recorder.stages[i];
    const std::string name(kStageNames[i]);
    const std::optional<double> cpu = cpu_of(in, name);
    stages[name] = {{"count", s.service.count},
                    {"p50_ms", number_or_null<json>(p50_ms(s.service))},
                    {"p95_ms", number_or_null<json>(p95_ms(s.service))},
                    {"p99_ms", number_or_null<json>(p99_ms(s.service))},
                    {"max_ms", number_or_null<json>(max_ms(s.service))},
                    {"queue_wait_p99_ms", number_or_null<json>(p99_ms(s.queue_wait))},
                    {"dropped", dropped_of(in, name)},
                    {"deadline_misses", s.deadline_misses},
                    {"budget_ms", static_cast<double>(s.budget_ns) * kMsPerNs},
                    {"cpu_s", number_or_null<json>(cpu)},
                    {"cpu_share", number_or_null<json>(ratio(cpu, in.duration_s))}};
  }
  json latencies = json::object();
  for (const auto& [name, summary] : in.recorder.latencies) latencies[name] = summary_json(summary);
  json queues = json::object();
  for (const QueueDepthReport& q : in.recorder.queues) {
    queues[q.name] = {{"recorded", q.recorded},
                      {"max_depth", q.max_depth},
                      {"mean_depth", number_or_null<json>(q.mean_depth)}};
  }
  json targets = json::array();
  for (const TargetCheck& t : profile_targets(in)) {
    targets.push_back({{"name", t.name},
                       {"requirement", t.requirement},
                       {"measured", t.measured},
                       {"met", t.met}});
  }
  json thread_cpu = json::object();
  for (const auto& [name, s] : in.thread_cpu_s) thread_cpu[name] = number_or_null<json>(s);

  json out = {{"stages", std::move(stages)},
              {"end_to_end",
               {{"capture_to_map", summary_json(in.recorder.capture_to_map)},
                {"capture_to_plan", summary_json(in.recorder.capture_to_plan)}}},
              {"frames",
               {{"captured", in.captured},
                {"completed", in.completed},
                {"dropped", in.dropped},
                {"rejected", in.rejected},
                {"in_flight", in.in_flight},
                {"rate_hz_requested", number_or_null<json>(in.rate_hz_requested)},
                {"rate_hz_achieved", number_or_null<json>(in.rate_hz_achieved)},
                {"accounting_holds", accounting_holds(in)}}},
              {"duration_s", number_or_null<json>(in.duration_s)},
              {"segmentation_backend", in.segmentation_backend},
              {"paper", paper_json(in)},
              {"latencies", std::move(latencies)},
              {"queues", std::move(queues)},
              {"thread_cpu_s", std::move(thread_cpu)},
              {"process_cpu_s", number_or_null<json>(in.process_cpu_s)},
              {"machine_load", in.machine_load ? to_json(*in.machine_load) : json(nullptr)},
              {"targets", std::move(targets)}};
  if (in.extra.is_object()) {
    for (const auto& [key, value] : in.extra.items()) {
      if (out.contains(key)) {
        throw std::invalid_argument("profile: extra key '" + key +
                                    "' is one the report writes itself");
      }
      out[key] = value;
    }
  }
  return out;
}

std::string profile_markdown(const ProfileInputs& in) {
  check_inputs(in);
  std::ostringstream md;
  md << "# semex profile\n\n";
  md << "Segmentation backend `" << in.segmentation_backend << "`, " << fixed(in.duration_s, 1)
     << " s, capture requested at " << fixed(in.rate_hz_requested, 2) << " Hz, achieved "
     << fixed(in.rate_hz_achieved, 2) << " Hz.\n\n";

  md << "## Stages (service time)\n\n";
  md << markdown_header({"stage", "count", "p50 ms", "p95 ms", "p99 ms", "max ms", "budget ms",
                         "deadline misses", "queue wait p99 ms", "dropped", "CPU s"});
  for (std::size_t i = 0; i < in.recorder.stages.size(); ++i) {
    const StageReport& s = in.recorder.stages[i];
    const std::string name(kStageNames[i]);
    md << markdown_row({name, std::to_string(s.service.count), fixed(p50_ms(s.service)),
                        fixed(p95_ms(s.service)), fixed(p99_ms(s.service)),
                        fixed(max_ms(s.service)),
                        fixed(static_cast<double>(s.budget_ns) * kMsPerNs),
                        std::to_string(s.deadline_misses), fixed(p99_ms(s.queue_wait)),
                        std::to_string(dropped_of(in, name)), fixed(cpu_of(in, name))});
  }

  md << "\n## End to end\n\n";
  md << markdown_header({"path", "count", "p50 ms", "p95 ms", "p99 ms", "max ms"});
  const auto e2e_row = [&](const std::string& name, const LatencySummary& s) {
    md << markdown_row({name, std::to_string(s.count), fixed(p50_ms(s)), fixed(p95_ms(s)),
                        fixed(p99_ms(s)), fixed(max_ms(s))});
  };
  e2e_row("capture->map", in.recorder.capture_to_map);
  e2e_row("capture->plan", in.recorder.capture_to_plan);

  md << "\n## Frames\n\n";
  md << markdown_header(
      {"captured", "completed", "dropped", "rejected", "in flight", "requested Hz", "achieved Hz"});
  md << markdown_row({std::to_string(in.captured), std::to_string(in.completed),
                      std::to_string(in.dropped), std::to_string(in.rejected),
                      std::to_string(in.in_flight), fixed(in.rate_hz_requested),
                      fixed(in.rate_hz_achieved)});
  md << "\nAccounting (captured = completed + dropped + rejected + in flight): "
     << (accounting_holds(in) ? "holds" : "DOES NOT HOLD") << ".\n";

  if (!in.recorder.latencies.empty()) {
    md << "\n## Other latencies\n\n";
    md << markdown_header({"name", "count", "p50 ms", "p95 ms", "p99 ms", "max ms"});
    for (const auto& [name, s] : in.recorder.latencies) e2e_row(name, s);
  }
  if (!in.recorder.queues.empty()) {
    md << "\n## Queues\n\n";
    md << markdown_header({"queue", "max depth", "mean depth", "samples"});
    for (const QueueDepthReport& q : in.recorder.queues) {
      md << markdown_row(
          {q.name, std::to_string(q.max_depth), fixed(q.mean_depth), std::to_string(q.recorded)});
    }
  }
  if (!in.thread_cpu_s.empty() || in.process_cpu_s) {
    md << "\n## CPU\n\n";
    md << markdown_header({"thread", "CPU s", "share of one core"});
    for (const auto& [name, s] : in.thread_cpu_s) {
      md << markdown_row({name, fixed(s), fixed(ratio(s, in.duration_s))});
    }
    if (in.process_cpu_s) {
      md << markdown_row(
          {"(process)", fixed(in.process_cpu_s), fixed(ratio(in.process_cpu_s, in.duration_s))});
    }
  }
  md << "\nMachine over the run: "
     << (in.machine_load
             ? describe(*in.machine_load)
             : "unknown (" +
                   (in.machine_load_unknown_because.empty() ? std::string("not measured")
                                                            : in.machine_load_unknown_because) +
                   ")")
     << ". Steal and other processes slow every stage; read the latencies with them.\n";

  const PaperFigures f = paper_figures(in);
  md << "\n## Against the paper (per iteration)\n\n";
  md << markdown_header(
      {"figure", "paper ms", "ours p50 ms", "ours p99 ms", "p50 / paper", "p99 / paper"});
  md << markdown_row({"mapping: capture->map", fixed(kPaperMappingMs, 1), fixed(f.map_p50),
                      fixed(f.map_p99), fixed(ratio(f.map_p50, kPaperMappingMs), 3),
                      fixed(ratio(f.map_p99, kPaperMappingMs), 3)});
  md << markdown_row({"mapping: segmentation + projection + fusion service",
                      fixed(kPaperMappingMs, 1), fixed(f.mapping_service_p50),
                      fixed(f.mapping_service_p99),
                      fixed(ratio(f.mapping_service_p50, kPaperMappingMs), 3),
                      fixed(ratio(f.mapping_service_p99, kPaperMappingMs), 3)});
  md << markdown_row({"planning: planning service", fixed(kPaperPlanningMs, 1),
                      fixed(f.planning_p50), fixed(f.planning_p99),
                      fixed(ratio(f.planning_p50, kPaperPlanningMs), 3),
                      fixed(ratio(f.planning_p99, kPaperPlanningMs), 3)});
  md << "\nThe service row sums the stages' percentiles (not the percentile of the sum). A ratio "
        "below 1 is faster than the paper.\n";

  md << "\n## Targets\n\n";
  md << markdown_header({"target", "requirement", "this run", "result"});
  for (const TargetCheck& t : profile_targets(in)) {
    md << markdown_row({t.name, t.requirement, t.measured, t.met ? "met" : "not met"});
  }
  return md.str();
}

std::vector<std::string> profile_plot_names() {
  std::vector<std::string> names;
  for (std::string_view stage : kStageNames)
    names.push_back("latency_" + std::string(stage) + ".png");
  names.emplace_back("end_to_end.png");
  names.emplace_back("queue_depths.png");
  return names;
}

void write_profile_plots(const std::filesystem::path& dir, const ProfileInputs& in) {
  std::filesystem::create_directories(dir);
  for (std::size_t i = 0; i < in.recorder.stages.size(); ++i) {
    const std::string name(kStageNames[i]);
    write_stage_histogram(dir / ("latency_" + name + ".png"), name, in.recorder.stages[i]);
  }

  PlotOptions o;
  o.width = kProfilePlotWidth;
  o.height = kProfilePlotHeight;
  o.title = "End-to-end latency";
  o.x_label = "capture time, s since the start";
  o.y_label = "latency, ms";
  o.y_min = 0.0;
  write_line_plot(
      dir / "end_to_end.png",
      {latency_series(in.recorder.capture_to_map_series, in.origin_ns, "capture->map", 0),
       latency_series(in.recorder.capture_to_plan_series, in.origin_ns, "capture->plan", 1)},
      o);

  std::vector<PlotSeries> depths;
  for (const QueueDepthReport& q : in.recorder.queues) {
    PlotSeries s;
    s.label = q.name;
    s.colour = plot_palette(depths.size());
    for (const DepthSample& p : q.series) {
      s.x.push_back(seconds_since(in.origin_ns, p.t_ns));
      s.y.push_back(static_cast<double>(p.depth));
    }
    depths.push_back(std::move(s));
  }
  o.title = "Queue depths";
  o.x_label = "time, s since the start";
  o.y_label = "frames in the queue";
  write_line_plot(dir / "queue_depths.png", depths, o);
}

}  // namespace semex::profiling
