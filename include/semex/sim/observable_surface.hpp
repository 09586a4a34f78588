#pragma once
// Which ground-truth surface voxels some pose the planner may fly can see: the denominator of
// a coverage figure that a run can reach (the deck top above the highest allowed camera, the
// hull's bottom above the keel blocks and the floor under the hull are surface, but no
// allowed pose sees them).
//
// A voxel is observable when at least one of its face samples (compute_surface_samples) is
// seen from one allowed pose:
// - the vehicle centre b lies in the bounds and its collision box (half sizes
//   box_half_horizontal, box_half_horizontal, box_half_vertical: the box that holds the body
//   at every yaw) overlaps no triangle of the scene, and b is inside no solid;
// - at some yaw the sample projects into the image of the camera mounted at T_B_C (pitch
//   and roll of the mount included; the vehicle itself never rolls or pitches);
// - its distance to the camera is in [camera.min_range, max_range], where max_range is the
//   smaller of the camera's range and the range at which a return still marks its voxel
//   occupied under the sensor model (the caller computes it; sim does not depend on mapping);
// - the segment from the camera to the sample hits no triangle (the BVH's ray cast);
// - the viewing ray meets the face at least min_incidence_deg from its plane.
//
// How the poses are sampled, and why visible voxels are not missed:
// - Vehicle centres lie on a lattice over the bounds with a step of at most pose_spacing per
//   axis, faces of the bounds included (a surface just above the bounds' top is seen from the
//   top layer). Each lattice point's box test is done once for all voxels.
// - Yaw is free, so it is chosen per (centre, sample): the yaw that puts the sample on the
//   image's middle column. With the vehicle level and the mount not rolled, that column spans
//   the widest range of elevation for a mount pitched by at most half the vertical field of
//   view, so if any yaw frames the sample this one does; for other mounts the two yaws that
//   put it near the left and right image edges are tried too.
// - The conditions above are open in the camera position except at their limits (range,
//   incidence, bounds), so a sample seen from one pose is seen from a ball of poses around it;
//   the lattice misses it only where that ball is narrower than the lattice step (a view
//   through a gap narrower than about pose_spacing, or from a pose at the limits). The unit
//   tests check that halving pose_spacing and trying every face sample adds at most 1 % of
//   the voxels.
// - Per voxel, the samples are grouped by face normal (a voxel at an edge holds two faces)
//   and up to samples_per_face of each group are tried: the one nearest the group's centre,
//   then the ones farthest from those already taken (the corners of a partly hidden face).
// Candidates are tried nearest first and the search stops at the first pose that sees the
// sample. Parallel over voxels (oneTBB); the result does not depend on the thread count.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "semex/core/pinhole_camera.hpp"
#include "semex/sim/ground_truth.hpp"
#include "semex/sim/scene.hpp"

namespace semex {

// The search settings' checks, shared by ObservabilityParams and the config that sets them:
// incidence in [0, 90) degrees, lattice step in [0.05, 10] m, 1 to 1000 samples per face.
// Throws InvalidField naming the field.
void validate_observability_search(double min_incidence_deg, double pose_spacing,
                                   int samples_per_face);

struct ObservabilityParams {
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();  // vehicle centre (m, world)
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();
  double box_half_horizontal = 0.0;  // m: hypot(hx, hy) of the body's half extents
  double box_half_vertical = 0.0;    // m: hz
  PinholeCamera camera;              // image size, intrinsics, min_range
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();  // optical frame to body
  double max_range = 0.0;           // m: min(camera.max_range, occupied-marking range)
  double min_incidence_deg = 10.0;  // angle between the viewing ray and the face's plane
  double pose_spacing = 0.5;        // m, largest lattice step of the vehicle centres
  int samples_per_face = 4;         // face samples tried per voxel and face normal

  void validate() const;  // throws InvalidField naming the field
};

struct ObservableSurface {
  GroundTruthSurface surface;            // every ground-truth voxel
  std::vector<std::uint8_t> observable;  // per voxel of surface: 1 when some pose sees it

  // The observable voxels as a ground truth of their own (for compute_surface_coverage).
  [[nodiscard]] GroundTruthSurface observable_surface() const;
  [[nodiscard]] std::vector<std::size_t> observable_per_class(int num_classes) const;
  [[nodiscard]] std::size_t observable_count() const;
};

// Marks the voxels of `gt` (compute_surface_voxels(scene, gt.resolution)) that some allowed
// pose sees. Throws InvalidField for bad params, semex::Error when gt's resolution is bad.
[[nodiscard]] std::vector<std::uint8_t> compute_observable_voxels(const Scene& scene,
                                                                  const GroundTruthSurface& gt,
                                                                  const ObservabilityParams& p);

[[nodiscard]] ObservableSurface compute_observable_surface(const Scene& scene, double resolution,
                                                           const ObservabilityParams& p);

// --- Cache -------------------------------------------------------------------------------
// The result depends only on the scene's geometry and classes, the resolution and params, so
// it is kept in a file named by a 64-bit FNV-1a hash of all of them; a mission or a command
// with the same inputs reads it instead of recomputing.

// Hash of everything compute_observable_surface reads (and a format version).
[[nodiscard]] std::uint64_t observability_key(const Scene& scene, double resolution,
                                              const ObservabilityParams& p);

// $SEMEX_CACHE_DIR, else $XDG_CACHE_HOME/semex, else $HOME/.cache/semex, else
// <temp dir>/semex-cache.
[[nodiscard]] std::filesystem::path default_cache_dir();

// <dir>/observable_<16 hex digits of the key>.bin
[[nodiscard]] std::filesystem::path observability_cache_file(const std::filesystem::path& dir,
                                                             std::uint64_t key);

struct ObservableLoad {
  ObservableSurface result;
  bool from_cache = false;
  std::filesystem::path file;  // the cache file read or written
  double compute_s = 0.0;      // seconds spent on the visibility search (0 from the cache)
  std::string warning;         // why an existing cache file was not used (empty: it was)
};

// Reads the cache file for these inputs if it is valid; otherwise computes the result and
// writes the file atomically (the directory is created). A file that is unreadable, truncated,
// of another format or key, or whose voxel count or checksum does not match is reported with a
// warning naming it and replaced. A failure to write is a warning, not an error.
[[nodiscard]] ObservableLoad load_or_compute_observable_surface(const Scene& scene,
                                                                double resolution,
                                                                const ObservabilityParams& p,
                                                                const std::filesystem::path& dir);

}  // namespace semex
