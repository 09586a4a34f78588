#include "semex/io/stamp_association.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace semex {
namespace {

TEST(StampAssociation, MatchesNearestStampWithinTolerance) {
  const std::vector<double> rgb = {1.0, 1.1, 1.2};
  const std::vector<double> depth = {0.985, 1.008, 1.095, 1.13, 1.205};
  const auto match = associate_stamps(rgb, depth, 0.02);
  ASSERT_EQ(match.size(), 3u);
  EXPECT_EQ(match[0], 1u);
  EXPECT_EQ(match[1], 2u);
  EXPECT_EQ(match[2], 4u);
}

TEST(StampAssociation, LeavesStampsWithoutPartnerUnmatched) {
  const std::vector<double> rgb = {1.0, 1.1, 1.2};
  const std::vector<double> depth = {1.0, 1.15, 1.2};
  const auto match = associate_stamps(rgb, depth, 0.02);
  EXPECT_EQ(match[0], 0u);
  EXPECT_FALSE(match[1]);
  EXPECT_EQ(match[2], 2u);
}

TEST(StampAssociation, UsesEachOtherStampOnceClosestPairFirst) {
  // Both rgb stamps are near depth 1.01; the closer (1.015) takes it, 1.0 falls back to 0.99.
  const std::vector<double> rgb = {1.0, 1.015};
  const std::vector<double> depth = {0.99, 1.01};
  const auto match = associate_stamps(rgb, depth, 0.02);
  EXPECT_EQ(match[0], 0u);
  EXPECT_EQ(match[1], 1u);
  // With only one depth image, the farther rgb frame gets none.
  const std::vector<double> one = {1.01};
  const auto single = associate_stamps(rgb, one, 0.02);
  EXPECT_FALSE(single[0]);
  EXPECT_EQ(single[1], 0u);
}

TEST(StampAssociation, ToleranceIsInclusiveForSixDecimalStamps) {
  // 1.12 - 1.1 is 0.020000000000000018 in binary; it still counts as within 0.02.
  const std::vector<double> rgb = {1.1};
  const std::vector<double> depth = {1.12};
  EXPECT_EQ(associate_stamps(rgb, depth, 0.02)[0], 0u);
  EXPECT_FALSE(associate_stamps(rgb, depth, 0.019)[0]);
}

TEST(StampAssociation, HandlesEmptyLists) {
  const std::vector<double> none;
  const std::vector<double> rgb = {1.0};
  EXPECT_TRUE(associate_stamps(none, rgb, 0.02).empty());
  EXPECT_FALSE(associate_stamps(rgb, none, 0.02)[0]);
}

}  // namespace
}  // namespace semex
