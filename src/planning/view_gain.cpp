#include "semex/planning/view_gain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace semex {

ViewFrustum ViewFrustum::of_camera(const PinholeCamera& camera, const Eigen::Isometry3d& T_B_C,
                                   double gain_range) {
  ViewFrustum f;
  f.x_min = (-0.5 - camera.cx) / camera.fx;
  f.x_max = (camera.width - 0.5 - camera.cx) / camera.fx;
  f.y_min = (-0.5 - camera.cy) / camera.fy;
  f.y_max = (camera.height - 0.5 - camera.cy) / camera.fy;
  f.min_range = camera.min_range;
  f.gain_range = std::min(gain_range, camera.max_range);
  f.T_B_C = T_B_C;
  return f;
}

bool ViewFrustum::contains(const Eigen::Vector3d& p) const {
  const double z = p.z();
  if (!(z > 0.0)) return false;
  if (p.x() < x_min * z || p.x() > x_max * z || p.y() < y_min * z || p.y() > y_max * z) {
    return false;
  }
  const double d2 = p.squaredNorm();
  return d2 >= min_range * min_range && d2 <= gain_range * gain_range;
}

Eigen::Isometry3d camera_pose(const ViewFrustum& frustum, const Eigen::Vector3d& position,
                              double yaw) {
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_B.translation() = position;
  return T_W_B * frustum.T_B_C;
}

bool line_of_sight(const ExplorationGrid& grid, const Eigen::Vector3d& from,
                   const Eigen::Vector3i& to_cell) {
  const double res = grid.resolution();
  const Eigen::Vector3d g0 = (from - grid.origin()) / res;  // grid units
  const Eigen::Vector3d g1 = to_cell.cast<double>().array() + 0.5;
  const Eigen::Vector3d d = g1 - g0;
  Eigen::Vector3i cell(static_cast<int>(std::floor(g0.x())), static_cast<int>(std::floor(g0.y())),
                       static_cast<int>(std::floor(g0.z())));
  Eigen::Vector3i step;
  Eigen::Vector3d t_max;
  Eigen::Vector3d t_delta;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) {
      step[a] = 1;
      t_delta[a] = 1.0 / d[a];
      t_max[a] = (cell[a] + 1 - g0[a]) * t_delta[a];
    } else if (d[a] < 0.0) {
      step[a] = -1;
      t_delta[a] = -1.0 / d[a];
      // Starting exactly on a boundary and heading down, the ray never enters the cell
      // above it (floor's choice): start in the one below.
      if (static_cast<double>(cell[a]) == g0[a]) --cell[a];
      t_max[a] = (g0[a] - cell[a]) * t_delta[a];
    } else {
      step[a] = 0;
      t_delta[a] = INFINITY;
      t_max[a] = INFINITY;
    }
  }
  // The walk ends at to_cell; it takes at most the Manhattan distance in steps (bounded so
  // that round-off at a cell corner can never make it run on).
  const int max_steps = (to_cell - cell).cwiseAbs().sum() + 3;
  for (int i = 0; i < max_steps; ++i) {
    if (cell == to_cell) return true;
    if (grid.in_grid(cell) && grid.blocks_sight(grid.index(cell))) return false;
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > 1.0) return true;  // reached the target point's cell boundary
    cell[a] += step[a];
    t_max[a] += t_delta[a];
  }
  return true;
}

ViewGain view_gain(const ExplorationGrid& grid, const ViewFrustum& frustum,
                   const Eigen::Vector3d& position, double yaw) {
  ViewGain out;
  if (!position.allFinite() || !std::isfinite(yaw)) return out;
  const Eigen::Isometry3d T_W_C = camera_pose(frustum, position, yaw);
  const Eigen::Matrix3d R_C_W = T_W_C.linear().transpose();
  const Eigen::Vector3d o = T_W_C.translation();
  // Every point of the frustum within gain_range has depth <= gain_range, so the pyramid
  // of depth gain_range (apex and four far corners) bounds it.
  Eigen::Vector3d lo = o;
  Eigen::Vector3d hi = o;
  for (double x : {frustum.x_min, frustum.x_max}) {
    for (double y : {frustum.y_min, frustum.y_max}) {
      const Eigen::Vector3d corner = T_W_C * (Eigen::Vector3d(x, y, 1.0) * frustum.gain_range);
      lo = lo.cwiseMin(corner);
      hi = hi.cwiseMax(corner);
    }
  }
  lo = lo.cwiseMax((o.array() - frustum.gain_range).matrix());
  hi = hi.cwiseMin((o.array() + frustum.gain_range).matrix());
  Eigen::Vector3i c0;
  Eigen::Vector3i c1;
  if (!grid.overlapping_cells(lo, hi, c0, c1)) return out;
  for (int z = c0.z(); z <= c1.z(); ++z) {
    for (int y = c0.y(); y <= c1.y(); ++y) {
      for (int x = c0.x(); x <= c1.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        if (!frustum.contains(R_C_W * (grid.centre_of(c) - o))) continue;
        ++out.examined;
        if (!line_of_sight(grid, o, c)) continue;
        ++out.visible;
        out.gain += grid.gain(grid.index(c));
      }
    }
  }
  return out;
}

double best_view_yaw(const ExplorationGrid& grid, const ViewFrustum& frustum,
                     const Eigen::Vector3d& position, int sectors) {
  sectors = std::max(sectors, 1);
  if (!position.allFinite()) return 0.0;
  std::vector<double> yaws(static_cast<std::size_t>(sectors));
  std::vector<Eigen::Matrix3d> R_C_W(yaws.size());
  std::vector<Eigen::Vector3d> origins(yaws.size());
  for (int s = 0; s < sectors; ++s) {
    double yaw = 2.0 * std::numbers::pi * s / sectors;
    if (yaw > std::numbers::pi) yaw -= 2.0 * std::numbers::pi;
    const Eigen::Isometry3d T_W_C = camera_pose(frustum, position, yaw);
    yaws[s] = yaw;
    R_C_W[s] = T_W_C.linear().transpose();
    origins[s] = T_W_C.translation();
  }
  const double reach = frustum.gain_range + frustum.T_B_C.translation().norm();
  Eigen::Vector3i c0;
  Eigen::Vector3i c1;
  std::vector<double> gains(yaws.size(), 0.0);
  if (grid.overlapping_cells((position.array() - reach).matrix(),
                             (position.array() + reach).matrix(), c0, c1)) {
    std::vector<int> members;
    members.reserve(yaws.size());
    for (int z = c0.z(); z <= c1.z(); ++z) {
      for (int y = c0.y(); y <= c1.y(); ++y) {
        for (int x = c0.x(); x <= c1.x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          const Eigen::Vector3d centre = grid.centre_of(c);
          if ((centre - position).squaredNorm() > reach * reach) continue;
          members.clear();
          for (int s = 0; s < sectors; ++s) {
            if (frustum.contains(R_C_W[s] * (centre - origins[s]))) members.push_back(s);
          }
          if (members.empty() || !line_of_sight(grid, position, c)) continue;
          const double g = grid.gain(grid.index(c));
          for (int s : members) gains[s] += g;
        }
      }
    }
  }
  const auto best = std::max_element(gains.begin(), gains.end());
  return yaws[static_cast<std::size_t>(best - gains.begin())];
}

}  // namespace semex
