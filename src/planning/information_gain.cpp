#include "semex/planning/information_gain.hpp"

#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "semex/mapping/map_statistics.hpp"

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

VoxelGainModel::VoxelGainModel(GainKind kind, std::vector<double> weights)
    : kind_(kind), weights_(std::move(weights)) {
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
}

double VoxelGainModel::known_voxel_gain(double p, std::span<const float> probabilities) const {
  switch (kind_) {
    case GainKind::kBircher:
    case GainKind::kSemanticFrontier:
      return 0.0;
    case GainKind::kOccupancy:
      return occupancy_entropy(p) / std::numbers::ln2;
    case GainKind::kSemantic:
      return occupancy_entropy(p) * weighted_semantic_entropy(probabilities, weights_) /
             semantic_norm_;
  }
  return 0.0;
}

double VoxelGainModel::unknown_voxel_gain(double relevance) const {
  return kind_ == GainKind::kSemanticFrontier ? relevance : 1.0;
}

}  // namespace semex
