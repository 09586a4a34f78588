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
//                      rho_open = min_k K w_k; known: 0                              (ours)
//
// semantic_frontier is Bircher's gain with each unknown voxel weighted by what the map says
// a view of it will reveal (ExplorationGrid computes rho; this model returns it):
// - An unknown cell near a mapped surface continues that surface, so it takes the surface's
//   class relevance (3 for the hull at the vessel-biased weights, 0.6 of 5 classes; 0.5 for
//   walls and floor); open unknown space counts as the least relevant class. (The paper's
//   semantic gain cannot prefer never-seen voxels of a weighted class: every unknown voxel
//   has the same uniform distribution.)
// - Known cells give nothing, whatever their class or occupancy: "done" means the unknown
//   is used up, and neither free space beside the hull nor re-observed hull voxels whose
//   occupancy hovers between hits and misses draws the vehicle back. (Measured: giving
//   known cells their occupancy entropy above what the clamping leaves covered less of the
//   vessel, 0.110 against 0.153 of it at 100 iterations, seed 0.)
// With uniform weights every relevance is 1: Bircher's gain exactly.

#include <cmath>
#include <span>
#include <vector>

#include "semex/planning/planner_config.hpp"

namespace semex {

// (The binary entropy H_o is semex::occupancy_entropy of semex/mapping/map_statistics.hpp.)

// sum_k w_k (-P_k ln P_k).
[[nodiscard]] double weighted_semantic_entropy(std::span<const float> probabilities,
                                               std::span<const double> weights);
class VoxelGainModel {
 public:
  // weights: one per class, >= 0, summing to 1; std::invalid_argument otherwise.
  VoxelGainModel(GainKind kind, std::vector<double> weights);

  // Gain of a voxel in the map with occupancy probability p and class distribution
  // `probabilities` (K entries; uniform when never classified).
  [[nodiscard]] double known_voxel_gain(double p, std::span<const float> probabilities) const;
  // Gain of a never-observed voxel: 1 for bircher, occupancy and semantic (the unit);
  // `relevance` for semantic_frontier.
  [[nodiscard]] double unknown_voxel_gain(double relevance) const;

  [[nodiscard]] GainKind kind() const { return kind_; }
  [[nodiscard]] int num_classes() const { return static_cast<int>(weights_.size()); }
  [[nodiscard]] const std::vector<double>& weights() const { return weights_; }

 private:
  GainKind kind_;
  std::vector<double> weights_;
  double semantic_norm_;  // ln 2 * sum_k w_k ln K / K: the semantic gain of an unknown voxel
};

}  // namespace semex
