#include "pipeline/faults/faulty_source.hpp"

#include <spdlog/spdlog.h>

#include <limits>
#include <string>

#include "pipeline/faults/frame_faults.hpp"

namespace semex::pipeline {

FaultySource::FaultySource(FrameSource& inner, const FaultPlan& plan, FaultCounts& counts)
    : inner_(inner), plan_(plan), counts_(counts) {}

void FaultySource::request_stop() {
  stop_.store(true, std::memory_order_release);
  inner_.request_stop();
}

bool FaultySource::inject(Frame& frame) {
  const std::optional<FaultKind> fault = plan_.fault_for(frame.id);
  if (!fault) return true;
  std::mt19937_64 rng = plan_.rng_for(frame.id);
  const FaultOptions& o = plan_.options();
  std::string what;
  switch (*fault) {
    case FaultKind::kNanDepth:
      what = add_depth_patch(frame, std::numeric_limits<float>::quiet_NaN(), o.patch_fraction, rng);
      break;
    case FaultKind::kZeroDepth:
      what = add_depth_patch(frame, 0.0f, o.patch_fraction, rng);
      break;
    case FaultKind::kInfDepth:
      what = add_depth_patch(frame, std::numeric_limits<float>::infinity(), o.patch_fraction, rng);
      break;
    case FaultKind::kInvalidFrame:
      what = invalidate_depth(frame, rng);
      break;
    case FaultKind::kWrongSize:
      what = resize_images(frame, rng);
      break;
    case FaultKind::kBadPose:
      what = spoil_pose(frame, rng);
      break;
    case FaultKind::kPoseJump:
      what = teleport(frame, o.pose_jump_m, rng);
      break;
    case FaultKind::kDrop:
      counts_.add(FaultKind::kDrop);
      spdlog::debug("fault drop: frame {} skipped", frame.id);
      return false;
    case FaultKind::kDuplicate:
      // Counted when the copy goes out (a stop may come first).
      duplicate_ = std::make_unique<Frame>(copy_frame(frame));
      return true;
    case FaultKind::kStall:
    case FaultKind::kBadProbs:
      return true;  // applied downstream by the same plan
  }
  counts_.add(*fault);
  spdlog::debug("fault {}: frame {}: {}", to_string(*fault), frame.id, what);
  return true;
}

std::unique_ptr<Frame> FaultySource::next() {
  if (stop_.load(std::memory_order_acquire)) return nullptr;
  if (duplicate_) {
    counts_.add(FaultKind::kDuplicate);
    spdlog::debug("fault duplicate: frame {} delivered again", duplicate_->id);
    delivered_.fetch_add(1, std::memory_order_relaxed);
    return std::move(duplicate_);
  }
  while (std::unique_ptr<Frame> frame = inner_.next()) {
    pulled_.fetch_add(1, std::memory_order_relaxed);
    if (!inject(*frame)) continue;
    delivered_.fetch_add(1, std::memory_order_relaxed);
    return frame;
  }
  return nullptr;
}

}  // namespace semex::pipeline
