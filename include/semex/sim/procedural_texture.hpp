#pragma once
// Procedural surface colours from world position: smooth value noise and the material
// patterns built on it. Pure functions of (material, point, normal): the same surface point
// has the same colour in every frame, as a real texture would.

#include <Eigen/Core>
#include <cstdint>

#include "semex/sim/material.hpp"

namespace semex {

// Smooth 3D value noise in [0, 1] (trilinear interpolation of hashed lattice values,
// smoothstep weights).
[[nodiscard]] float value_noise(const Eigen::Vector3f& p, std::uint32_t seed);
// Fractal sum of `octaves` value-noise layers, normalised to [0, 1].
[[nodiscard]] float fbm(const Eigen::Vector3f& p, int octaves, std::uint32_t seed);

// Albedo (linear RGB) of `material` at world point `p` with surface normal `n`.
[[nodiscard]] Eigen::Vector3f surface_albedo(const Material& material, const Eigen::Vector3f& p,
                                             const Eigen::Vector3f& n);

}  // namespace semex
