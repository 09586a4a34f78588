#pragma once
// A FrameSource decorator that injects the frame faults of a FaultPlan into the frames of
// another source, and counts each injection (FaultCounts):
//   nan_depth, zero_depth, inf_depth, invalid_frame, wrong_size, bad_pose, pose_jump
//       the frame is spoiled in place (frame_faults.hpp) and delivered
//   drop        the frame is taken from the inner source and thrown away: the next call
//               delivers the frame after it (a camera that lost one)
//   duplicate   the frame is delivered, and the following call delivers a deep copy of it
//               (same id, stamp and images) before taking anything new
//   stall, bad_probs
//               delivered untouched: StallInjector and BadProbsSegmenter act on them later,
//               by the same plan
// The inner source's pacing, camera and unreadable count pass through. Driven by one thread,
// like every source; request_stop() from any.

#include <atomic>
#include <cstdint>
#include <memory>

#include "pipeline/faults/fault_plan.hpp"
#include "pipeline/frame_source.hpp"

namespace semex::pipeline {

class FaultySource final : public FrameSource {
 public:
  // `inner`, `plan` and `counts` must outlive this source.
  FaultySource(FrameSource& inner, const FaultPlan& plan, FaultCounts& counts);

  [[nodiscard]] std::unique_ptr<Frame> next() override;
  [[nodiscard]] PinholeCamera camera() const override { return inner_.camera(); }
  [[nodiscard]] std::uint64_t unreadable() const override { return inner_.unreadable(); }
  void request_stop() override;

  // Frames taken from the inner source, and frames handed out (drops not, duplicates too).
  [[nodiscard]] std::uint64_t pulled() const { return pulled_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t delivered() const {
    return delivered_.load(std::memory_order_relaxed);
  }

 private:
  // Applies the frame's fault; false when the frame is to be dropped.
  [[nodiscard]] bool inject(Frame& frame);

  FrameSource& inner_;
  const FaultPlan& plan_;
  FaultCounts& counts_;
  std::unique_ptr<Frame> duplicate_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> pulled_{0};
  std::atomic<std::uint64_t> delivered_{0};
};

}  // namespace semex::pipeline
