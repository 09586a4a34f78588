#pragma once
// Hand-made scenes for the simulator's tests: axis-aligned boxes of one class each.

#include <Eigen/Core>

#include "semex/sim/primitive_meshes.hpp"
#include "semex/sim/scene.hpp"

namespace semex::test {

// The box [lo, hi] as a scene object of `class_id` (its mesh is made by add_box).
[[nodiscard]] inline SceneObject box_object(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                            int class_id) {
  SceneObject o;
  o.shape = ShapeKind::kBox;
  o.class_id = class_id;
  o.centre = 0.5 * (lo + hi);
  o.half = 0.5 * (hi - lo);
  return o;
}

inline void add_box(Scene& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int class_id) {
  const SceneObject o = box_object(lo, hi, class_id);
  s.add_object(o, make_box_mesh(o.centre, o.half, 0.0));
}

}  // namespace semex::test
