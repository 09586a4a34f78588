#pragma once
// Builds a Scene from the `scene` map of the configuration (config/scenes/*.yaml).

#include "semex/core/class_set.hpp"
#include "semex/sim/scene.hpp"

namespace semex {

class ConfigReader;

// Reads workspace, default viewpoint, lighting, materials and objects (box, cylinder, hull,
// mesh; each with a class name from `classes`, a material name and an optional
// `repeat: {count, offset}`), then builds the geometry. Errors name the file and key path.
[[nodiscard]] Scene load_scene(const ConfigReader& root, const ClassSet& classes);

}  // namespace semex
