#pragma once
// config/mapping.yaml: the semantic octree and how frames are fused into it.

#include <string_view>

namespace semex {

class ConfigReader;

// Where the free ray of an endpoint voxel ends (geometric and semantic modes).
enum class RayEnd {
  // The voxel's centre, as OctoMap's insertPointCloud(discretize = true) casts it.
  kVoxelCentre,
  // The voxel's nearest return: the line of a real pixel ray, so the ray clears only what
  // that pixel's ray crossed. A line to the centre is moved by up to half a voxel diagonal
  // from every real ray; near the endpoint it cuts through the neighbouring voxels, and on
  // a curved or sloped surface those are surface voxels no ray of the frame crossed.
  kNearestReturn,
};

enum class FusionMode {
  // Plain hit/miss exactly as OctoMap's insertPointCloud(discretize = true): the parity
  // baseline. Uses octomap_prob_hit / octomap_prob_miss, no classes.
  kOctomap,
  // The paper's sensor model: CDF endpoint probability, p_free along the rays. No classes.
  kGeometric,
  // Geometric plus the Bayes class fusion at endpoint voxels.
  kSemantic,
};

[[nodiscard]] std::string_view to_string(FusionMode mode);
[[nodiscard]] std::string_view to_string(RayEnd end);

struct MappingConfig {
  double resolution = 0.4;  // voxel edge (m), the paper's
  FusionMode mode = FusionMode::kSemantic;
  // Traversed voxels: p_free. Endpoints: min(p_in(r), p_hit_max), where p_in is
  // the mass of N(r, sigma_a(r)^2) inside one voxel. 0.7 is OctoMap's hit probability: a
  // single close return moves a voxel as far as OctoMap would, a far one less, and one
  // whose p_in <= 0.5 (about 7.7 m at 0.4 m and lambda_a 0.005) not at all.
  double p_free = 0.4;
  double p_hit_max = 0.7;
  // Axial noise sigma_a = lambda_a * r^2 the fusion assumes. Filled from the camera's
  // depth_noise_lambda_a: the model must be the sensor's. 0 = exact depth (p_in = 1).
  double depth_noise_lambda_a = 0.005;
  // Free rays (geometric and semantic modes) stop this many sigma_a(r) short of their end:
  // a return at range r or, for a no-return pixel, the range limit r = max_range. A surface
  // whose noisy return lands behind it, or beyond max_range (depth 0), is then not cleared
  // by its own rays; at 0 the rays run to the endpoint voxel (the paper, OctoMap). The
  // `octomap` mode always runs them to the endpoint voxel.
  double free_ray_margin_sigmas = 0.0;
  RayEnd ray_end = RayEnd::kVoxelCentre;  // `octomap` mode: always the voxel centre
  // Geometric and semantic modes: a voxel the map holds as occupied keeps its occupancy
  // against a frame's miss when the frame has a return in a neighbouring voxel (26 around)
  // at most as far from the camera as the voxel's centre: the ray then passes beside a surface
  // at its depth, through the empty part of a voxel the surface may cross only in a corner
  // (a bilge, a sloped bottom). A miss in front of the frame's surface still clears it.
  bool keep_grazed = false;
  double octomap_prob_hit = 0.7;   // `octomap` mode only (OctoMap's defaults)
  double octomap_prob_miss = 0.4;  // `octomap` mode only
  double clamp_min = 0.12;         // occupancy probability clamping (paper)
  double clamp_max = 0.97;
  double occupied_threshold = 0.7;  // P_occ: "occupied" above it (paper)
  // Lower bound of every stored class probability, so the map can change its mind.
  double class_probability_floor = 1e-3;
  // Weight a of the uniform distribution in each frame's class measurement of a voxel:
  // the product multiplies in (1 - a) q + a / K instead of the network's q. 0 is the
  // paper's Bayes product. The frames of a flight are not independent (the same view, ten
  // times a second, makes the same mistake), so a product of raw network outputs lets a run
  // of confident wrong frames outvote many right ones; a > 0 bounds what one frame can say
  // (a likelihood ratio of at most (1 - a + a / K) / (a / K)) and tends to a sum of the
  // frames' probabilities (soft voting) as a -> 1.
  double class_measurement_mixing = 0.0;

  void validate() const;  // throws InvalidField
  // Reads the `mapping` map of the document root; depth_noise_lambda_a comes from the
  // camera section (camera.depth_noise_lambda_a), which must be read separately.
  [[nodiscard]] static MappingConfig from_config(const ConfigReader& root,
                                                 double camera_depth_noise_lambda_a);
};

}  // namespace semex
