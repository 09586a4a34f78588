#include "pipeline/faults/stall_injector.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <chrono>

#include "profiling/recorder/stage_names.hpp"

namespace semex::pipeline {

std::optional<Stage> StallInjector::stalled_stage(std::uint64_t frame_id) const {
  if (plan_.fault_for(frame_id) != FaultKind::kStall) return std::nullopt;
  constexpr std::array<Stage, 4> kStages = {Stage::kCapture, Stage::kSegmentation,
                                            Stage::kProjection, Stage::kFusion};
  std::mt19937_64 rng = plan_.rng_for(frame_id);
  return kStages[std::uniform_int_distribution<std::size_t>(0, kStages.size() - 1)(rng)];
}

bool StallInjector::plan_stalls(int iteration) const {
  return iteration >= 0 &&
         plan_.fault_for(kPlanKeyBase + static_cast<std::uint64_t>(iteration)) == FaultKind::kStall;
}

void StallInjector::before(Stage stage, const Frame& frame) {
  if (stalled_stage(frame.id) != stage) return;
  counts_.add(FaultKind::kStall);
  spdlog::debug("fault stall: {} sleeps {} ms on frame {}", profiling::stage_name(stage),
                plan_.options().stall_ms, frame.id);
  sleep();
}

void StallInjector::before_plan(int iteration) {
  if (!plan_stalls(iteration)) return;
  counts_.add(FaultKind::kStall);
  spdlog::debug("fault stall: planning sleeps {} ms before plan {}", plan_.options().stall_ms,
                iteration);
  sleep();
}

void StallInjector::sleep() {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, std::chrono::milliseconds(plan_.options().stall_ms),
               [this] { return stopped_; });
}

void StallInjector::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  cv_.notify_all();
}

}  // namespace semex::pipeline
