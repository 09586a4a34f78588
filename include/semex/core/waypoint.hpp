#pragma once
#include <Eigen/Core>

namespace semex {

// A target pose for the vehicle: body position in W (metres) and yaw about W z (radians).
struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

}  // namespace semex
