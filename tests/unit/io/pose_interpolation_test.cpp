#include "semex/io/pose_interpolation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace semex {
namespace {

TumPoseEntry entry(double stamp, const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  TumPoseEntry e;
  e.stamp = stamp;
  e.translation = t;
  e.rotation = q;
  return e;
}

Eigen::Quaterniond about_z(double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
}

TEST(PoseInterpolation, GivesHandComputedMidpoint) {
  const std::vector<TumPoseEntry> trajectory = {entry(1.0, {0, 0, 0}, about_z(0)),
                                                entry(2.0, {2, 4, -6}, about_z(90))};
  const auto T = interpolate_pose(trajectory, 1.5, 0.02);
  ASSERT_TRUE(T);
  EXPECT_LT((T->translation() - Eigen::Vector3d(1, 2, -3)).norm(), 1e-12);
  // Halfway along the rotation: 45 degrees about z.
  const Eigen::Matrix3d expected = about_z(45).toRotationMatrix();
  EXPECT_LT((T->linear() - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PoseInterpolation, InterpolatesAtQuarterWithSlerpNotLerp) {
  const std::vector<TumPoseEntry> trajectory = {entry(0.0, {0, 0, 0}, about_z(0)),
                                                entry(4.0, {4, 0, 0}, about_z(160))};
  const auto T = interpolate_pose(trajectory, 1.0, 0.02);
  ASSERT_TRUE(T);
  EXPECT_LT((T->translation() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((T->linear() - about_z(40).toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PoseInterpolation, TakesShorterArcWhenQuaternionSignsDiffer) {
  Eigen::Quaterniond q1 = about_z(90);
  q1.coeffs() = -q1.coeffs();  // same rotation
  const std::vector<TumPoseEntry> trajectory = {entry(0.0, {0, 0, 0}, about_z(0)),
                                                entry(1.0, {0, 0, 0}, q1)};
  const auto T = interpolate_pose(trajectory, 0.5, 0.02);
  ASSERT_TRUE(T);
  EXPECT_LT((T->linear() - about_z(45).toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PoseInterpolation, GivesEntryPoseExactlyAtItsStamp) {
  const std::vector<TumPoseEntry> trajectory = {entry(1.0, {1, 2, 3}, about_z(10)),
                                                entry(2.0, {4, 5, 6}, about_z(20)),
                                                entry(3.0, {7, 8, 9}, about_z(30))};
  const auto T = interpolate_pose(trajectory, 2.0, 0.02);
  ASSERT_TRUE(T);
  EXPECT_EQ(T->translation(), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(Eigen::Matrix3d(T->linear()), about_z(20).toRotationMatrix());
}

TEST(PoseInterpolation, UsesEndPoseWithinToleranceOutsideTheSpan) {
  const std::vector<TumPoseEntry> trajectory = {entry(1.0, {1, 0, 0}, about_z(0)),
                                                entry(2.0, {2, 0, 0}, about_z(0))};
  const auto before = interpolate_pose(trajectory, 0.99, 0.02);
  const auto after = interpolate_pose(trajectory, 2.02, 0.02);
  ASSERT_TRUE(before);
  ASSERT_TRUE(after);
  EXPECT_EQ(before->translation(), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(after->translation(), Eigen::Vector3d(2, 0, 0));
}

TEST(PoseInterpolation, RejectsStampsOutsideTheSpanBeyondTolerance) {
  const std::vector<TumPoseEntry> trajectory = {entry(1.0, {1, 0, 0}, about_z(0)),
                                                entry(2.0, {2, 0, 0}, about_z(0))};
  EXPECT_FALSE(interpolate_pose(trajectory, 0.97, 0.02));
  EXPECT_FALSE(interpolate_pose(trajectory, 2.03, 0.02));
  EXPECT_FALSE(interpolate_pose({}, 1.5, 0.02));
}

}  // namespace
}  // namespace semex
