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
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.5, kUniformP), 0.0);
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.7, kVesselP), 0.0);
}

TEST(InformationGainTest, OccupancyIsBinaryEntropyOverLn2) {
  const VoxelGainModel m(GainKind::kOccupancy, kVessel);
  EXPECT_DOUBLE_EQ(m.unknown_voxel_gain(3.0), 1.0);
  EXPECT_NEAR(m.known_voxel_gain(0.5, kVesselP), 1.0, 1e-12);
  EXPECT_NEAR(m.known_voxel_gain(0.7, kVesselP), kH07 / std::numbers::ln2, 1e-12);
  EXPECT_NEAR(m.known_voxel_gain(0.97, kUniformP), 0.134742 / std::numbers::ln2, 1e-6);
}

TEST(InformationGainTest, SemanticIsPaperFormulaNormalisedByUnknownVoxel) {
  const VoxelGainModel m(GainKind::kSemantic, kVessel);
  // Unknown / uniform classes at p = 0.5: exactly 1.
  EXPECT_NEAR(m.known_voxel_gain(0.5, kUniformP), 1.0, 1e-6);
  // p = 0.7, P = {.05 .05 .8 .05 .05}: sum_k w_k H_k = 0.4 * (-.05 ln .05) + 0.6 * (-.8 ln .8)
  //   = 0.4 * 0.149787 + 0.6 * 0.178515 = 0.059915 + 0.107109 = 0.167024;
  // norm = ln 2 * ln 5 / 5 = 0.223115; gain = 0.610864 * 0.167024 / 0.223115 = 0.457290.
  EXPECT_NEAR(m.known_voxel_gain(0.7, kVesselP), 0.457290, 1e-5);
  EXPECT_NEAR(weighted_semantic_entropy(kVesselP, kVessel), 0.167024, 1e-6);
}

TEST(InformationGainTest, SemanticWeightsDoNotChangeAnUnknownVoxel) {
  // With uniform classes the weighted sum is the same for every w.
  const VoxelGainModel uniform(GainKind::kSemantic, kUniform);
  const VoxelGainModel vessel(GainKind::kSemantic, kVessel);
  EXPECT_NEAR(uniform.known_voxel_gain(0.6, kUniformP), vessel.known_voxel_gain(0.6, kUniformP),
              1e-12);
}

TEST(InformationGainTest, FrontierGivesUnknownVoxelsTheirRelevanceAndKnownOnesNothing) {
  const VoxelGainModel m(GainKind::kSemanticFrontier, kVessel);
  EXPECT_DOUBLE_EQ(m.unknown_voxel_gain(3.0), 3.0);
  EXPECT_DOUBLE_EQ(m.unknown_voxel_gain(0.5), 0.5);
  // Known cells give nothing, converged or not, hull or open space.
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.5, kUniformP), 0.0);
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.7, kVesselP), 0.0);
  EXPECT_DOUBLE_EQ(m.known_voxel_gain(0.12, kUniformP), 0.0);
  // The paper's gains ignore the relevance and keep 53 % of an unknown voxel's entropy in
  // free space converged at the lower clamp.
  const VoxelGainModel paper(GainKind::kSemantic, kVessel);
  EXPECT_DOUBLE_EQ(paper.unknown_voxel_gain(3.0), 1.0);
  EXPECT_NEAR(paper.known_voxel_gain(0.12, kUniformP), 0.366925 / std::numbers::ln2, 1e-5);
}

TEST(InformationGainTest, FrontierWithUniformWeightsIsBirchersGain) {
  const VoxelGainModel frontier(GainKind::kSemanticFrontier, {0.2, 0.2, 0.2, 0.2, 0.2});
  const VoxelGainModel bircher(GainKind::kBircher, {0.2, 0.2, 0.2, 0.2, 0.2});
  // Every relevance is 5 * 0.2 = 1 (ExplorationGrid's open and class relevance alike).
  EXPECT_DOUBLE_EQ(frontier.unknown_voxel_gain(1.0), bircher.unknown_voxel_gain(1.0));
  for (double p : {0.12, 0.4, 0.5, 0.7, 0.97}) {
    EXPECT_DOUBLE_EQ(frontier.known_voxel_gain(p, kVesselP), bircher.known_voxel_gain(p, kVesselP));
  }
}

TEST(InformationGainTest, RejectsBadWeights) {
  EXPECT_THROW(VoxelGainModel(GainKind::kSemantic, {0.5, 0.6}), std::invalid_argument);
  EXPECT_THROW(VoxelGainModel(GainKind::kSemantic, {1.5, -0.5}), std::invalid_argument);
  EXPECT_THROW(VoxelGainModel(GainKind::kSemantic, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace semex
