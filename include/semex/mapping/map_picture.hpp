#pragma once
// Pictures of the semantic map for people: the occupied voxels as class-coloured cubes from a
// perspective camera, and a top-down height-shaded view of the workspace. Not metric
// products (the PLY / .ot exports are): they exist so a run can be judged at a glance.
// Like the queries, rendering reads the tree only: run it under the map's shared lock.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>

#include "semex/core/class_colours.hpp"
#include "semex/mapping/semantic_octree.hpp"

namespace semex {

// Brightness factor of a cube face by its outward normal, in the order +x, -x, +y, -y, +z,
// -z: the top brightest, the bottom darkest, the sides in between and unequal so that two
// adjacent visible faces of a cube never share a shade (that is what makes the 3-D shape
// read without a lighting model). A face's colour is saturate_cast<uchar>(class * factor).
inline constexpr std::array<float, 6> kFaceShade = {0.85f, 0.70f, 0.78f, 0.62f, 1.00f, 0.45f};

struct PerspectiveView {
  Eigen::Vector3f eye{-6.0f, -8.0f, 6.0f};   // camera centre, world frame (metres)
  Eigen::Vector3f target{0.0f, 0.0f, 0.0f};  // looked-at point: lands at the image centre
  Eigen::Vector3f up{0.0f, 0.0f, 1.0f};      // world direction shown as "up" in the image
  float vertical_fov_deg = 50.0f;            // (0, 170); square pixels
  int width = 1024;                          // pixels, [1, 8192]
  int height = 768;
  // Faces closer than this to the camera plane are clipped (metres, > 0).
  float near_clip = 0.05f;
  cv::Vec3b background_bgr{224, 224, 224};
  // When set, only leaves intersecting this box are drawn (e.g. the workspace, so the
  // floor outside it does not fill the picture).
  std::optional<Eigen::AlignedBox3f> bounds;

  // Throws InvalidField for an out-of-range field, eye == target, or `up` parallel to the
  // viewing direction (no defined image "up").
  void validate() const;
};

struct TopView {
  // Ground sampling: metres per pixel when > 0; otherwise derived from `width`.
  double metres_per_pixel = 0.0;
  int width = 1024;  // pixels across the workspace's x extent, when metres_per_pixel is 0
  cv::Vec3b background_bgr{224, 224, 224};  // columns with no occupied voxel

  void validate() const;  // throws InvalidField
};

// A top-view pixel's colour is the class colour times
//   kTopMinShade + (1 - kTopMinShade) * t,  t = clamp((z_top - min.z) / (max.z - min.z), 0, 1)
// with z_top the top face of the column's highest occupied leaf and min/max the workspace:
// low things dark, high things bright (t = 1 for a flat workspace).
inline constexpr float kTopMinShade = 0.4f;

// The occupied leaves (pruned ones at their size) as cubes in their most likely class's
// colour, flat-shaded per face (kFaceShade), z-buffered, on background_bgr. Faces crossing
// the near plane are clipped against it. CV_8UC3 (BGR), height x width. Throws InvalidField
// when view.validate() does.
[[nodiscard]] cv::Mat render_perspective(const SemanticOcTree& tree, const ClassColours& colours,
                                         const PerspectiveView& view);

// Looking straight down (-z) at the workspace: image x = world +x, image up = world +y, so
// pixel (col, row) has its centre at x = min.x + (col + 0.5) m, y = max.y - (row + 0.5) m,
// m = metres per pixel; size ceil(extent_x / m) x ceil(extent_y / m). Each pixel shows the
// highest occupied leaf intersecting the workspace whose footprint covers the pixel centre
// (a leaf smaller than a pixel still marks the pixel holding its centre), shaded by height
// (kTopMinShade). Throws InvalidField when view.validate() does, std::invalid_argument for
// an empty or non-finite workspace or an image beyond 16384 pixels a side.
[[nodiscard]] cv::Mat render_top_view(const SemanticOcTree& tree, const ClassColours& colours,
                                      const Eigen::AlignedBox3f& workspace,
                                      const TopView& view = {});

// A camera that sees the whole workspace obliquely from above its (-x, -y) corner, aimed
// at its centre, drawing only voxels inside it. Throws std::invalid_argument for an empty
// workspace.
[[nodiscard]] PerspectiveView overview_camera(const Eigen::AlignedBox3f& workspace,
                                              int width = 1024, int height = 768);

// Writes <out_dir>/map_perspective.png (overview_camera) and <out_dir>/map_top.png
// (render_top_view with defaults), each atomically; creates out_dir if needed. Throws
// IoError naming the directory or file that cannot be written.
void write_map_pictures(const SemanticOcTree& tree, const ClassColours& colours,
                        const Eigen::AlignedBox3f& workspace, const std::filesystem::path& out_dir);

}  // namespace semex
