#pragma once
// Semantic clouds of the default shipyard for the fusion tests: frames rendered along a short
// flight past the vessel's stern, with ground-truth labels turned into class probabilities
// (confidence 0.8), projected with the default camera and projection config.

#include <cmath>
#include <vector>

#include "pipeline/app_config.hpp"
#include "semex/projection/cloud_projector.hpp"
#include "semex/segmentation/label_probabilities.hpp"
#include "semex/sim/renderer.hpp"

namespace semex::test {

inline const app::AppConfig& default_app_config() {
  static const app::AppConfig config =
      app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  return config;
}

// `count` clouds from body poses along a line at 3 m height, yawing towards the vessel.
inline std::vector<SemanticCloud> rendered_clouds(int count, int first_seed = 1) {
  const app::AppConfig& config = default_app_config();
  const Renderer renderer(config.scene, config.camera, config.sky_class);
  const CloudProjector projector(config.projection, config.camera.intrinsics(),
                                 config.classes.size());
  std::vector<SemanticCloud> clouds;
  for (int i = 0; i < count; ++i) {
    Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
    T_W_B.translation() = Eigen::Vector3d(12.0 + 1.5 * i, 3.0 + 0.3 * i, 3.0);
    T_W_B.linear() = Eigen::AngleAxisd((25.0 + 4.0 * i) * M_PI / 180.0, Eigen::Vector3d::UnitZ())
                         .toRotationMatrix();
    Frame frame;
    frame.id = static_cast<std::uint64_t>(i);
    renderer.render_frame(T_W_B, static_cast<std::uint64_t>(first_seed + i), frame);
    frame.class_probs = label_probabilities(frame.labels, config.classes.size(), 0.8f);
    ProjectionResult r = projector.project(frame);
    if (r.ok()) clouds.push_back(std::move(r.cloud));
  }
  return clouds;
}

}  // namespace semex::test
