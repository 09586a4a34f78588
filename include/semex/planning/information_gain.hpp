#pragma once
// Per-voxel information gain I_g, in unknown-voxel units: each gain is divided
// by its value for one never-observed voxel (occupancy 0.5, classes uniform), so 1 means
// "as informative as an unknown voxel" whatever the gain kind.
//
//   bircher            1 if unknown, else 0                        (Bircher et al. 2016)
//   occupancy          H_o(p) / ln 2
//   semantic           H_o(p) * sum_k w_k H_s,k(P) / (ln 2 * ln K / K)   (the paper; sum w = 1)
//   semantic_frontier  unknown: rho, the class relevance K * w_c of the most relevant mapped
//                      surface class c within planner.surface_radius cells, else
//                      rho_open = min_k K w_k; known: R(p) / R(0.5) * rho_open      (ours)
//
// semantic_frontier (ExplorationGrid computes rho; this model scales it):
// 1. The class weights act where the map says what a view will reveal. An unknown cell near
//    a mapped surface continues that surface, so it takes the surface's class relevance (3
//    for the hull at the vessel-biased weights (0.6 of 5 classes), 0.5 for walls and floor);
//    open space, unknown or known, counts as the least relevant class, so free space beside
//    the hull borrows no bias from it. (The paper's semantic gain cannot prefer never-seen
//    voxels of a weighted class: every unknown voxel has the same uniform distribution.)
// 2. Only the uncertainty a view can still remove. The map clamps occupancy to
//    [clamp_min, clamp_max] (0.12, 0.97), so a voxel observed free a hundred times keeps
//    H_o(0.12) = 0.37 nats, 53 % of an unknown voxel's: with H_o itself, mapped free space
//    stays almost as attractive as unexplored space and the paper's entropy gains circle in
//    known space. R(p) = H_o(p) - F(p) is the entropy above the floor F that the clamping
//    leaves, F interpolating linearly between H_o(clamp_min) and H_o(clamp_max); R is 0 at
//    both clamps (converged cells give nothing) and largest near p = 0.5. Known cells are
//    not weighted by their own class: re-observing hull voxels whose occupancy hovers
//    between hits and misses then does not outweigh the unseen hull (measured: with the
//    hull's own weight on known cells the vessel-biased flights covered less of the hull).
// With uniform weights every relevance is 1: Bircher's gain plus the removable entropy.

#include <cmath>
#include <span>
#include <vector>

#include "semex/planning/planner_config.hpp"

namespace semex {

// (The binary entropy H_o is semex::occupancy_entropy of semex/metrics/map_statistics.hpp.)

// sum_k w_k (-P_k ln P_k).
[[nodiscard]] double weighted_semantic_entropy(std::span<const float> probabilities,
                                               std::span<const double> weights);
class VoxelGainModel {
 public:
  // weights: one per class, >= 0, summing to 1; the clamping bounds of the map (used by
  // semantic_frontier) with 0 < clamp_min < 0.5 < clamp_max < 1. std::invalid_argument
  // otherwise.
  VoxelGainModel(GainKind kind, std::vector<double> weights, double clamp_min = 0.12,
                 double clamp_max = 0.97);

  // R(p) / R(0.5): the removable occupancy entropy, in unknown-voxel units.
  [[nodiscard]] double reducible_occupancy_entropy(double p) const;

  // Gain of a voxel in the map with occupancy probability p and class distribution
  // `probabilities` (K entries; uniform when never classified), for semantic_frontier scaled
  // by `relevance`.
  [[nodiscard]] double known_voxel_gain(double p, std::span<const float> probabilities,
                                        double relevance) const;
  // Gain of a never-observed voxel: 1 for bircher, occupancy and semantic (the unit);
  // `relevance` for semantic_frontier.
  [[nodiscard]] double unknown_voxel_gain(double relevance) const;

  [[nodiscard]] GainKind kind() const { return kind_; }
  [[nodiscard]] int num_classes() const { return static_cast<int>(weights_.size()); }
  [[nodiscard]] const std::vector<double>& weights() const { return weights_; }

 private:
  // F(p): H_o at the clamps, interpolated linearly in p.
  [[nodiscard]] double reducible_floor(double p) const;

  GainKind kind_;
  std::vector<double> weights_;
  double semantic_norm_;  // ln 2 * sum_k w_k ln K / K: the semantic gain of an unknown voxel
  double clamp_min_, clamp_max_;
  double floor_min_, floor_max_;  // H_o at the clamps
  double reducible_norm_;         // R(0.5)
};

}  // namespace semex
