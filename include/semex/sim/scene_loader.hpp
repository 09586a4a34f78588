#pragma once
// Builds a Scene from the `scene` map of the configuration (config/scenes/*.yaml).

#include <cstdint>

#include "semex/core/class_set.hpp"
#include "semex/sim/scene.hpp"

namespace semex {

class ConfigReader;

// Geometry randomisation applied while loading (dataset rendering): objects marked
// `movable: true` shift horizontally by up to jitter_m (each repeated copy on its own), hulls
// change shape (hull_shape), and
// clutter_count boxes or cylinders of class `unknown`, with edges in [clutter_size_min,
// clutter_size_max] and scene materials, stand on the floor (z = workspace.min.z) at random
// places in the workspace. All draws come from `seed`.
struct SceneVariation {
  std::uint64_t seed = 0;
  double jitter_m = 0.0;
  int clutter_count = 0;
  double clutter_size_min = 0.3;
  double clutter_size_max = 2.5;
  // Hulls: with hull_shape on, length, beam and depth scale by up to +-hull_scale (clamped
  // into HullParams' ranges), and bow fraction, bilge exponent and sheer (below 1.2 m and
  // 0.9 * depth) are drawn anew within their valid ranges.
  bool hull_shape = false;
  double hull_scale = 0.0;
};

// Reads workspace, default viewpoint, lighting, materials and objects (box, cylinder, hull,
// mesh; each with a class name from `classes`, a material name and an optional
// `repeat: {count, offset}`), then builds the geometry. Errors name the file and key path:
// among them non-finite coordinates, sizes or angles, geometry beyond +-1e6 m, and an object
// left with no triangle that has an area.
// `movable` (default false) marks objects that a SceneVariation may shift; without a
// variation it changes nothing.
[[nodiscard]] Scene load_scene(const ConfigReader& root, const ClassSet& classes,
                               const SceneVariation& variation = {});

}  // namespace semex
