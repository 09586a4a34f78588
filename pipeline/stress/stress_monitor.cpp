#include "pipeline/stress/stress_monitor.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "profiling/recorder/stage_names.hpp"
#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

double ms_between(StressMonitor::Clock::time_point a, StressMonitor::Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string fixed_text(double v, int digits = 1) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

StressBounds validated(StressBounds b) {
  b.validate();
  return b;
}

}  // namespace

void to_json(nlohmann::json& j, const Invariant& i) {
  j = {
      {"name", i.name}, {"ok", i.ok}, {"value", i.value}, {"bound", i.bound}, {"detail", i.detail}};
}

std::uint64_t resident_bytes() {
  std::ifstream in("/proc/self/statm");
  std::uint64_t size = 0;
  std::uint64_t resident = 0;
  if (!(in >> size >> resident)) return 0;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

StressMonitor::StressMonitor(StressBounds bounds, QueueProbe queues, MemoryProbe memory)
    : bounds_(validated(bounds)),
      queue_probe_(std::move(queues)),
      memory_probe_(std::move(memory)) {
  if (!memory_probe_) throw Error("StressMonitor: a memory probe is needed");
}

StressMonitor::~StressMonitor() { stop(); }

void StressMonitor::start(bool with_thread, Clock::time_point now) {
  {
    const std::lock_guard lock(mutex_);
    if (started_) throw Error("StressMonitor: started twice");
    started_ = true;
    start_ = now;
    for (StageState& s : stages_) s.last_activity = s.work_since = now;
  }
  if (with_thread) thread_ = std::thread([this] { run_thread(); });
}

void StressMonitor::stop() {
  if (thread_.joinable()) {
    {
      const std::lock_guard lock(thread_mutex_);
      thread_stop_ = true;
    }
    thread_cv_.notify_all();
    thread_.join();
    sample();
  }
}

void StressMonitor::run_thread() {
  const auto period = std::chrono::milliseconds(bounds_.sample_period_ms);
  auto due = Clock::now() + period;
  std::unique_lock lock(thread_mutex_);
  while (!thread_cv_.wait_until(lock, due, [this] { return thread_stop_; })) {
    lock.unlock();
    sample();
    lock.lock();
    due += period;
    const auto now = Clock::now();
    if (due < now) due = now + period;  // a late sample does not make a burst
  }
}

bool StressMonitor::has_work(int s) const {
  if (stop_requested_) return false;
  if (s == 0) return true;
  return stages_[s - 1].forwarded > stages_[s].finished;
}

void StressMonitor::measure_silence(int s, Clock::time_point now) {
  StageState& st = stages_[s];
  const Clock::time_point from = std::max(st.last_activity, st.work_since);
  st.max_silence_ms = std::max(st.max_silence_ms, ms_between(from, now));
}

void StressMonitor::on_after_stage(Stage stage, FrameOutcome outcome, Clock::time_point now) {
  const int s = static_cast<int>(stage);
  if (s < 0 || s >= kStages) return;
  const std::lock_guard lock(mutex_);
  if (!started_) return;
  if (has_work(s)) measure_silence(s, now);
  StageState& st = stages_[s];
  ++st.finished;
  st.last_activity = now;
  if (outcome == FrameOutcome::kForwarded && s + 1 < kStages) {
    StageState& next = stages_[s + 1];
    if (stages_[s].forwarded == next.finished) next.work_since = now;  // it was idle
    ++st.forwarded;
  }
}

void StressMonitor::on_stop_requested(Clock::time_point now) {
  const std::lock_guard lock(mutex_);
  if (stop_requested_) return;
  for (int s = 0; s < kStages; ++s) {
    if (has_work(s)) measure_silence(s, now);
  }
  stop_requested_ = now;
}

void StressMonitor::sample(Clock::time_point now) {
  std::vector<QueueSample> queues;
  if (queue_probe_) queues = queue_probe_();
  const std::uint64_t rss = memory_probe_();
  const std::lock_guard lock(mutex_);
  if (!started_) return;
  ++samples_;
  for (int s = 0; s < kStages; ++s) {
    if (has_work(s)) measure_silence(s, now);
  }
  for (const QueueSample& q : queues) {
    auto it = std::find_if(queues_.begin(), queues_.end(),
                           [&](const auto& entry) { return entry.first == q.name; });
    if (it == queues_.end()) {
      queues_.emplace_back(q.name, QueueState{});
      it = std::prev(queues_.end());
    }
    QueueState& st = it->second;
    st.capacity = q.capacity;
    st.max_depth = std::max(st.max_depth, q.depth);
    st.max_high_water = std::max(st.max_high_water, q.high_water);
  }
  if (samples_ == 1) memory_first_ = rss;
  if (!memory_baseline_ && ms_between(start_, now) >= bounds_.warmup_s * 1000.0) {
    memory_baseline_ = rss;
    // A mark in the log for whoever watches the run (a test that stops it only once memory
    // growth can be measured).
    spdlog::info("stress: warm-up over after {:.1f} s; memory baseline {:.1f} MiB resident",
                 bounds_.warmup_s, static_cast<double>(rss) / kMiB);
  }
  if (memory_baseline_) memory_peak_ = std::max(memory_peak_, rss);
}

std::vector<Invariant> StressMonitor::invariants() const {
  const std::lock_guard lock(mutex_);
  std::vector<Invariant> out;

  Invariant q{"queue_depth", !queues_.empty(), 0.0, 0.0, ""};
  if (queues_.empty()) {
    q.detail = "no queue was sampled";
  } else {
    double worst = -1.0;
    for (const auto& [name, st] : queues_) {
      const std::size_t seen = std::max(st.max_depth, st.max_high_water);
      const bool ok = seen <= st.capacity;
      q.ok = q.ok && ok;
      const double ratio = st.capacity == 0 ? 1e9 : static_cast<double>(seen) / st.capacity;
      if (ratio > worst) {
        worst = ratio;
        q.value = static_cast<double>(seen);
        q.bound = static_cast<double>(st.capacity);
      }
      q.detail += (q.detail.empty() ? "" : "; ") + name + ": depth max " +
                  std::to_string(st.max_depth) + ", high water " +
                  std::to_string(st.max_high_water) + ", capacity " + std::to_string(st.capacity) +
                  (ok ? "" : " (ABOVE CAPACITY)");
    }
  }
  out.push_back(std::move(q));

  Invariant m{"memory_growth", false, 0.0, bounds_.memory_growth_mib, ""};
  if (!memory_baseline_) {
    m.detail = "not measured: the run ended within the warm-up of " + fixed_text(bounds_.warmup_s) +
               " s (no sample after it)";
  } else if (*memory_baseline_ == 0) {
    m.detail = "not measured: /proc/self/statm is not readable";
  } else {
    const double growth =
        (static_cast<double>(memory_peak_) - static_cast<double>(*memory_baseline_)) / kMiB;
    m.value = std::max(0.0, growth);
    m.ok = m.value <= bounds_.memory_growth_mib;
    m.detail = "resident " + fixed_text(static_cast<double>(*memory_baseline_) / kMiB) +
               " MiB after the warm-up of " + fixed_text(bounds_.warmup_s) + " s, peak " +
               fixed_text(static_cast<double>(memory_peak_) / kMiB) + " MiB: grew " +
               fixed_text(m.value, 3) + " MiB (bound " + fixed_text(bounds_.memory_growth_mib, 3) +
               ")";
  }
  out.push_back(std::move(m));

  Invariant w{"stage_silence", true, 0.0, static_cast<double>(bounds_.watchdog_ms), ""};
  std::string longest;
  for (int s = 0; s < kStages; ++s) {
    const double silence = stages_[s].max_silence_ms;
    const std::string name(profiling::stage_name(static_cast<Stage>(s)));
    if (silence > bounds_.watchdog_ms) w.ok = false;
    if (silence >= w.value) {
      w.value = silence;
      longest = name;
    }
    w.detail += (w.detail.empty() ? "" : ", ") + name + " " + fixed_text(silence) + " ms";
  }
  w.detail = "longest silence with frames to work on: " + longest + " " + fixed_text(w.value) +
             " ms (bound " + std::to_string(bounds_.watchdog_ms) + " ms); " + w.detail;
  out.push_back(std::move(w));
  return out;
}

nlohmann::json StressMonitor::to_json() const {
  const std::lock_guard lock(mutex_);
  nlohmann::json stages = nlohmann::json::object();
  for (int s = 0; s < kStages; ++s) {
    const StageState& st = stages_[s];
    stages[std::string(profiling::stage_name(static_cast<Stage>(s)))] = {
        {"finished", st.finished},
        {"forwarded", st.forwarded},
        {"max_silence_ms", st.max_silence_ms}};
  }
  nlohmann::json queues = nlohmann::json::object();
  for (const auto& [name, st] : queues_) {
    queues[name] = {{"capacity", st.capacity},
                    {"max_depth", st.max_depth},
                    {"max_high_water", st.max_high_water}};
  }
  nlohmann::json memory = {{"first_mib", static_cast<double>(memory_first_) / kMiB},
                           {"warmup_s", bounds_.warmup_s}};
  if (memory_baseline_) {
    memory["baseline_mib"] = static_cast<double>(*memory_baseline_) / kMiB;
    memory["peak_mib"] = static_cast<double>(memory_peak_) / kMiB;
  }
  return {{"samples", samples_},
          {"sample_period_ms", bounds_.sample_period_ms},
          {"memory", memory},
          {"stages", stages},
          {"queues", queues}};
}

}  // namespace semex::pipeline
