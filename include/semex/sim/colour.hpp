#pragma once
// Colours in the scene files are written as people pick them (sRGB, 0-255); shading works
// in linear light. The renderer's display curve maps back, so a surface lit at full
// strength shows the colour that was written.

#include <Eigen/Core>
#include <cmath>

namespace semex {

class ConfigReader;

[[nodiscard]] inline float srgb_to_linear(float c01) { return std::pow(c01, 2.2f); }

// Reads `key` (a list of three 0-255 numbers) into `colour` (linear, [0, 1]); keeps the
// value when the key is absent. A component outside [0, 255] is a ConfigError.
void read_srgb_colour(ConfigReader& r, const char* key, Eigen::Vector3f& colour);

}  // namespace semex
