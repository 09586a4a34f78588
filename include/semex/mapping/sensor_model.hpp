#pragma once
// The paper's depth sensor model (docs/architecture.md, Sensor model): the probability that a
// return at range r lies in its voxel, and the log-odds arithmetic of the occupancy update.

#include <cmath>

namespace semex {

// p_in = Phi(delta/2 / sigma) - Phi(-delta/2 / sigma) with sigma = lambda_a * r^2: the mass of
// N(r, sigma^2) inside one voxel of edge delta, written as erf(delta / (2 sqrt(2) sigma)).
// sigma = 0 (exact depth) gives 1.
[[nodiscard]] inline double endpoint_in_voxel_probability(double range, double lambda_a,
                                                          double voxel_edge) {
  const double sigma = lambda_a * range * range;
  if (!(sigma > 0.0)) return 1.0;
  return std::erf(voxel_edge / (2.0 * std::sqrt(2.0) * sigma));
}

// p_hit = min(p_in, p_hit_max); at or below 0.5 the endpoint carries no occupancy
// information (the caller then skips its occupancy update).
[[nodiscard]] inline double endpoint_hit_probability(double range, double lambda_a,
                                                     double voxel_edge, double p_hit_max) {
  return std::fmin(endpoint_in_voxel_probability(range, lambda_a, voxel_edge), p_hit_max);
}

[[nodiscard]] inline float log_odds(double p) {
  return static_cast<float>(std::log(p / (1.0 - p)));
}

[[nodiscard]] inline double probability_of_log_odds(double l) { return 1.0 / (1.0 + std::exp(-l)); }

}  // namespace semex
