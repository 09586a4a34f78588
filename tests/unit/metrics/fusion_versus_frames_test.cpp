// FrameVoteTally and compare_fusion_with_frames: each frame's class of a voxel against the
// fused map's, on the same voxels of the hand-made tiny map.

#include "semex/metrics/fusion_versus_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/mapping/voxel_key.hpp"
#include "unit/metrics/tiny_map.hpp"

namespace semex {
namespace {

using test::fill_tiny_map;
using test::key_at;
using test::kTinyClasses;

std::uint64_t morton_at(int x, int y, int z) { return morton_code(key_at(x, y, z)); }

// One frame's updates and rows: `classes[i]` is the winning class of the update of
// `voxels[i]` (a row of log-likelihoods with 0 there, -1 elsewhere), or -1 for no class.
struct FrameUpdates {
  std::vector<VoxelUpdate> updates;
  std::vector<float> rows;
};

FrameUpdates frame_updates(std::initializer_list<std::pair<std::uint64_t, int>> voxel_classes) {
  FrameUpdates f;
  for (const auto& [morton, cls] : voxel_classes) {
    std::int32_t row = -1;
    if (cls >= 0) {
      row = static_cast<std::int32_t>(f.rows.size() / kTinyClasses);
      for (int k = 0; k < kTinyClasses; ++k) f.rows.push_back(k == cls ? 0.0f : -1.0f);
    }
    f.updates.push_back(VoxelUpdate{morton, 0.85f, row});
  }
  return f;
}

void add_updates(FrameVoteTally& tally, const FrameUpdates& f) {
  tally.add_frame(f.updates, f.rows);
}

// Ground truth as in surface_coverage_test: (0,0,0) 0, (0,1,0) 0, (1,0,0) 1, (2,0,0) 1,
// (3,3,3) 0.
GroundTruthSurface votes_test_gt() {
  GroundTruthSurface gt;
  gt.resolution = 1.0;
  gt.voxels = {{Eigen::Vector3i(0, 0, 0), 0},
               {Eigen::Vector3i(0, 1, 0), 0},
               {Eigen::Vector3i(1, 0, 0), 1},
               {Eigen::Vector3i(2, 0, 0), 1},
               {Eigen::Vector3i(3, 3, 3), 0}};
  return gt;
}

// Three frames:
//   (0,0,0): classes 0, 1, 0   -> votes (2, 1, 0)
//   (1,0,0): classes 1, 2, 2   -> votes (0, 1, 2)
//   (2,0,0): an update without a class (free space) -> no vote
//   (3,3,3): class 0 once      -> votes (1, 0, 0)
FrameVoteTally tiny_tally() {
  FrameVoteTally tally(kTinyClasses);
  add_updates(
      tally,
      frame_updates({{morton_at(0, 0, 0), 0}, {morton_at(1, 0, 0), 1}, {morton_at(2, 0, 0), -1}}));
  add_updates(
      tally,
      frame_updates({{morton_at(0, 0, 0), 1}, {morton_at(1, 0, 0), 2}, {morton_at(3, 3, 3), 0}}));
  add_updates(tally, frame_updates({{morton_at(0, 0, 0), 0}, {morton_at(1, 0, 0), 2}}));
  return tally;
}

TEST(FrameVoteTallyTest, CountsOneVotePerFrameForTheRowsMostLikelyClass) {
  const FrameVoteTally tally = tiny_tally();
  EXPECT_EQ(tally.frames(), 3u);
  EXPECT_EQ(tally.voxels(), 3u);  // (2,0,0) had no class update
  const auto v = tally.votes(morton_at(0, 0, 0));
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(std::vector<std::uint32_t>(v.begin(), v.end()), (std::vector<std::uint32_t>{2, 1, 0}));
  const auto w = tally.votes(morton_at(1, 0, 0));
  EXPECT_EQ(std::vector<std::uint32_t>(w.begin(), w.end()), (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_TRUE(tally.votes(morton_at(2, 0, 0)).empty());
  EXPECT_TRUE(tally.votes(morton_at(0, 1, 0)).empty());
}

TEST(FrameVoteTallyTest, ATieGoesToTheLowerClass) {
  FrameVoteTally tally(kTinyClasses);
  const std::vector<VoxelUpdate> updates{{morton_at(0, 0, 0), 0.85f, 0}};
  const std::vector<float> rows{-2.0f, -0.5f, -0.5f};
  tally.add_frame(updates, rows);
  const auto v = tally.votes(morton_at(0, 0, 0));
  EXPECT_EQ(std::vector<std::uint32_t>(v.begin(), v.end()), (std::vector<std::uint32_t>{0, 1, 0}));
}

TEST(FrameVoteTallyTest, RejectsARowOutsideTheRowsAndNoClasses) {
  FrameVoteTally tally(kTinyClasses);
  const std::vector<VoxelUpdate> updates{{morton_at(0, 0, 0), 0.85f, 1}};
  const std::vector<float> one_row{0.0f, -1.0f, -1.0f};
  EXPECT_THROW(tally.add_frame(updates, one_row), Error);
  EXPECT_THROW(FrameVoteTally(0), Error);
}

// The hand-computed result, field by field.
void expect_scores(const FusionVersusFrames& r, const FusionVersusFrames& want) {
  EXPECT_EQ(r.voxels, want.voxels);
  EXPECT_EQ(r.frame_votes, want.frame_votes);
  EXPECT_NEAR(r.single_frame_accuracy, want.single_frame_accuracy, 1e-12);
  EXPECT_NEAR(r.vote_accuracy, want.vote_accuracy, 1e-12);
  EXPECT_NEAR(r.majority_vote_accuracy, want.majority_vote_accuracy, 1e-12);
  EXPECT_NEAR(r.fused_accuracy, want.fused_accuracy, 1e-12);
}

// On the tiny map (P_occ 0.5): (0,0,0) fused class 0, (1,0,0) fused class 2, (3,3,3) p 0.6
// fused class 0 are compared; (2,0,0) is free and (0,1,0) has no node.
//   single frame: (2/3 + 1/3 + 1) / 3 = 2/3;   votes: (2 + 1 + 1) / 7 = 4/7
//   majority: 0 right, 2 wrong, 0 right = 2/3;  fused: the same = 2/3
TEST(FusionVersusFramesTest, TinyMapMatchesHandComputation) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const FusionVersusFrames r = compare_fusion_with_frames(tiny_tally(), tree, votes_test_gt(), 0.5);
  expect_scores(r, {3, 7, 2.0 / 3.0, 4.0 / 7.0, 2.0 / 3.0, 2.0 / 3.0});

  const nlohmann::json j = r.to_json();
  EXPECT_EQ(j["voxels"].get<int>(), 3);
  EXPECT_NEAR(j["vote_accuracy"].get<double>(), 4.0 / 7.0, 1e-12);
}

// At P_occ 0.7 (3,3,3) is free: (0,0,0) and (1,0,0) remain, every score (2/3 + 1/3) / 2 or
// (2 + 1) / 6 = 1/2, majority and fused one of two.
TEST(FusionVersusFramesTest, OnlyVoxelsTheMapHoldsOccupiedAreCompared) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const FusionVersusFrames r = compare_fusion_with_frames(tiny_tally(), tree, votes_test_gt(), 0.7);
  expect_scores(r, {2, 6, 0.5, 0.5, 0.5, 0.5});
}

TEST(FusionVersusFramesTest, NothingComparedGivesNullScores) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  const FusionVersusFrames r =
      compare_fusion_with_frames(FrameVoteTally(kTinyClasses), tree, votes_test_gt(), 0.5);
  EXPECT_EQ(r.voxels, 0u);
  EXPECT_TRUE(std::isnan(r.single_frame_accuracy));
  EXPECT_TRUE(std::isnan(r.fused_accuracy));
  EXPECT_TRUE(r.to_json()["single_frame_accuracy"].is_null());
}

TEST(FusionVersusFramesTest, RejectsAnotherClassCountOrResolution) {
  SemanticOcTree tree(1.0, kTinyClasses);
  fill_tiny_map(tree);
  EXPECT_THROW((void)compare_fusion_with_frames(FrameVoteTally(2), tree, votes_test_gt(), 0.5),
               Error);
  GroundTruthSurface coarse = votes_test_gt();
  coarse.resolution = 2.0;
  EXPECT_THROW((void)compare_fusion_with_frames(tiny_tally(), tree, coarse, 0.5), Error);
}

}  // namespace
}  // namespace semex
