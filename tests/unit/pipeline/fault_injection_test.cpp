// The fault injectors on small synthetic frames: each frame fault spoils what it says
// (frame_faults), FaultySource applies the plan's fault per frame, skips dropped frames and
// delivers duplicates, counting each; BadProbsSegmenter breaks the sum of the planes on its
// frames only; StallInjector stalls the drawn stage and a stop ends the stall.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "pipeline/faults/bad_probs_segmenter.hpp"
#include "pipeline/faults/fault_plan.hpp"
#include "pipeline/faults/faulty_source.hpp"
#include "pipeline/faults/frame_faults.hpp"
#include "pipeline/faults/stall_injector.hpp"
#include "pipeline/frame_validator.hpp"
#include "semex/core/class_set.hpp"
#include "semex/projection/cloud_projector.hpp"
#include "semex/segmentation/oracle_segmenter.hpp"

namespace semex::pipeline {
namespace {

constexpr int kW = 16;
constexpr int kH = 12;

PinholeCamera camera() { return PinholeCamera::from_hfov(kW, kH, 90.0, 0.3, 10.0); }

Frame make_frame(std::uint64_t id) {
  Frame f;
  f.id = id;
  f.stamp = 0.1 * static_cast<double>(id);
  f.T_W_C.translation() = Eigen::Vector3d(0.05 * static_cast<double>(id), 4.0, 3.0);
  f.bgr = cv::Mat(kH, kW, CV_8UC3, cv::Scalar(90, 90, 90));
  f.depth = cv::Mat(kH, kW, CV_32FC1, cv::Scalar(3.0f));
  f.labels = cv::Mat(kH, kW, CV_8UC1, cv::Scalar(2));
  return f;
}

GeneratorSource frames(std::size_t n) {
  auto next = std::make_shared<std::uint64_t>(0);
  return GeneratorSource(camera(), [next, n]() -> std::unique_ptr<Frame> {
    if (*next >= n) return nullptr;
    return std::make_unique<Frame>(make_frame((*next)++));
  });
}

int count_if_depth(const Frame& f, bool (*pred)(float)) {
  int n = 0;
  for (int v = 0; v < f.depth.rows; ++v) {
    for (int u = 0; u < f.depth.cols; ++u) n += pred(f.depth.at<float>(v, u)) ? 1 : 0;
  }
  return n;
}

TEST(FrameFaultsTest, DepthPatchIsARectangleOfTheFractionInsideTheImage) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    Frame f = make_frame(0);
    (void)add_depth_patch(f, std::numeric_limits<float>::quiet_NaN(), 0.25, rng);
    // 16 x 12 at 1/4: 4 x 3 pixels.
    EXPECT_EQ(count_if_depth(f, [](float z) { return std::isnan(z); }), 12);
    EXPECT_EQ(count_if_depth(f, [](float z) { return z == 3.0f; }), kW * kH - 12);
  }
  Frame f = make_frame(0);
  (void)add_depth_patch(f, 0.0f, 1.0, rng);
  EXPECT_EQ(count_if_depth(f, [](float z) { return z == 0.0f; }), kW * kH);
}

TEST(FrameFaultsTest, InvalidFrameLeavesNoReturnAndProjectionRejectsIt) {
  std::mt19937_64 rng(2);
  Frame f = make_frame(4);
  (void)invalidate_depth(f, rng);
  EXPECT_EQ(count_if_depth(f, [](float z) { return std::isfinite(z) && z > 0.0f; }), 0);
  EXPECT_GT(count_if_depth(f, [](float z) { return std::isnan(z); }), 0);
  EXPECT_GT(count_if_depth(f, [](float z) { return z == 0.0f; }), 0);
  EXPECT_GT(count_if_depth(f, [](float z) { return std::isinf(z); }), 0);
  f.class_probs = {cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.5f)),
                   cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.5f))};
  const CloudProjector projector({}, camera(), 2);
  EXPECT_EQ(projector.project(f).reason, RejectReason::kNoValidDepth);
}

TEST(FrameFaultsTest, WrongSizeBadPoseAndPoseJumpAreCaughtByTheValidator) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 6; ++trial) {
    FrameValidator v({}, camera());
    ASSERT_TRUE(v.check(make_frame(0)).ok());
    Frame resized = make_frame(1);
    (void)resize_images(resized, rng);
    EXPECT_NE(resized.depth.cols, kW);
    EXPECT_EQ(resized.depth.size(), resized.bgr.size());
    EXPECT_EQ(v.check(resized).reason, kRejectWrongSize);
    Frame bad = make_frame(2);
    (void)spoil_pose(bad, rng);
    EXPECT_EQ(v.check(bad).reason, kRejectBadPose);
    Frame jumped = make_frame(3);
    const Eigen::Vector3d before = jumped.T_W_C.translation();
    (void)teleport(jumped, 10.0, rng);
    EXPECT_NEAR((jumped.T_W_C.translation() - before).norm(), 10.0, 1e-9);
    EXPECT_DOUBLE_EQ(jumped.T_W_C.translation().z(), before.z());
    EXPECT_EQ(v.check(jumped).reason, kRejectPoseJump);
    EXPECT_TRUE(v.check(make_frame(4)).ok());  // the flight goes on from frame 0
  }
}

TEST(FrameFaultsTest, ScaledProbabilitiesSumAwayFromOne) {
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    Frame f = make_frame(0);
    f.class_probs = {cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.25f)),
                     cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.75f))};
    (void)scale_probabilities(f, rng);
    const float sum = f.class_probs[0].at<float>(5, 5) + f.class_probs[1].at<float>(5, 5);
    EXPECT_TRUE((sum >= 0.5f && sum <= 0.8f) || (sum >= 1.25f && sum <= 2.0f)) << sum;
    EXPECT_FLOAT_EQ(f.class_probs[0].at<float>(0, 0) * 3.0f, f.class_probs[1].at<float>(0, 0));
  }
}

TEST(FaultySourceTest, AppliesThePlansFaultToEachFrameAndCountsIt) {
  const FaultPlan plan(parse_fault_list("nan_depth,bad_pose,drop,duplicate,stall"),
                       {0.15, 0.25, 10.0, 0}, 5);
  GeneratorSource inner = frames(200);
  FaultCounts counts;
  FaultySource source(inner, plan, counts);
  EXPECT_EQ(source.camera().width, kW);
  std::multiset<std::uint64_t> ids;
  std::uint64_t last_id = 0;
  bool first = true;
  std::map<FaultKind, std::uint64_t> seen;
  while (auto f = source.next()) {
    const auto fault = plan.fault_for(f->id);
    const bool copy = !first && f->id == last_id;
    ids.insert(f->id);
    if (copy) {
      EXPECT_EQ(fault, FaultKind::kDuplicate);
      ++seen[FaultKind::kDuplicate];
    } else if (fault == FaultKind::kNanDepth) {
      EXPECT_EQ(count_if_depth(*f, [](float z) { return std::isnan(z); }), 12) << f->id;
      ++seen[*fault];
    } else if (fault == FaultKind::kBadPose) {
      const Eigen::Matrix3d R = f->T_W_C.linear();
      EXPECT_TRUE(!f->T_W_C.matrix().allFinite() ||
                  !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity()))
          << f->id;
      ++seen[*fault];
    } else {
      EXPECT_NE(fault, FaultKind::kDrop) << "dropped frame " << f->id << " delivered";
      EXPECT_EQ(count_if_depth(*f, [](float z) { return z == 3.0f; }), kW * kH) << f->id;
      EXPECT_TRUE(f->T_W_C.matrix().allFinite());
    }
    first = false;
    last_id = f->id;
  }
  std::uint64_t drops = 0;
  std::uint64_t stalls = 0;
  for (std::uint64_t id = 0; id < 200; ++id) {
    drops += plan.fault_for(id) == FaultKind::kDrop;
    stalls += plan.fault_for(id) == FaultKind::kStall;
    const std::size_t expected = plan.fault_for(id) == FaultKind::kDrop        ? 0
                                 : plan.fault_for(id) == FaultKind::kDuplicate ? 2
                                                                               : 1;
    EXPECT_EQ(ids.count(id), expected) << id;
  }
  EXPECT_GT(drops, 10u);
  EXPECT_EQ(counts.get(FaultKind::kDrop), drops);
  EXPECT_EQ(counts.get(FaultKind::kDuplicate), seen[FaultKind::kDuplicate]);
  EXPECT_EQ(counts.get(FaultKind::kNanDepth), seen[FaultKind::kNanDepth]);
  EXPECT_EQ(counts.get(FaultKind::kBadPose), seen[FaultKind::kBadPose]);
  EXPECT_GT(seen[FaultKind::kDuplicate], 10u);
  // Stalls are the stages' business: the source delivers those frames untouched, uncounted.
  EXPECT_GT(stalls, 10u);
  EXPECT_EQ(counts.get(FaultKind::kStall), 0u);
  EXPECT_EQ(source.pulled(), 200u);
  EXPECT_EQ(source.delivered(), 200u - drops + seen[FaultKind::kDuplicate]);
}

TEST(FaultySourceTest, DuplicateIsADeepCopyWithTheSameIdAndStamp) {
  const FaultPlan plan({FaultKind::kDuplicate}, {1.0, 0.25, 10.0, 0}, 1);
  GeneratorSource inner = frames(1);
  FaultCounts counts;
  FaultySource source(inner, plan, counts);
  auto a = source.next();
  auto b = source.next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->id, b->id);
  EXPECT_EQ(a->stamp, b->stamp);
  EXPECT_NE(a->depth.data, b->depth.data);
  EXPECT_EQ(cv::norm(a->depth, b->depth, cv::NORM_INF), 0.0);
  EXPECT_FALSE(source.next());
  EXPECT_EQ(counts.get(FaultKind::kDuplicate), 1u);
  FrameValidator v({}, camera());
  EXPECT_TRUE(v.check(*a).ok());
  EXPECT_EQ(v.check(*b).reason, kRejectStaleStamp);
}

TEST(FaultySourceTest, StopEndsDeliveryAndReachesTheInnerSource) {
  const FaultPlan plan({FaultKind::kDuplicate}, {1.0, 0.25, 10.0, 0}, 1);
  GeneratorSource inner = frames(10);
  FaultCounts counts;
  FaultySource source(inner, plan, counts);
  ASSERT_TRUE(source.next());
  source.request_stop();
  EXPECT_FALSE(source.next());  // not even the pending duplicate
  EXPECT_FALSE(inner.next());
  EXPECT_EQ(counts.get(FaultKind::kDuplicate), 0u);
}

TEST(BadProbsSegmenterTest, BreaksTheSumOnPlannedFramesOnlyAndProjectionRejectsThem) {
  const FaultPlan plan({FaultKind::kBadProbs, FaultKind::kDrop}, {0.3, 0.25, 10.0, 0}, 9);
  FaultCounts counts;
  BadProbsSegmenter seg(std::make_unique<OracleSegmenter>(OracleConfig{}, 5, 1), plan, counts);
  EXPECT_EQ(seg.num_classes(), 5);
  EXPECT_EQ(seg.name(), "oracle+bad_probs");
  const CloudProjector projector({}, camera(), 5);
  std::uint64_t planned = 0;
  for (std::uint64_t id = 0; id < 60; ++id) {
    Frame f = make_frame(id);
    ASSERT_TRUE(seg.segment(f).ok());
    const ProjectionResult r = projector.project(f);
    if (plan.fault_for(id) == FaultKind::kBadProbs) {
      ++planned;
      EXPECT_EQ(r.reason, RejectReason::kProbabilityNotNormalised) << id;
    } else {
      EXPECT_TRUE(r.ok()) << id << ": " << r.detail;
    }
  }
  EXPECT_GT(planned, 5u);
  EXPECT_EQ(counts.get(FaultKind::kBadProbs), planned);
  // A frame the real segmenter rejects stays rejected, and is not counted.
  for (std::uint64_t id = 0; id < 60; ++id) {
    if (plan.fault_for(id) != FaultKind::kBadProbs) continue;
    Frame f = make_frame(id);
    f.labels = cv::Mat();
    EXPECT_FALSE(seg.segment(f).ok());
    break;
  }
  EXPECT_EQ(counts.get(FaultKind::kBadProbs), planned);
}

TEST(StallInjectorTest, StallsOnlyTheDrawnStageAndStopEndsTheStall) {
  const FaultPlan plan({FaultKind::kStall}, {1.0, 0.25, 10.0, 60000}, 2);
  FaultCounts counts;
  StallInjector stalls(plan, counts);
  std::set<Stage> drawn;
  for (std::uint64_t id = 0; id < 40; ++id) drawn.insert(*stalls.stalled_stage(id));
  EXPECT_EQ(drawn.size(), 4u);  // capture, segmentation, projection, fusion
  EXPECT_EQ(drawn.count(Stage::kPlanning), 0u);
  const Frame f = make_frame(0);
  const Stage stalled = *stalls.stalled_stage(0);
  const Stage other = stalled == Stage::kFusion ? Stage::kCapture : Stage::kFusion;
  const auto t0 = std::chrono::steady_clock::now();
  stalls.before(other, f);  // not this frame's stage: returns at once
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
  EXPECT_EQ(counts.get(FaultKind::kStall), 0u);
  // The stalled stage sleeps up to 60 s; stop() from another thread ends it.
  std::thread stopper([&] {
    while (counts.get(FaultKind::kStall) == 0) std::this_thread::yield();
    stalls.stop();
  });
  const auto t1 = std::chrono::steady_clock::now();
  stalls.before(stalled, f);
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::seconds(30));
  EXPECT_EQ(counts.get(FaultKind::kStall), 1u);
  stalls.before(stalled, f);  // after stop: no wait
  EXPECT_EQ(counts.get(FaultKind::kStall), 2u);
}

TEST(StallInjectorTest, FramesWithoutTheFaultDoNotStall) {
  const FaultPlan plan({FaultKind::kStall, FaultKind::kDrop}, {0.5, 0.25, 10.0, 60000}, 2);
  FaultCounts counts;
  StallInjector stalls(plan, counts);
  for (std::uint64_t id = 0; id < 50; ++id) {
    if (plan.fault_for(id) == FaultKind::kStall) continue;
    EXPECT_FALSE(stalls.stalled_stage(id));
    for (const Stage s :
         {Stage::kCapture, Stage::kSegmentation, Stage::kProjection, Stage::kFusion}) {
      stalls.before(s, make_frame(id));
    }
  }
  EXPECT_EQ(counts.get(FaultKind::kStall), 0u);
}

TEST(StallInjectorTest, PlansStallOnTheirOwnDrawAndStopEndsTheStall) {
  const FaultPlan mixed({FaultKind::kStall, FaultKind::kDrop}, {0.5, 0.25, 10.0, 60000}, 2);
  FaultCounts counts;
  StallInjector stalls(mixed, counts);
  int stalled = 0;
  for (int i = 1; i <= 200; ++i) {
    const bool expected = mixed.fault_for(StallInjector::kPlanKeyBase +
                                          static_cast<std::uint64_t>(i)) == FaultKind::kStall;
    EXPECT_EQ(stalls.plan_stalls(i), expected) << "plan " << i;
    stalled += expected;
    if (!expected) stalls.before_plan(i);  // returns at once, counts nothing
  }
  // Each kind owns p = 0.5 of the unit interval: about half of the plans (binomial, 200
  // draws: 100 +- 7).
  EXPECT_GT(stalled, 70);
  EXPECT_LT(stalled, 130);
  EXPECT_EQ(counts.get(FaultKind::kStall), 0u);

  const FaultPlan always({FaultKind::kStall}, {1.0, 0.25, 10.0, 60000}, 2);
  StallInjector held(always, counts);
  ASSERT_TRUE(held.plan_stalls(1));
  std::thread stopper([&] {
    while (counts.get(FaultKind::kStall) == 0) std::this_thread::yield();
    held.stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  held.before_plan(1);  // would sleep 60 s
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
  EXPECT_EQ(counts.get(FaultKind::kStall), 1u);
}

}  // namespace
}  // namespace semex::pipeline
