#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace semex {

// A target pose for the vehicle: body position in W (metres) and yaw about W z (radians).
struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

// One pose sample of a flight, at a camera frame's stamp (seconds of vehicle time).
struct StampedPose {
  double stamp = 0.0;
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
};

}  // namespace semex
