#pragma once
// Projection stage: depth + K class-probability planes + intrinsics + T_W_C -> a semantic
// point cloud in the world frame (docs/architecture.md, Stages and threads, Fusion). Bad frames are
// rejected with a reason, never thrown, so the pipeline can count them.

#include <string>
#include <string_view>

#include "semex/core/frame.hpp"
#include "semex/core/pinhole_camera.hpp"
#include "semex/projection/projection_config.hpp"
#include "semex/projection/semantic_cloud.hpp"

namespace semex {

enum class RejectReason {
  kNone,
  kWrongDepthType,            // depth missing or not CV_32FC1
  kWrongImageSize,            // depth or a probability plane not the camera's width x height
  kWrongClassCount,           // number of probability planes != num_classes
  kWrongProbabilityType,      // a probability plane not CV_32FC1
  kNonFinitePose,             // T_W_C holds NaN or inf
  kProbabilityNotNormalised,  // |sum_k P_k - 1| > probability_tolerance at a valid pixel
  kProbabilityNegative,       // some P_k < 0 at a valid pixel
  kProbabilityNonFinite,      // some P_k NaN or inf at a valid pixel
  // No pixel (of those visited with pixel_stride) holds a return at all: every depth is NaN,
  // 0, inf or negative. A camera with a view of the dock always sees the floor, so such a
  // frame is a sensor failure; fused, it would clear the whole frustum up to max range
  // (no_return_as_free) and erase what the map holds there. Only with
  // ProjectionConfig::reject_without_returns (the default).
  kNoValidDepth,
};

// Stable snake_case name, for counters and logs ("probability_negative").
[[nodiscard]] std::string_view to_string(RejectReason reason);

struct ProjectionResult {
  RejectReason reason = RejectReason::kNone;
  std::string detail;  // empty when accepted; names the frame id (and pixel) otherwise
  // The cloud when accepted; when rejected only frame_id and stamp are set.
  SemanticCloud cloud;

  [[nodiscard]] bool ok() const { return reason == RejectReason::kNone; }
};

class CloudProjector {
 public:
  // Throws InvalidField for a bad config, semex::Error for a bad camera or num_classes < 1.
  CloudProjector(ProjectionConfig config, PinholeCamera camera, int num_classes);

  // Points come out in row-major pixel order (or voxel-key order when downsampling), the
  // same whatever the TBB thread count. Never throws for bad frame content.
  [[nodiscard]] ProjectionResult project(const Frame& frame) const;

  [[nodiscard]] const ProjectionConfig& config() const { return config_; }
  [[nodiscard]] const PinholeCamera& camera() const { return camera_; }
  [[nodiscard]] int num_classes() const { return num_classes_; }

 private:
  [[nodiscard]] ProjectionResult check_inputs(const Frame& frame) const;

  ProjectionConfig config_;
  PinholeCamera camera_;
  int num_classes_;
};

}  // namespace semex
