#pragma once
// Seeded axial depth noise, sigma = lambda_a * r^2. Counter-based: the sample
// of pixel i in a frame depends only on (seed, i), never on thread scheduling.

#include <cmath>
#include <cstdint>

#include "semex/core/seed_hash.hpp"

namespace semex {

// Standard normal sample for (seed, index), by Box-Muller: indices 2k and 2k+1 share one
// pair of uniforms and take its cos and sin, two independent normals.
[[nodiscard]] inline double standard_normal(std::uint64_t seed, std::uint64_t index) {
  const std::uint64_t h1 = splitmix64(seed ^ splitmix64(index >> 1));
  const std::uint64_t h2 = splitmix64(h1);
  const double u1 = (static_cast<double>(h1 >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(h2 >> 11) * (1.0 / 9007199254740992.0);
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * M_PI * u2;
  return (index & 1u) ? r * std::sin(a) : r * std::cos(a);
}

[[nodiscard]] inline double axial_noise_sigma(double lambda_a, double range) {
  return lambda_a * range * range;
}

}  // namespace semex
