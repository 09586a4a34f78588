#include "profiling/recorder/stage_recorder.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "profiling/recorder/stage_names.hpp"
#include "semex/core/errors.hpp"

namespace semex::profiling {
namespace {

double ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }

}  // namespace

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
    const std::int64_t service = stamps.finished_ns - stamps.started_ns;
    d.service.add(service);
    if (service > d.budget_ns) ++d.misses;
  }
  if (stamps.enqueued_ns != 0 && stamps.started_ns != 0) {
    d.queue_wait.add(stamps.started_ns - stamps.enqueued_ns);
  }
}

void StageRecorder::record_service(Stage stage, std::chrono::nanoseconds service) {
  StageData& d = data(stage);
  const std::lock_guard lock(d.mutex);
  d.service.add(service.count());
  if (service.count() > d.budget_ns) ++d.misses;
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
  if (mapped != 0) capture_to_map_.add(mapped - start);
  if (planned != 0) capture_to_plan_.add(planned - start);
}

void StageRecorder::record_capture_to_map(std::chrono::nanoseconds latency) {
  const std::lock_guard lock(end_to_end_mutex_);
  capture_to_map_.add(latency.count());
}

void StageRecorder::record_capture_to_plan(std::chrono::nanoseconds latency) {
  const std::lock_guard lock(end_to_end_mutex_);
  capture_to_plan_.add(latency.count());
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
  if (index % s.stride != 0) return;
  if (s.series.size() == limits_.max_depth_samples) {
    // Halve the series (keep the points at even positions, i.e. multiples of 2 * stride) and
    // double the stride; `index` is kept only if it is a multiple of the new stride too.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < s.series.size(); i += 2) s.series[kept++] = s.series[i];
    s.series.resize(kept);
    s.stride *= 2;
    if (index % s.stride != 0) return;
  }
  if (s.series.empty()) s.series.reserve(limits_.max_depth_samples);
  s.series.push_back({t_ns, depth});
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
  }
  {
    const std::lock_guard lock(end_to_end_mutex_);
    r.capture_to_map = capture_to_map_.summary();
    r.capture_to_plan = capture_to_plan_.summary();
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
                      {"deadline_misses", s.deadline_misses}};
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
  return {
      {"stages", std::move(stages)},
      {"end_to_end",
       {{"capture_to_map", report.capture_to_map}, {"capture_to_plan", report.capture_to_plan}}},
      {"queues", std::move(queues)}};
}

}  // namespace semex::profiling
