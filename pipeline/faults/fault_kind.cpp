#include "pipeline/faults/fault_kind.hpp"

#include "pipeline/frame_validator.hpp"
#include "profiling/recorder/stage_names.hpp"
#include "semex/projection/cloud_projector.hpp"

namespace semex::pipeline {
namespace {

constexpr std::array<std::string_view, kFaultKindCount> kNames = {
    "nan_depth", "zero_depth", "inf_depth", "invalid_frame", "wrong_size", "bad_pose",
    "pose_jump", "drop",       "duplicate", "stall",         "bad_probs"};

}  // namespace

std::string_view to_string(FaultKind kind) { return kNames[static_cast<std::size_t>(kind)]; }

std::optional<FaultKind> fault_from_string(std::string_view name) {
  for (const FaultKind k : kAllFaultKinds) {
    if (to_string(k) == name) return k;
  }
  return std::nullopt;
}

std::string fault_names() {
  std::string s;
  for (const FaultKind k : kAllFaultKinds) s += (s.empty() ? "" : ", ") + std::string(to_string(k));
  return s;
}

std::optional<ExpectedRejection> expected_rejection(FaultKind kind) {
  switch (kind) {
    case FaultKind::kInvalidFrame:
      return ExpectedRejection{profiling::stage_name(Stage::kProjection),
                               to_string(RejectReason::kNoValidDepth)};
    case FaultKind::kWrongSize:
      return ExpectedRejection{profiling::stage_name(Stage::kCapture), kRejectWrongSize};
    case FaultKind::kBadPose:
      return ExpectedRejection{profiling::stage_name(Stage::kCapture), kRejectBadPose};
    case FaultKind::kPoseJump:
      return ExpectedRejection{profiling::stage_name(Stage::kCapture), kRejectPoseJump};
    case FaultKind::kDuplicate:
      return ExpectedRejection{profiling::stage_name(Stage::kCapture), kRejectStaleStamp};
    case FaultKind::kBadProbs:
      return ExpectedRejection{profiling::stage_name(Stage::kProjection),
                               to_string(RejectReason::kProbabilityNotNormalised)};
    default:
      return std::nullopt;
  }
}

}  // namespace semex::pipeline
