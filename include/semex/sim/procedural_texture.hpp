#pragma once
// Procedural surface colours from world position: tileable value-noise fbm and the
// material patterns built on it. Pure functions of (material, point, normal): the same surface
// point has the same colour in every frame, as a real texture would.

#include <Eigen/Core>
#include <cstdint>

#include "semex/sim/material.hpp"

namespace semex {

// Albedo (linear RGB) of `material` at world point `p` with surface normal `n`.
[[nodiscard]] Eigen::Vector3f surface_albedo(const Material& material, const Eigen::Vector3f& p,
                                             const Eigen::Vector3f& n);

}  // namespace semex
