#pragma once
// Renders the scene for a camera pose: shaded BGR, depth (optical-axis z, metres, with the
// axial noise model) and ground-truth class labels.
//
// Method: z-buffer rasterisation rather than ray tracing, because one 512 x 288 frame must
// take < 10 ms on two cores. The scene BVH culls triangles to the view frustum; triangles
// are clipped at a near plane, projected, and rasterised in row bands in parallel (oneTBB),
// each band then shaded in a deferred pass (texture, sun with shadow map, ambient, specular,
// haze, exposure). Depth at a pixel is exact for the planar triangle seen through its centre.

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>

#include "semex/core/camera_config.hpp"
#include "semex/core/frame.hpp"
#include "semex/sim/scene.hpp"
#include "semex/sim/shadow_map.hpp"

namespace semex {

struct RenderedImages {
  cv::Mat bgr;     // CV_8UC3
  cv::Mat depth;   // CV_32FC1, 0 = no return (sky, closer than min_range, beyond max_range)
  cv::Mat labels;  // CV_8UC1 class ids; sky pixels get `sky_class`
};

class Renderer {
 public:
  // `sky_class` labels pixels that hit nothing (the id of "sky" in classes.yaml).
  Renderer(Scene scene, CameraConfig camera, int sky_class = 0);

  // Camera pose from the body pose and the camera mount (T_W_C = T_W_B * T_B_C).
  [[nodiscard]] RenderedImages render_body(const Eigen::Isometry3d& T_W_B,
                                           std::uint64_t noise_seed) const;
  [[nodiscard]] RenderedImages render(const Eigen::Isometry3d& T_W_C,
                                      std::uint64_t noise_seed) const;
  // Renders into a frame (images, T_W_C) for the pipeline.
  void render_frame(const Eigen::Isometry3d& T_W_B, std::uint64_t noise_seed, Frame& frame) const;

  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] const CameraConfig& camera_config() const { return camera_config_; }
  [[nodiscard]] const PinholeCamera& camera() const { return camera_; }

 private:
  Scene scene_;
  CameraConfig camera_config_;
  PinholeCamera camera_;
  Eigen::Isometry3d T_B_C_;
  int sky_class_;
  ShadowMap shadows_;
};

}  // namespace semex
