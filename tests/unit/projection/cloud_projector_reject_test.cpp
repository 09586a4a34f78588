// CloudProjector rejections: every RejectReason, with a detail naming the frame id and, for
// bad class probabilities, the first offending pixel in row-major order and its value.

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string>
#include <string_view>

#include "semex/projection/cloud_projector.hpp"
#include "unit/projection/projection_test_support.hpp"

namespace semex {
namespace {

using test::set_probs;
using test::small_camera;
using test::small_frame;

std::array<float, 12> all_valid() {
  std::array<float, 12> a{};
  a.fill(2.0f);
  return a;
}

::testing::AssertionResult rejected(const ProjectionResult& r, RejectReason reason,
                                    std::initializer_list<std::string_view> parts) {
  if (r.reason != reason) {
    return ::testing::AssertionFailure() << "reason " << to_string(r.reason) << ", expected "
                                         << to_string(reason) << " (" << r.detail << ")";
  }
  for (const auto part : parts) {
    if (r.detail.find(part) == std::string::npos) {
      return ::testing::AssertionFailure()
             << "detail \"" << r.detail << "\" does not contain \"" << part << "\"";
    }
  }
  if (r.cloud.size() != 0 || r.cloud.frame_id != 42) {
    return ::testing::AssertionFailure() << "rejected cloud has points or the wrong frame id";
  }
  return ::testing::AssertionSuccess() << r.detail;
}

class CloudProjectorRejectTest : public ::testing::Test {
 protected:
  CloudProjector projector_{{}, small_camera(), 2};
  Frame frame_ = small_frame(all_valid());
};

TEST_F(CloudProjectorRejectTest, AcceptedFrameHasNoReason) {
  const ProjectionResult r = projector_.project(frame_);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.reason, RejectReason::kNone);
  EXPECT_TRUE(r.detail.empty());
}

TEST_F(CloudProjectorRejectTest, RejectsDepthThatIsNotFloat) {
  frame_.depth.convertTo(frame_.depth, CV_64FC1);
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kWrongDepthType,
                       {"frame 42", "CV_32FC1"}));
}

TEST_F(CloudProjectorRejectTest, RejectsMissingDepth) {
  frame_.depth = cv::Mat();
  EXPECT_TRUE(
      rejected(projector_.project(frame_), RejectReason::kWrongDepthType, {"frame 42", "empty"}));
}

TEST_F(CloudProjectorRejectTest, RejectsDepthOfTheWrongSize) {
  frame_.depth = cv::Mat(3, 5, CV_32FC1, cv::Scalar(2.0f));
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kWrongImageSize,
                       {"frame 42", "5x3", "4x3"}));
}

TEST_F(CloudProjectorRejectTest, RejectsProbabilityPlaneOfTheWrongSize) {
  frame_.class_probs[1] = cv::Mat(2, 4, CV_32FC1, cv::Scalar(0.3f));
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kWrongImageSize,
                       {"frame 42", "plane 1", "4x2"}));
}

TEST_F(CloudProjectorRejectTest, RejectsWrongNumberOfProbabilityPlanes) {
  frame_.class_probs.pop_back();
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kWrongClassCount,
                       {"frame 42", "1 probability planes, expected 2"}));
}

TEST_F(CloudProjectorRejectTest, RejectsProbabilityPlaneThatIsNotFloat) {
  frame_.class_probs[0].convertTo(frame_.class_probs[0], CV_64FC1);
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kWrongProbabilityType,
                       {"frame 42", "plane 0"}));
}

TEST_F(CloudProjectorRejectTest, RejectsNonFinitePose) {
  frame_.T_W_C.translation().y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(
      rejected(projector_.project(frame_), RejectReason::kNonFinitePose, {"frame 42", "T_W_C"}));
}

TEST_F(CloudProjectorRejectTest, RejectsProbabilitiesThatDoNotSumToOne) {
  set_probs(frame_, 2, 1, 0.7f, 0.5f);
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kProbabilityNotNormalised,
                       {"frame 42", "(u=2, v=1)", "sum to 1.2", "0.001"}));
}

TEST_F(CloudProjectorRejectTest, RejectsNegativeProbability) {
  set_probs(frame_, 3, 2, 1.2f, -0.2f);
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kProbabilityNegative,
                       {"frame 42", "(u=3, v=2)", "class 1 = -0.2"}));
}

TEST_F(CloudProjectorRejectTest, RejectsNonFiniteProbability) {
  set_probs(frame_, 1, 0, std::numeric_limits<float>::infinity(), 0.3f);
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kProbabilityNonFinite,
                       {"frame 42", "(u=1, v=0)", "class 0 = inf"}));
}

TEST_F(CloudProjectorRejectTest, ReportsTheFirstOffendingPixelInRowMajorOrder) {
  set_probs(frame_, 3, 2, 0.7f, 0.9f);
  set_probs(frame_, 0, 2, 0.1f, -0.5f);
  set_probs(frame_, 3, 1, 0.7f, std::numeric_limits<float>::quiet_NaN());
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kProbabilityNonFinite,
                       {"(u=3, v=1)", "class 1 = nan"}));
}

TEST_F(CloudProjectorRejectTest, RejectsAFrameWithNoDepthReturnAtAll) {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // 5 NaN, 4 zero, 2 +inf, 1 -inf: nothing came back anywhere.
  frame_ = small_frame({kNan, kNan, 0.0f, 0.0f, kInf, kNan, 0.0f, -kInf, kNan, kNan, kInf, 0.0f});
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kNoValidDepth,
                       {"frame 42", "no depth return in 12 pixels", "5 NaN", "4 zero", "3 inf"}));
  // Probabilities are not checked where nothing returned, so they do not change the reason.
  set_probs(frame_, 0, 0, 0.9f, 0.9f);
  EXPECT_TRUE(rejected(projector_.project(frame_), RejectReason::kNoValidDepth, {"frame 42"}));
  // Switched off, the blank frame is only free rays: 5 NaN + 4 zero + 2 +inf (not -inf).
  ProjectionConfig keep;
  keep.reject_without_returns = false;
  const ProjectionResult r = CloudProjector(keep, small_camera(), 2).project(frame_);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.cloud.size(), 0u);
  EXPECT_EQ(r.cloud.free_ray_ends.size(), 11u);
}

TEST_F(CloudProjectorRejectTest, AFrameOfZerosOnlySeesNothingInRangeAndIsKept) {
  // The simulator's view of the open sky: no return anywhere, but nothing invalid either.
  frame_ = small_frame(std::array<float, 12>{});
  const ProjectionResult r = projector_.project(frame_);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.cloud.size(), 0u);
  EXPECT_EQ(r.cloud.free_ray_ends.size(), 12u);
}

TEST_F(CloudProjectorRejectTest, OneReturnAnywhereIsEnoughEvenOutOfRange) {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  std::array<float, 12> depth{};
  depth.fill(kNan);
  depth[5] = 50.0f;  // beyond max range: a return (a free ray), not a failure
  frame_ = small_frame(depth);
  const ProjectionResult beyond = projector_.project(frame_);
  EXPECT_TRUE(beyond.ok()) << beyond.detail;
  EXPECT_EQ(beyond.cloud.stats.beyond_max_range, 1u);
  depth[5] = 0.1f;  // below min range: still a return
  frame_ = small_frame(depth);
  const ProjectionResult below = projector_.project(frame_);
  EXPECT_TRUE(below.ok()) << below.detail;
  EXPECT_EQ(below.cloud.stats.below_min_range, 1u);
  EXPECT_EQ(below.cloud.stats.nan, 11u);
}

TEST(RejectReasonTest, NamesAreStableSnakeCase) {
  EXPECT_EQ(to_string(RejectReason::kNone), "none");
  EXPECT_EQ(to_string(RejectReason::kWrongDepthType), "wrong_depth_type");
  EXPECT_EQ(to_string(RejectReason::kProbabilityNotNormalised), "probability_not_normalised");
  EXPECT_EQ(to_string(RejectReason::kProbabilityNonFinite), "probability_non_finite");
  EXPECT_EQ(to_string(RejectReason::kNoValidDepth), "no_valid_depth");
}

}  // namespace
}  // namespace semex
