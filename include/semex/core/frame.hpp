#pragma once
// One RGB-D frame with its pose, as it moves through the stages. Frames travel as
// std::unique_ptr<Frame>; no two stages hold the same frame.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace semex {

enum class Stage : int { kCapture = 0, kSegmentation, kProjection, kFusion, kPlanning };
inline constexpr int kStageCount = 5;

// steady_clock nanoseconds; 0 = not reached.
struct StageStamps {
  std::int64_t enqueued_ns = 0;  // pushed into the stage's input queue
  std::int64_t started_ns = 0;   // taken out of the queue by the stage
  std::int64_t finished_ns = 0;  // stage done with it
};

struct Frame {
  std::uint64_t id = 0;
  double stamp = 0.0;  // seconds (sensor time)
  Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  cv::Mat bgr;     // CV_8UC3
  cv::Mat depth;   // CV_32FC1, metres along the optical axis; 0 or NaN = no return
  cv::Mat labels;  // CV_8UC1 class ids (ground truth from the simulator); may be empty
  std::vector<cv::Mat> class_probs;  // K planes of CV_32FC1, filled by segmentation
  std::array<StageStamps, kStageCount> stamps{};

  [[nodiscard]] StageStamps& at(Stage s) { return stamps[static_cast<int>(s)]; }
};

}  // namespace semex
