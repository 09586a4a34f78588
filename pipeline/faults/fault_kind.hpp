#pragma once
// The fault classes of `semex stress` (docs/architecture.md, Faults and stress), by name, and what
// the pipeline is to make of each: survive it (the frame is fused, or the run goes on), or reject
// the frame at a given stage with a given reason (a frame accounting key).
//
//   nan_depth, zero_depth, inf_depth   a rectangular patch of NaN / 0 / +inf depth: "no
//                                      return" pixels, skipped by projection; survived
//   invalid_frame                      every depth pixel invalid: projection, no_valid_depth
//   wrong_size                         images of another size: capture, wrong_size
//   bad_pose                           NaN in T_W_C, or a rotation that is not rigid:
//                                      capture, bad_pose
//   pose_jump                          the frame's pose teleported: capture, pose_jump
//   drop                               the source skips the frame: never captured
//   duplicate                          the same frame (id, stamp) delivered twice: the copy
//                                      is rejected by capture, stale_stamp
//   stall                              a stage sleeps on the frame for a configured time (or
//                                      the planner before a plan: StallInjector)
//                                      (PipelineHooks::before_stage); survived
//   bad_probs                          class probability planes that do not sum to one
//                                      (a Segmenter decorator): projection,
//                                      probability_not_normalised

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace semex::pipeline {

enum class FaultKind : int {
  kNanDepth = 0,
  kZeroDepth,
  kInfDepth,
  kInvalidFrame,
  kWrongSize,
  kBadPose,
  kPoseJump,
  kDrop,
  kDuplicate,
  kStall,
  kBadProbs,
};
inline constexpr int kFaultKindCount = 11;

inline constexpr std::array<FaultKind, kFaultKindCount> kAllFaultKinds = {
    FaultKind::kNanDepth,  FaultKind::kZeroDepth, FaultKind::kInfDepth, FaultKind::kInvalidFrame,
    FaultKind::kWrongSize, FaultKind::kBadPose,   FaultKind::kPoseJump, FaultKind::kDrop,
    FaultKind::kDuplicate, FaultKind::kStall,     FaultKind::kBadProbs};

// "nan_depth", ... (the words of --faults).
[[nodiscard]] std::string_view to_string(FaultKind kind);
// The fault named `name`; nullopt for any other word.
[[nodiscard]] std::optional<FaultKind> fault_from_string(std::string_view name);
// "nan_depth, zero_depth, ..., bad_probs", for messages.
[[nodiscard]] std::string fault_names();

// Where the pipeline rejects a frame carrying the fault (stage name, accounting reason);
// nullopt when the fault is to be survived (or, for drop, never reaches the pipeline).
struct ExpectedRejection {
  std::string_view stage;
  std::string_view reason;
};
[[nodiscard]] std::optional<ExpectedRejection> expected_rejection(FaultKind kind);

}  // namespace semex::pipeline
