#pragma once
// A ship-like hull as a closed triangle mesh: superellipse cross-sections (flat bottom,
// rounded bilge, vertical sides) whose half-beam tapers to a pointed bow and a slightly
// narrower transom stern, with a keel that rises towards the bow and a deck with sheer.

#include <Eigen/Core>

#include "semex/sim/triangle_mesh.hpp"

namespace semex {

struct HullParams {
  // Open ranges of the sizes (m), for validate() and for randomisation that must stay inside.
  static constexpr double kMinLength = 1.0, kMaxLength = 1000.0;  // beam: (kMinBeam, length)
  static constexpr double kMinBeam = 0.5;
  static constexpr double kMinDepth = 0.5, kMaxDepth = 100.0;

  Eigen::Vector3d stern_keel{20.0, 15.0, 1.2};  // centre of the keel at the transom (world)
  double yaw = 0.0;             // heading of the bow about z (radians); 0 = bow towards +x
  double length = 100.0;        // stern to bow (m)
  double beam = 16.0;           // maximum breadth (m)
  double depth = 6.5;           // keel to deck at midships (m)
  double bow_fraction = 0.35;   // share of the length over which the bow tapers
  double bilge_exponent = 6.0;  // superellipse exponent: 2 = round, larger = boxier
  double sheer = 0.8;           // deck rise at the bow (m)
  int stations = 64;            // cross-sections along the length
  int section_points = 12;      // points per half cross-section

  void validate() const;  // throws InvalidField
};

// Side vertices have smooth normals; deck and end caps are flat.
[[nodiscard]] TriangleMesh build_hull_mesh(const HullParams& params);

}  // namespace semex
