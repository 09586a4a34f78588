#pragma once
// Closed triangle meshes of simple solids, in world coordinates, outward winding.

#include <Eigen/Core>

#include "semex/sim/triangle_mesh.hpp"

namespace semex {

// Box of half extents `half` centred at `centre`, rotated by `yaw` (radians) about z.
[[nodiscard]] TriangleMesh make_box_mesh(const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                                         double yaw);
// Vertical cylinder: base centre, radius, height, `segments` facets around (smooth normals on
// the side, flat caps).
[[nodiscard]] TriangleMesh make_cylinder_mesh(const Eigen::Vector3d& base_centre, double radius,
                                              double height, int segments);

}  // namespace semex
