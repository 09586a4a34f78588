#include "semex/sim/body_collision.hpp"

#include <cmath>

#include "semex/core/errors.hpp"

namespace semex {
namespace {

Eigen::Vector3f checked_half(const Eigen::Vector3d& h) {
  if (!h.allFinite() || (h.array() <= 0.0).any()) {
    throw Error("body collision: the body's half extents must be finite and > 0");
  }
  return h.cast<float>();
}

// The workspace grown by a margin, so a box half outside it still finds the walls.
Aabb grid_region(const Scene& scene) {
  Aabb r = scene.workspace;
  r.min -= Eigen::Vector3f::Constant(2.0f);
  r.max += Eigen::Vector3f::Constant(2.0f);
  return r;
}

}  // namespace

BodyCollisionChecker::BodyCollisionChecker(const Scene& scene,
                                           const Eigen::Vector3d& body_half_extents)
    : scene_(scene),
      half_(checked_half(body_half_extents)),
      grid_(scene.geometry(), grid_region(scene), 1.0f) {}

bool BodyCollisionChecker::collides(const Eigen::Isometry3d& T_W_B) const {
  const Eigen::Vector3f centre = T_W_B.translation().cast<float>();
  if (!centre.allFinite()) return false;
  if (scene_.inside_solid(centre)) return true;
  // Level flight: only the yaw turns the box. The world-axis box that holds it at this yaw
  // selects the candidates; each is tested in the body frame, where the box is axis-aligned.
  const Eigen::Matrix3d R = T_W_B.rotation();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  const Eigen::Vector3f world_half(std::fabs(c) * half_.x() + std::fabs(s) * half_.y(),
                                   std::fabs(s) * half_.x() + std::fabs(c) * half_.y(), half_.z());
  const SceneGeometry& g = grid_.geometry();
  const auto to_body = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f d = p - centre;
    return Eigen::Vector3f(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  };
  return grid_.any_candidate(centre, world_half, [&](int t) {
    const auto& ids = g.triangles[t];
    return triangle_overlaps_box(Eigen::Vector3f::Zero(), half_, to_body(g.vertices[ids[0]]),
                                 to_body(g.vertices[ids[1]]), to_body(g.vertices[ids[2]]));
  });
}

CollisionReport BodyCollisionChecker::check(const std::vector<StampedPose>& poses) const {
  CollisionReport r;
  r.poses = poses.size();
  for (const StampedPose& p : poses) {
    if (!collides(p.T_W_B)) continue;
    ++r.colliding_poses;
    if (!r.first) r.first = p;
  }
  return r;
}

}  // namespace semex
