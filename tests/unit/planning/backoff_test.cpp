// Backing off along the flown path when stuck.
#include "semex/planning/backoff.hpp"

#include <gtest/gtest.h>

namespace semex {
namespace {

std::vector<Waypoint> l_path() {
  // (0,0) -> (4,0) -> (4,3), then a turn on the spot at (4,3).
  return {{{0, 0, 2}, 0.0}, {{4, 0, 2}, 1.0}, {{4, 3, 2}, 2.0}, {{4, 3, 2}, 3.0}};
}

TEST(BackoffTest, RetracesThePathForTheDistance) {
  const std::vector<Waypoint> p = backoff_path(l_path(), 5.0);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p[0].position.isApprox(Eigen::Vector3d(4, 0, 2)));  // 3 m back
  EXPECT_DOUBLE_EQ(p[0].yaw, 1.0);
  EXPECT_TRUE(p[1].position.isApprox(Eigen::Vector3d(2, 0, 2)));  // 2 m more, interpolated
  EXPECT_DOUBLE_EQ(p[1].yaw, 0.0);
}

TEST(BackoffTest, StopsAtTheStartWhenThePathIsShorter) {
  const std::vector<Waypoint> p = backoff_path(l_path(), 100.0);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p.back().position.isApprox(Eigen::Vector3d(0, 0, 2)));
}

TEST(BackoffTest, PartOfTheFirstSegment) {
  const std::vector<Waypoint> p = backoff_path(l_path(), 1.0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(p[0].position.isApprox(Eigen::Vector3d(4, 2, 2)));
}

TEST(BackoffTest, TheFlownPathShrinksSoTheNextBackoffGoesFurther) {
  const std::vector<Waypoint> after = flown_after_backoff(l_path(), 5.0);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_TRUE(after[0].position.isApprox(Eigen::Vector3d(0, 0, 2)));
  EXPECT_TRUE(after[1].position.isApprox(Eigen::Vector3d(2, 0, 2)));
  const std::vector<Waypoint> again = backoff_path(after, 1.0);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_TRUE(again[0].position.isApprox(Eigen::Vector3d(1, 0, 2)));
  EXPECT_EQ(flown_after_backoff(l_path(), 100.0).size(), 1u);  // back at the start
  EXPECT_EQ(flown_after_backoff({}, 1.0).size(), 0u);
}

TEST(BackoffTest, NothingToGoBackTo) {
  EXPECT_TRUE(backoff_path({}, 2.0).empty());
  EXPECT_TRUE(backoff_path({{{1, 1, 1}, 0.0}}, 2.0).empty());
  EXPECT_TRUE(backoff_path({{{1, 1, 1}, 0.0}, {{1, 1, 1}, 1.0}}, 2.0).empty());  // turn only
  EXPECT_TRUE(backoff_path(l_path(), 0.0).empty());
  EXPECT_TRUE(backoff_path(l_path(), NAN).empty());
}

}  // namespace
}  // namespace semex
