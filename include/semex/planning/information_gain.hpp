#pragma once
// Per-voxel information gain I_g, in unknown-voxel units: each gain is divided
// by its value for one never-observed voxel (occupancy 0.5, classes uniform), so 1 means
// "as informative as an unknown voxel" whatever the gain kind.
//
//   bircher         1 if unknown, else 0                        (Bircher et al. 2016)
//   occupancy       H_o(p) / ln 2
//   semantic        H_o(p) * sum_k w_k H_s,k(P) / (ln 2 * ln K / K)   (the paper; sum w = 1)
//   semantic_prior  R(p) / R(0.5) * rho,  rho = K * sum_k w_k P_k
//   semantic_frontier  unknown: K * w_c of the most relevant mapped surface class c within
//                   prior_radius, else min_k K w_k; known: R(p) / R(0.5) * (rho of its own
//                   distribution for a classified surface, else min_k K w_k)     (ours)
//
// semantic_frontier (the grid computes the relevance; VoxelGainModel scales it): the class
// weights act where the map says what a view will reveal. An unknown cell within reach of a
// mapped surface continues that surface, so it takes the surface's class relevance (3 for
// the hull at the vessel-biased weights, 0.5 for walls and floor); open space, unknown or
// known, is the least relevant class (0.5), so free space beside the hull borrows no bias
// and converged cells (R = 0 at the clamps) give nothing. With uniform weights every
// relevance is 1 and the gain is Bircher's plus the removable entropy of known cells.
//
// semantic_prior, two changes to the paper's semantic gain:
// 1. Class relevance for voxels never observed. The paper's semantic gain cannot prefer
//    never-observed voxels of a weighted class, because every unknown voxel has the same
//    uniform distribution. It weighs uncertainty by the expected relevance
//    rho of the voxel's class: its own distribution once its class was observed, else a
//    prior, the mean rho of the occupied, classified voxels around it (1, indifferent, when
//    there are none). rho is 1 for uniform weights, up to K * max_k w_k for a voxel believed
//    to be of the most weighted class: unknown voxels next to mapped hull count 3x (vessel
//    weight 0.6 of 5 classes), those next to mapped walls 0.5x, so the planner is drawn to
//    where the hull continues.
// 2. Only the uncertainty a view can still remove. The map clamps occupancy to
//    [clamp_min, clamp_max] (0.12, 0.97), so a voxel observed free a hundred times keeps
//    H_o(0.12) = 0.37 nats, 53 % of an unknown voxel's: with H_o itself, mapped free space
//    stays almost as attractive as unexplored space and the paper's entropy gains circle in
//    known space. R(p) = H_o(p) - F(p) is the entropy above the floor F that the clamping
//    leaves, F interpolating linearly between H_o(clamp_min) and H_o(clamp_max); R is 0 at
//    both clamps and largest near p = 0.5. (Free voxels carry no class: the paper's
//    semantic entropy of free space, uniform forever, is left out for the same reason.)

#include <cmath>
#include <span>
#include <vector>

#include "semex/planning/planner_config.hpp"

namespace semex {

// (The binary entropy H_o is semex::occupancy_entropy of semex/metrics/map_statistics.hpp.)

// sum_k w_k (-P_k ln P_k).
[[nodiscard]] double weighted_semantic_entropy(std::span<const float> probabilities,
                                               std::span<const double> weights);
// K * sum_k w_k P_k: 1 for a uniform distribution or uniform weights.
[[nodiscard]] double class_relevance(std::span<const float> probabilities,
                                     std::span<const double> weights);

class VoxelGainModel {
 public:
  // weights: one per class, >= 0, summing to 1; the clamping bounds of the map (used by
  // semantic_prior) with 0 < clamp_min < 0.5 < clamp_max < 1. std::invalid_argument
  // otherwise.
  VoxelGainModel(GainKind kind, std::vector<double> weights, double clamp_min = 0.12,
                 double clamp_max = 0.97);

  // R(p) / R(0.5): the removable occupancy entropy, in unknown-voxel units.
  [[nodiscard]] double reducible_occupancy_entropy(double p) const;

  // Gain of a voxel in the map with occupancy probability p. `probabilities` is its class
  // distribution (K entries); `classes_observed` false means it was never classified
  // (uniform), and then semantic_prior uses prior_relevance instead of its own rho.
  [[nodiscard]] double known_voxel_gain(double p, std::span<const float> probabilities,
                                        bool classes_observed, double prior_relevance) const;
  // Gain of a never-observed voxel: 1 for bircher, occupancy and semantic (the unit);
  // prior_relevance for semantic_prior.
  [[nodiscard]] double unknown_voxel_gain(double prior_relevance) const;

  // Whether gains depend on the neighbourhood prior (the grid then keeps it).
  [[nodiscard]] bool uses_prior() const { return kind_ == GainKind::kSemanticPrior; }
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
