#include "profiling/recorder/stage_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "profiling/recorder/stage_names.hpp"
#include "semex/core/errors.hpp"

namespace semex::profiling {
namespace {

double ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }

// The lower edges of bins 1 .. kLatencyBinCount - 1: 1 us * 10^(i / kLatencyBinsPerDecade).
using BinEdges = std::array<std::int64_t, kLatencyBinCount - 1>;
const BinEdges& bin_edges() {
  static const BinEdges edges = [] {
    BinEdges e{};
    for (std::size_t i = 0; i < e.size(); ++i) {
      e[i] = std::llround(1e3 * std::pow(10.0, static_cast<double>(i) / kLatencyBinsPerDecade));
    }
    return e;
  }();
  return edges;
}

// Appends `sample` (the index-th recorded) to a series capped at `cap` points: only every
// stride-th sample is kept; a full series drops every other point and doubles the stride.
template <typename Sample>
void append_bounded(std::vector<Sample>& series, std::uint64_t& stride, std::uint64_t index,
                    std::size_t cap, const Sample& sample) {
  if (index % stride != 0) return;
  if (series.size() == cap) {
    // Halve the series (keep the points at even positions, i.e. multiples of 2 * stride) and
    // double the stride; `index` is kept only if it is a multiple of the new stride too.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < series.size(); i += 2) series[kept++] = series[i];
    series.resize(kept);
    stride *= 2;
    if (index % stride != 0) return;
  }
  if (series.empty()) series.reserve(cap);
  series.push_back(sample);
}

nlohmann::json bins_json(const LatencyBins& bins) {
  nlohmann::json lower = nlohmann::json::array(), upper = nlohmann::json::array(),
                 counts = nlohmann::json::array();
  const auto nonzero = [](std::uint64_t c) { return c != 0; };
  const auto first = std::find_if(bins.counts.begin(), bins.counts.end(), nonzero);
  if (first != bins.counts.end()) {
    const auto last = std::find_if(bins.counts.rbegin(), bins.counts.rend(), nonzero).base();
    for (auto it = first; it != last; ++it) {
      const auto i = static_cast<std::size_t>(it - bins.counts.begin());
      lower.push_back(ms(latency_bin_lower_ns(i)));
      if (i + 1 == kLatencyBinCount) {
        upper.push_back(nullptr);
      } else {
        upper.push_back(ms(latency_bin_upper_ns(i)));
      }
      counts.push_back(*it);
    }
  }
  return {{"lower_ms", std::move(lower)}, {"upper_ms", std::move(upper)}, {"counts", counts}};
}

nlohmann::json series_json(const LatencySeriesReport& s, std::int64_t origin_ns) {
  nlohmann::json series = nlohmann::json::array();
  for (const LatencySample& p : s.series) {
    series.push_back({ms(p.t_ns - origin_ns), ms(p.latency_ns)});
  }
  return {{"recorded", s.recorded}, {"stride", s.stride}, {"series", std::move(series)}};
}

}  // namespace

std::size_t latency_bin(std::int64_t ns) {
  const BinEdges& e = bin_edges();
  return static_cast<std::size_t>(std::upper_bound(e.begin(), e.end(), ns) - e.begin());
}

std::int64_t latency_bin_lower_ns(std::size_t i) {
  if (i >= kLatencyBinCount) throw Error("latency bin " + std::to_string(i) + " out of range");
  return i == 0 ? 0 : bin_edges()[i - 1];
}

std::int64_t latency_bin_upper_ns(std::size_t i) {
  if (i >= kLatencyBinCount) throw Error("latency bin " + std::to_string(i) + " out of range");
  return i + 1 == kLatencyBinCount ? std::numeric_limits<std::int64_t>::max() : bin_edges()[i];
}

std::uint64_t LatencyBins::total() const {
  std::uint64_t n = 0;
  for (std::uint64_t c : counts) n += c;
  return n;
}

StageRecorder::StageData::StageData(std::size_t max_samples, std::int64_t budget)
    : service(max_samples), queue_wait(max_samples), budget_ns(budget) {}

StageRecorder::StageRecorder(const std::array<std::chrono::nanoseconds, kStageCount>& budgets,
                             RecorderLimits limits)
    : limits_(limits),
      capture_to_map_(limits.max_latency_samples),
      capture_to_plan_(limits.max_latency_samples) {
  if (limits_.max_depth_samples < 2) {
    throw Error("StageRecorder: max_depth_samples must be >= 2");
  }
  for (int i = 0; i < kStageCount; ++i) {
    if (budgets[i].count() <= 0) {
      throw Error("StageRecorder: the budget of stage " +
                  std::string(kStageNames[static_cast<std::size_t>(i)]) + " must be > 0");
    }
    stages_[i] = std::make_unique<StageData>(limits_.max_latency_samples, budgets[i].count());
  }
}

StageRecorder::StageData& StageRecorder::data(Stage stage) const {
  return *stages_[static_cast<std::size_t>(stage)];
}

void StageRecorder::record_stage(Stage stage, const StageStamps& stamps) {
  StageData& d = data(stage);
  const std::lock_guard lock(d.mutex);
  if (stamps.started_ns != 0 && stamps.finished_ns != 0) {
    add_service(d, stamps.finished_ns - stamps.started_ns);
  }
  if (stamps.enqueued_ns != 0 && stamps.started_ns != 0) {
    d.queue_wait.add(stamps.started_ns - stamps.enqueued_ns);
  }
}

void StageRecorder::record_service(Stage stage, std::chrono::nanoseconds service) {
  StageData& d = data(stage);
  const std::lock_guard lock(d.mutex);
  add_service(d, service.count());
}

void StageRecorder::add_service(StageData& d, std::int64_t service_ns) {
  d.service.add(service_ns);
  d.service_bins.add(service_ns);
  if (service_ns > d.budget_ns) ++d.misses;
}

void StageRecorder::record_queue_wait(Stage stage, std::chrono::nanoseconds wait) {
  StageData& d = data(stage);
  const std::lock_guard lock(d.mutex);
  d.queue_wait.add(wait.count());
}

void StageRecorder::record_end_to_end(const Frame& frame) {
  const std::int64_t start = frame.stamps[static_cast<int>(Stage::kCapture)].started_ns;
  if (start == 0) return;
  const std::int64_t mapped = frame.stamps[static_cast<int>(Stage::kFusion)].finished_ns;
  const std::int64_t planned = frame.stamps[static_cast<int>(Stage::kPlanning)].finished_ns;
  const std::lock_guard lock(end_to_end_mutex_);
  if (mapped != 0) add_end_to_end(capture_to_map_, capture_to_map_series_, start, mapped - start);
  if (planned != 0) {
    add_end_to_end(capture_to_plan_, capture_to_plan_series_, start, planned - start);
  }
}

void StageRecorder::add_end_to_end(LatencyHistogram& histogram, LatencySeries& series,
                                   std::int64_t t_ns, std::int64_t latency_ns) {
  histogram.add(latency_ns);
  const std::uint64_t index = series.recorded++;
  append_bounded(series.series, series.stride, index, limits_.max_depth_samples,
                 LatencySample{t_ns, latency_ns});
}

void StageRecorder::record_capture_to_map(std::chrono::nanoseconds latency) {
  record_capture_to_map(steady_now_ns() - latency.count(), latency);
}

void StageRecorder::record_capture_to_plan(std::chrono::nanoseconds latency) {
  record_capture_to_plan(steady_now_ns() - latency.count(), latency);
}

void StageRecorder::record_capture_to_map(std::int64_t capture_ns,
                                          std::chrono::nanoseconds latency) {
  const std::lock_guard lock(end_to_end_mutex_);
  add_end_to_end(capture_to_map_, capture_to_map_series_, capture_ns, latency.count());
}

void StageRecorder::record_capture_to_plan(std::int64_t capture_ns,
                                           std::chrono::nanoseconds latency) {
  const std::lock_guard lock(end_to_end_mutex_);
  add_end_to_end(capture_to_plan_, capture_to_plan_series_, capture_ns, latency.count());
}

void StageRecorder::record_latency(std::string_view name, std::chrono::nanoseconds latency) {
  const std::lock_guard lock(latencies_mutex_);
  auto it = latencies_.find(name);
  if (it == latencies_.end()) {
    it = latencies_.emplace(std::string(name), LatencyHistogram(limits_.max_latency_samples)).first;
  }
  it->second.add(latency.count());
}

void StageRecorder::record_queue_depth(std::string_view queue, std::int64_t t_ns,
                                       std::size_t depth) {
  const std::lock_guard lock(queues_mutex_);
  auto it = queues_.find(queue);
  if (it == queues_.end()) it = queues_.emplace(std::string(queue), DepthSeries{}).first;
  DepthSeries& s = it->second;
  const std::uint64_t index = s.recorded++;
  s.max_depth = std::max(s.max_depth, depth);
  s.depth_sum += static_cast<long double>(depth);
  append_bounded(s.series, s.stride, index, limits_.max_depth_samples, DepthSample{t_ns, depth});
}

std::uint64_t StageRecorder::deadline_misses(Stage stage) const {
  const StageData& d = data(stage);
  const std::lock_guard lock(d.mutex);
  return d.misses;
}

std::chrono::nanoseconds StageRecorder::budget(Stage stage) const {
  return std::chrono::nanoseconds(data(stage).budget_ns);  // const after construction
}

RecorderReport StageRecorder::report() const {
  RecorderReport r;
  for (int i = 0; i < kStageCount; ++i) {
    const auto stage = static_cast<Stage>(i);
    const StageData& d = data(stage);
    StageReport& s = r.stages[static_cast<std::size_t>(i)];
    s.name = std::string(stage_name(stage));
    s.budget_ns = d.budget_ns;
    const std::lock_guard lock(d.mutex);
    s.service = d.service.summary();
    s.queue_wait = d.queue_wait.summary();
    s.deadline_misses = d.misses;
    s.service_bins = d.service_bins;
  }
  {
    const std::lock_guard lock(end_to_end_mutex_);
    r.capture_to_map = capture_to_map_.summary();
    r.capture_to_plan = capture_to_plan_.summary();
    r.capture_to_map_series = {capture_to_map_series_.recorded, capture_to_map_series_.stride,
                               capture_to_map_series_.series};
    r.capture_to_plan_series = {capture_to_plan_series_.recorded, capture_to_plan_series_.stride,
                                capture_to_plan_series_.series};
  }
  {
    const std::lock_guard lock(latencies_mutex_);
    for (const auto& [name, h] : latencies_) r.latencies.emplace(name, h.summary());
  }
  const std::lock_guard lock(queues_mutex_);
  for (const auto& [name, s] : queues_) {
    QueueDepthReport q;
    q.name = name;
    q.recorded = s.recorded;
    q.max_depth = s.max_depth;
    q.mean_depth = s.recorded == 0
                       ? 0.0
                       : static_cast<double>(s.depth_sum / static_cast<long double>(s.recorded));
    q.stride = s.stride;
    q.series = s.series;
    r.queues.push_back(std::move(q));
  }
  return r;
}

nlohmann::json to_json(const RecorderReport& report, std::int64_t origin_ns) {
  nlohmann::json stages = nlohmann::json::object();
  for (const StageReport& s : report.stages) {
    stages[s.name] = {{"budget_ms", ms(s.budget_ns)},
                      {"service", s.service},
                      {"queue_wait", s.queue_wait},
                      {"deadline_misses", s.deadline_misses},
                      {"service_bins", bins_json(s.service_bins)}};
  }
  nlohmann::json queues = nlohmann::json::object();
  for (const QueueDepthReport& q : report.queues) {
    nlohmann::json series = nlohmann::json::array();
    for (const DepthSample& p : q.series) series.push_back({ms(p.t_ns - origin_ns), p.depth});
    queues[q.name] = {{"recorded", q.recorded},
                      {"max_depth", q.max_depth},
                      {"mean_depth", q.mean_depth},
                      {"stride", q.stride},
                      {"series", std::move(series)}};
  }
  nlohmann::json latencies = nlohmann::json::object();
  for (const auto& [name, summary] : report.latencies) latencies[name] = summary;
  return {
      {"stages", std::move(stages)},
      {"end_to_end",
       {{"capture_to_map", report.capture_to_map}, {"capture_to_plan", report.capture_to_plan}}},
      {"end_to_end_series",
       {{"capture_to_map", series_json(report.capture_to_map_series, origin_ns)},
        {"capture_to_plan", series_json(report.capture_to_plan_series, origin_ns)}}},
      {"latencies", std::move(latencies)},
      {"queues", std::move(queues)}};
}

}  // namespace semex::profiling
