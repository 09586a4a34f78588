#pragma once
// The stall fault: on the frames the FaultPlan gives `stall`, one stage (capture,
// segmentation, projection or fusion, drawn per frame from the plan) sleeps for
// options().stall_ms in its before_stage hook before working on the frame. The planning
// stage, which works on plans rather than frames, stalls the same way before plan i when the
// plan gives `stall` to the key kPlanKeyBase + i (a key no frame id reaches): a planner that
// takes stall_ms longer, while the vehicle flies on and the mapping stages keep fusing. The
// sleep ends early on stop(), so a stall never holds up a stop request. Counts each stall.

#include <condition_variable>
#include <mutex>
#include <optional>

#include "pipeline/faults/fault_plan.hpp"
#include "semex/core/frame.hpp"

namespace semex::pipeline {

class StallInjector {
 public:
  // `plan` and `counts` must outlive the injector.
  StallInjector(const FaultPlan& plan, FaultCounts& counts) : plan_(plan), counts_(counts) {}

  static constexpr std::uint64_t kPlanKeyBase = std::uint64_t{1} << 62;

  // The stage that stalls on frame `frame_id`; nullopt when the frame has no stall.
  [[nodiscard]] std::optional<Stage> stalled_stage(std::uint64_t frame_id) const;
  // Whether plan `iteration` (1-based) stalls.
  [[nodiscard]] bool plan_stalls(int iteration) const;
  // Call from stage `stage`'s before_stage hook (any stage thread).
  void before(Stage stage, const Frame& frame);
  // Call from the planning stage's before_plan hook.
  void before_plan(int iteration);
  // Ends every stall now and later ones at once.
  void stop();

 private:
  void sleep();  // stall_ms, or until stop()

  const FaultPlan& plan_;
  FaultCounts& counts_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopped_ = false;
};

}  // namespace semex::pipeline
