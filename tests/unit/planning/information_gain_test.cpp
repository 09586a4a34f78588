// Per-voxel gains against hand-computed values (unknown-voxel units).
#include "semex/planning/information_gain.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace semex {
namespace {

const std::vector<double> kUniform{0.2, 0.2, 0.2, 0.2, 0.2};
const std::vector<double> kVessel{0.1, 0.1, 0.6, 0.1, 0.1};
constexpr std::array<float, 5> kUniformP{0.2f, 0.2f, 0.2f, 0.2f, 0.2f};
constexpr std::array<float, 5> kVesselP{0.05f, 0.05f, 0.8f, 0.05f, 0.05f};

// H(0.7) = -0.7 ln 0.7 - 0.3 ln 0.3 = 0.610864
constexpr double kH07 = 0.6108643020548935;

TEST(InformationGainTest, BircherCountsOnlyUnknownVoxels) {
  const VoxelGainModel m(GainKind::kBircher, kUniform);
  EXPECT_DOUBLE_EQ(m.unknown_voxel_gain(1.0), 1.0);
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.5, kUniformP, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.7, kVesselP, 1.0), 0.0);
}

TEST(InformationGainTest, OccupancyIsBinaryEntropyOverLn2) {
  const VoxelGainModel m(GainKind::kOccupancy, kVessel);
  EXPECT_DOUBLE_EQ(m.unknown_voxel_gain(3.0), 1.0);
  EXPECT_NEAR(m.known_voxel_gain(0.5, kVesselP, 1.0), 1.0, 1e-12);
  EXPECT_NEAR(m.known_voxel_gain(0.7, kVesselP, 1.0), kH07 / std::numbers::ln2, 1e-12);
  EXPECT_NEAR(m.known_voxel_gain(0.97, kUniformP, 1.0), 0.134742 / std::numbers::ln2, 1e-6);
}

TEST(InformationGainTest, SemanticIsPaperFormulaNormalisedByUnknownVoxel) {
  const VoxelGainModel m(GainKind::kSemantic, kVessel);
  // Unknown / uniform classes at p = 0.5: exactly 1.
  EXPECT_NEAR(m.known_voxel_gain(0.5, kUniformP, 1.0), 1.0, 1e-6);
  // p = 0.7, P = {.05 .05 .8 .05 .05}: sum_k w_k H_k = 0.4 * (-.05 ln .05) + 0.6 * (-.8 ln .8)
  //   = 0.4 * 0.149787 + 0.6 * 0.178515 = 0.059915 + 0.107109 = 0.167024;
  // norm = ln 2 * ln 5 / 5 = 0.223115; gain = 0.610864 * 0.167024 / 0.223115 = 0.457290.
  EXPECT_NEAR(m.known_voxel_gain(0.7, kVesselP, 1.0), 0.457290, 1e-5);
  EXPECT_NEAR(weighted_semantic_entropy(kVesselP, kVessel), 0.167024, 1e-6);
}

TEST(InformationGainTest, SemanticWeightsDoNotChangeAnUnknownVoxel) {
  // With uniform classes the weighted sum is the same for every w.
  const VoxelGainModel uniform(GainKind::kSemantic, kUniform);
  const VoxelGainModel vessel(GainKind::kSemantic, kVessel);
  EXPECT_NEAR(uniform.known_voxel_gain(0.6, kUniformP, 1.0),
              vessel.known_voxel_gain(0.6, kUniformP, 1.0), 1e-12);
}

TEST(InformationGainTest, ReducibleEntropyIsWhatTheClampingLeavesToRemove) {
  const VoxelGainModel m(GainKind::kSemanticFrontier, kVessel, 0.12, 0.97);
  // H(0.12) = 0.366925, H(0.97) = 0.134742; the floor at p is their linear interpolation.
  // p = 0.5: floor 0.263126, R = 0.430021 (the unit). p = 0.7: floor 0.208495,
  // R = 0.402369, 0.935697 units.
  EXPECT_NEAR(m.reducible_occupancy_entropy(0.5), 1.0, 1e-12);
  EXPECT_NEAR(m.reducible_occupancy_entropy(0.7), 0.935697, 1e-5);
  EXPECT_DOUBLE_EQ(m.reducible_occupancy_entropy(0.12), 0.0);
  EXPECT_DOUBLE_EQ(m.reducible_occupancy_entropy(0.97), 0.0);
  EXPECT_DOUBLE_EQ(m.reducible_occupancy_entropy(0.05), 0.0);
  EXPECT_GT(m.reducible_occupancy_entropy(0.13), 0.0);
  EXPECT_THROW(VoxelGainModel(GainKind::kSemanticFrontier, kVessel, 0.6, 0.97),
               std::invalid_argument);
}

TEST(InformationGainTest, FrontierScalesRemovableEntropyAndUnknownVoxelsByTheirRelevance) {
  const VoxelGainModel m(GainKind::kSemanticFrontier, kVessel);
  // The grid passes the relevance: 0.935697 units at p = 0.7, times 0.5 (open space at the
  // vessel-biased weights: 5 * 0.1).
  EXPECT_NEAR(m.known_voxel_gain(0.7, kVesselP, 0.5), 0.935697 * 0.5, 1e-5);
  EXPECT_NEAR(m.known_voxel_gain(0.5, kUniformP, 3.0), 3.0, 1e-12);
  // Free space observed to the clamp has nothing left to give (the paper's gains keep 53 %).
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.12, kUniformP, 1.0), 0.0);
  const VoxelGainModel paper(GainKind::kSemantic, kVessel);
  EXPECT_NEAR(paper.known_voxel_gain(0.12, kUniformP, 1.0), 0.366925 / std::numbers::ln2, 1e-5);
  EXPECT_DOUBLE_EQ(m.unknown_voxel_gain(3.0), 3.0);
  EXPECT_DOUBLE_EQ(m.unknown_voxel_gain(0.5), 0.5);
  // The paper's gains ignore the relevance.
  EXPECT_DOUBLE_EQ(paper.unknown_voxel_gain(3.0), 1.0);
}

TEST(InformationGainTest, RejectsBadWeights) {
  EXPECT_THROW(VoxelGainModel(GainKind::kSemantic, {0.5, 0.6}), std::invalid_argument);
  EXPECT_THROW(VoxelGainModel(GainKind::kSemantic, {1.5, -0.5}), std::invalid_argument);
  EXPECT_THROW(VoxelGainModel(GainKind::kSemantic, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace semex
