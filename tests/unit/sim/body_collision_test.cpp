// The body-collision check of a flown trajectory: the body's box at its yaw against a
// scene's triangles and solids, by hand-placed poses.
#include "semex/sim/body_collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "semex/core/errors.hpp"
#include "test_scenes.hpp"

namespace semex {
namespace {

// A 2 x 2 x 2 m solid box centred at (5, 0, 1), on no floor.
Scene box_scene() {
  Scene s = test::empty_scene();
  test::add_box(s, "block", test::kVessel, {5.0, 0.0, 1.0}, {1.0, 1.0, 1.0});
  s.build();
  return s;
}

StampedPose pose_at(double t, const Eigen::Vector3d& p, double yaw = 0.0) {
  StampedPose s;
  s.stamp = t;
  s.T_W_B = Eigen::Translation3d(p) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return s;
}

Eigen::Isometry3d at(const Eigen::Vector3d& p, double yaw = 0.0) {
  return pose_at(0, p, yaw).T_W_B;
}

const Eigen::Vector3d kBody{0.5, 0.1, 0.15};  // long and thin, so the yaw matters

TEST(BodyCollision, ABoxClearOfTheSceneDoesNotCollideOneTouchingAFaceDoes) {
  const Scene s = box_scene();
  const BodyCollisionChecker c(s, kBody);
  // The block's face is at x = 4: the body reaches 0.5 m ahead.
  EXPECT_FALSE(c.collides(at({3.4, 0.0, 1.0})));
  EXPECT_TRUE(c.collides(at({3.6, 0.0, 1.0})));
  // Above its top (z = 2): the body reaches 0.15 m down.
  EXPECT_FALSE(c.collides(at({5.0, 0.0, 2.2})));
  EXPECT_TRUE(c.collides(at({5.0, 0.0, 2.1})));
}

TEST(BodyCollision, TheBodyIsTestedAtItsYaw) {
  const Scene s = box_scene();
  const BodyCollisionChecker c(s, kBody);
  // 0.3 m from the face: facing it the body's 0.5 m nose is inside; turned 90 degrees only its
  // 0.1 m side faces it.
  EXPECT_TRUE(c.collides(at({3.7, 0.0, 1.0}, 0.0)));
  EXPECT_FALSE(c.collides(at({3.7, 0.0, 1.0}, std::numbers::pi / 2)));
  // At 45 degrees the corner reaches (0.5 + 0.1) / sqrt(2) = 0.42 m ahead.
  EXPECT_TRUE(c.collides(at({3.6, 0.0, 1.0}, std::numbers::pi / 4)));
  EXPECT_FALSE(c.collides(at({3.55, 0.0, 1.0}, std::numbers::pi / 4)));
}

TEST(BodyCollision, ABodyWhollyInsideASolidCollides) {
  const Scene s = box_scene();
  const BodyCollisionChecker c(s, kBody);
  EXPECT_TRUE(c.collides(at({5.0, 0.0, 1.0})));  // no triangle touches it, the solid holds it
}

TEST(BodyCollision, ATrajectoryReportsItsCollidingPosesAndTheFirst) {
  const Scene s = box_scene();
  const BodyCollisionChecker c(s, kBody);
  const std::vector<StampedPose> flight{
      pose_at(0.0, {2.0, 0.0, 1.0}), pose_at(0.1, {4.5, 0.0, 1.0}), pose_at(0.2, {5.0, 0.0, 1.0}),
      pose_at(0.3, {2.0, 0.0, 1.0})};
  const CollisionReport r = c.check(flight);
  EXPECT_EQ(r.poses, 4u);
  EXPECT_EQ(r.colliding_poses, 2u);
  ASSERT_TRUE(r.first.has_value());
  EXPECT_DOUBLE_EQ(r.first->stamp, 0.1);
  EXPECT_FALSE(c.check({flight[0], flight[3]}).first.has_value());
}

TEST(BodyCollision, ABadBodyBoxIsAnError) {
  const Scene s = box_scene();
  EXPECT_THROW(BodyCollisionChecker(s, {0.5, 0.0, 0.1}), Error);
  EXPECT_THROW(BodyCollisionChecker(s, {0.5, NAN, 0.1}), Error);
}

}  // namespace
}  // namespace semex
