#pragma once
// Renders the samples of a segmentation dataset (semex dataset, semex eval-seg): for sample
// i of a split, a scene variant (placement jitter, clutter, materials, light: the
// domain randomisation) and a random camera pose over the workspace, rendered to BGR and
// ground-truth labels. Everything is drawn from (seed, split, i), so any sample can be
// re-rendered alone and the splits never share a draw.

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "semex/core/camera_config.hpp"
#include "semex/core/class_set.hpp"
#include "semex/core/config/config_document.hpp"
#include "semex/sim/domain_randomization.hpp"
#include "semex/sim/scene.hpp"

namespace semex {

enum class DatasetSplit { kTrain, kVal, kTest };

[[nodiscard]] std::string_view to_string(DatasetSplit split);
// Throws Error naming the accepted values.
[[nodiscard]] DatasetSplit parse_dataset_split(std::string_view text);

struct DatasetPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // body, world frame
  double yaw = 0.0;                                    // rad
  double pitch = 0.0;                                  // rad, positive = camera looks down
};

struct DatasetSample {
  std::uint64_t seed = 0;  // the sample's own seed (scene variant, pose, noise)
  DatasetPose pose;
  cv::Mat bgr;     // CV_8UC3
  cv::Mat labels;  // CV_8UC1 class ids
};

class DatasetSampler {
 public:
  // `scene_source` holds the `scene` map to vary (the app config, or a separate scene file
  // for the test split). `randomize` false renders the scene as written (poses still vary).
  DatasetSampler(ConfigDocument scene_source, ClassSet classes, CameraConfig camera,
                 DomainRandomizationConfig randomization, bool randomize, DatasetSplit split,
                 std::uint64_t seed);

  [[nodiscard]] DatasetSample render(int index) const;
  [[nodiscard]] std::uint64_t sample_seed(int index) const;

 private:
  ConfigDocument scene_source_;
  ClassSet classes_;
  CameraConfig camera_;
  DomainRandomizationConfig randomization_;
  bool randomize_;
  // Without randomisation every sample sees the same scene: loaded once, not per sample.
  std::optional<Scene> fixed_scene_;
  DatasetSplit split_;
  std::uint64_t seed_;
  int sky_class_ = 0;
  int vessel_class_ = -1;  // look_at_class and shared_appearance_class, where painted alike
  int shared_class_ = -1;
};

}  // namespace semex
