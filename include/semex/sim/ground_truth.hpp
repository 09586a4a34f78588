#pragma once
// Ground truth for coverage metrics: the voxels (at a given resolution) that hold an
// observable surface of the scene, each with the class of that surface.
//
// Voxel convention, as OctoMap keys: voxel index = floor(p / resolution) per axis. A face
// point is taken 2 mm in front of the face, so a surface lying exactly on a voxel boundary
// belongs to the voxel on its free side (the floor's top z = 0 to the voxel above it, a wall
// face at y = 30 m to the voxel below it).
//
// Which surfaces count as observable:
// - only voxels whose centre lies inside the workspace bounds (where the drone flies and
//   the map is kept);
// - a face point counts only if the space just in front of it (2 mm along the outward
//   normal) is not inside another solid object: this drops faces resting on the floor
//   (container bottoms, the floor under them), faces resting on other objects (the hull's
//   keel on its blocks, stacked containers) and faces buried inside other solids.
// Line-of-sight from free space is not checked: a surface in a closed pocket still counts.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "semex/sim/scene.hpp"

namespace semex {

struct SurfaceVoxel {
  Eigen::Vector3i index;  // floor(centre / resolution)
  int class_id = 0;
};

struct GroundTruthSurface {
  double resolution = 0.0;
  std::vector<SurfaceVoxel> voxels;  // sorted by index (x, then y, then z), unique

  [[nodiscard]] std::vector<std::size_t> count_per_class(int num_classes) const;
  [[nodiscard]] Eigen::Vector3d centre(const SurfaceVoxel& v) const {
    return (v.index.cast<double>().array() + 0.5).matrix() * resolution;
  }
};

[[nodiscard]] inline Eigen::Vector3i voxel_index(const Eigen::Vector3d& p, double resolution) {
  return {static_cast<int>(std::floor(p.x() / resolution)),
          static_cast<int>(std::floor(p.y() / resolution)),
          static_cast<int>(std::floor(p.z() / resolution))};
}

// Samples every triangle on a grid of step resolution / 3 and keeps the voxels of the
// observable samples; a voxel touched by several classes takes the class with the most
// samples (ties: lower class id). Parallel over triangles (oneTBB); deterministic.
[[nodiscard]] GroundTruthSurface compute_surface_voxels(const Scene& scene, double resolution);

// One face sample that compute_surface_voxels keeps: the point 2 mm in front of the face,
// the face's outward unit normal, its voxel and the class of its object.
struct SurfaceSample {
  Eigen::Vector3i index;
  Eigen::Vector3f point;
  Eigen::Vector3f normal;
  int class_id = 0;
};

// Every face sample compute_surface_voxels counts, sorted by voxel index as its voxels are
// (within a voxel in triangle order): the voxels they name are exactly that function's.
// For tests of a voxel's visibility (observable_surface.hpp). Deterministic.
[[nodiscard]] std::vector<SurfaceSample> compute_surface_samples(const Scene& scene,
                                                                 double resolution);

}  // namespace semex
