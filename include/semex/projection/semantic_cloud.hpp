#pragma once
// The output of the projection stage (docs/architecture.md, Stages and threads): world-frame
// endpoints with their range and class distribution, the free-space rays that have no endpoint, and
// per-reason counts of the pixels that gave no point, for the pipeline to record.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace semex {

// Pixels visited (after the stride) and what became of them. Every visited pixel lands in
// exactly one of valid .. beyond_max_range, so they sum to `pixels`.
struct ProjectionStats {
  std::size_t pixels = 0;            // pixels visited after pixel_stride
  std::size_t valid = 0;             // returns inside [min_range, max_range]
  std::size_t nan = 0;               // depth NaN (no return)
  std::size_t inf = 0;               // depth +inf (no return) or -inf (invalid)
  std::size_t zero = 0;              // depth 0 (no return)
  std::size_t negative = 0;          // finite depth < 0: behind the camera, invalid
  std::size_t below_min_range = 0;   // range < min_range
  std::size_t beyond_max_range = 0;  // range > max_range: free ray, no endpoint
  std::size_t downsampled = 0;       // valid returns merged into another by the voxel filter

  [[nodiscard]] std::size_t invalid() const {
    return nan + inf + zero + negative + below_min_range + beyond_max_range;
  }
  bool operator==(const ProjectionStats&) const = default;
};

struct SemanticCloud {
  std::uint64_t frame_id = 0;
  double stamp = 0.0;                                  // seconds, from the frame
  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();  // camera centre, world frame
  std::vector<Eigen::Vector3f> points;                 // endpoints, world frame
  // |point - origin_W|, metres; for a point downsample_voxels merged, its nearest return's
  // (whose p_hit is the largest; docs/architecture.md, Fusion).
  std::vector<float> ranges;
  // Per point, the returns downsample_voxels merged into it; empty: one each. The fusion
  // weighs a point's distribution by it in the voxel's geometric mean.
  std::vector<std::uint32_t> returns;
  int num_classes = 0;
  std::vector<float> probs;  // num_classes per point, point-major; each row sums to 1
  // Points at exactly max_range along rays that clear free space but end in no endpoint
  // (returns beyond max range; no-return pixels when no_return_as_free is on).
  std::vector<Eigen::Vector3f> free_ray_ends;
  ProjectionStats stats;

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] std::span<const float> probs_of(std::size_t i) const {
    return {probs.data() + i * static_cast<std::size_t>(num_classes),
            static_cast<std::size_t>(num_classes)};
  }
};

}  // namespace semex
