#include "semex/planning/information_gain.hpp"

#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "semex/metrics/map_statistics.hpp"

namespace semex {

double weighted_semantic_entropy(std::span<const float> probabilities,
                                 std::span<const double> weights) {
  double h = 0.0;
  const std::size_t n = std::min(probabilities.size(), weights.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double p = probabilities[k];
    if (p > 0.0) h -= weights[k] * p * std::log(p);
  }
  return h;
}

VoxelGainModel::VoxelGainModel(GainKind kind, std::vector<double> weights, double clamp_min,
                               double clamp_max)
    : kind_(kind), weights_(std::move(weights)), clamp_min_(clamp_min), clamp_max_(clamp_max) {
  if (!(clamp_min > 0.0 && clamp_min < 0.5 && clamp_max > 0.5 && clamp_max < 1.0)) {
    throw std::invalid_argument("VoxelGainModel: clamping must satisfy 0 < min < 0.5 < max < 1");
  }
  floor_min_ = occupancy_entropy(clamp_min);
  floor_max_ = occupancy_entropy(clamp_max);
  if (weights_.size() < 2) {
    throw std::invalid_argument("VoxelGainModel: needs one weight per class (at least 2)");
  }
  double sum = 0.0;
  for (double w : weights_) {
    if (!(std::isfinite(w) && w >= 0.0)) {
      throw std::invalid_argument("VoxelGainModel: class weights must be finite and >= 0");
    }
    sum += w;
  }
  if (std::fabs(sum - 1.0) > 1e-6) {
    throw std::invalid_argument("VoxelGainModel: class weights must sum to 1, they sum to " +
                                std::to_string(sum));
  }
  const double k = static_cast<double>(weights_.size());
  semantic_norm_ = std::numbers::ln2 * std::log(k) / k;  // sum_k w_k = 1
  reducible_norm_ = occupancy_entropy(0.5) - reducible_floor(0.5);
}

double VoxelGainModel::reducible_floor(double p) const {
  const double t = (p - clamp_min_) / (clamp_max_ - clamp_min_);
  return floor_min_ + (floor_max_ - floor_min_) * t;
}

double VoxelGainModel::reducible_occupancy_entropy(double p) const {
  if (!(p > clamp_min_ && p < clamp_max_)) return 0.0;
  return std::max(0.0, occupancy_entropy(p) - reducible_floor(p)) / reducible_norm_;
}

double VoxelGainModel::known_voxel_gain(double p, std::span<const float> probabilities,
                                        double relevance) const {
  switch (kind_) {
    case GainKind::kBircher:
      return 0.0;
    case GainKind::kOccupancy:
      return occupancy_entropy(p) / std::numbers::ln2;
    case GainKind::kSemantic:
      return occupancy_entropy(p) * weighted_semantic_entropy(probabilities, weights_) /
             semantic_norm_;
    case GainKind::kSemanticFrontier:
      return reducible_occupancy_entropy(p) * relevance;
  }
  return 0.0;
}

double VoxelGainModel::unknown_voxel_gain(double relevance) const {
  return kind_ == GainKind::kSemanticFrontier ? relevance : 1.0;
}

}  // namespace semex
