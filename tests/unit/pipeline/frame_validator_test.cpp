// FrameValidator: the capture stage's checks on hand-made 8 x 6 frames at 10 Hz, with the
// numbers worked by hand: a 2 m step in 0.1 s is 20 m/s (the bound, accepted), 2.1 m is
// 21 m/s (rejected); a 72 degree turn in 0.1 s is 720 degrees/s (accepted), 73 is not.

#include "pipeline/frame_validator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "semex/core/errors.hpp"

namespace semex::pipeline {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

PinholeCamera validator_camera() {
  PinholeCamera c;
  c.width = 8;
  c.height = 6;
  c.fx = c.fy = 4.0;
  c.cx = 3.5;
  c.cy = 2.5;
  return c;
}

Frame frame(std::uint64_t id, double stamp, double x = 0.0, double yaw_deg = 0.0) {
  Frame f;
  f.id = id;
  f.stamp = stamp;
  f.T_W_C.linear() =
      Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.T_W_C.translation() = Eigen::Vector3d(x, 2.0, 3.0);
  f.bgr = cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth = cv::Mat(6, 8, CV_32FC1, cv::Scalar(2.0f));
  f.labels = cv::Mat(6, 8, CV_8UC1, cv::Scalar(1));
  return f;
}

::testing::AssertionResult rejected(const FrameVerdict& v, std::string_view reason,
                                    std::initializer_list<std::string_view> parts) {
  if (v.reason != reason) {
    return ::testing::AssertionFailure()
           << "reason '" << v.reason << "', expected '" << reason << "' (" << v.detail << ")";
  }
  for (const auto part : parts) {
    if (v.detail.find(part) == std::string::npos) {
      return ::testing::AssertionFailure()
             << "detail \"" << v.detail << "\" lacks \"" << part << "\"";
    }
  }
  return ::testing::AssertionSuccess();
}

class FrameValidatorTest : public ::testing::Test {
 protected:
  FrameValidator validator_{{}, validator_camera()};
};

TEST_F(FrameValidatorTest, AcceptsASteadyFlight) {
  for (int i = 0; i < 5; ++i) {
    const FrameVerdict v = validator_.check(frame(i, 0.1 * i, 0.1 * i, 3.0 * i));
    EXPECT_TRUE(v.ok()) << v.reason << ": " << v.detail;
    EXPECT_TRUE(v.detail.empty());
  }
}

TEST_F(FrameValidatorTest, RejectsNonFinitePose) {
  Frame f = frame(7, 0.0);
  f.T_W_C.translation().y() = kNan;
  EXPECT_TRUE(rejected(validator_.check(f), kRejectBadPose, {"frame 7", "not finite"}));
  f = frame(8, 0.0);
  f.T_W_C.linear()(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(rejected(validator_.check(f), kRejectBadPose, {"frame 8", "not finite"}));
}

TEST_F(FrameValidatorTest, RejectsAPoseThatIsNotRigid) {
  Frame scaled = frame(3, 0.0);
  scaled.T_W_C.linear() *= 1.01;  // R^T R = 1.0201 I
  EXPECT_TRUE(rejected(validator_.check(scaled), kRejectBadPose,
                       {"frame 3", "not a rigid motion", "0.0201"}));
  Frame mirrored = frame(4, 0.0);
  mirrored.T_W_C.linear()(2, 2) = -1.0;  // orthonormal, det -1: a reflection
  EXPECT_TRUE(rejected(validator_.check(mirrored), kRejectBadPose, {"det R = -1"}));
  Frame projective = frame(5, 0.0);
  projective.T_W_C.matrix()(3, 0) = 0.5;
  EXPECT_TRUE(
      rejected(validator_.check(projective), kRejectBadPose, {"last row is (0.5, 0, 0, 1)"}));
}

TEST_F(FrameValidatorTest, RejectsImagesOfAnotherSizeOrType) {
  Frame small = frame(1, 0.0);
  small.depth = cv::Mat(3, 4, CV_32FC1, cv::Scalar(2.0f));
  EXPECT_TRUE(rejected(validator_.check(small), kRejectWrongSize,
                       {"frame 1", "depth image is 4x3 CV_32FC1", "camera is 8x6"}));
  Frame wrong_type = frame(2, 0.0);
  wrong_type.depth = cv::Mat(6, 8, CV_16UC1, cv::Scalar(2000));
  EXPECT_TRUE(rejected(validator_.check(wrong_type), kRejectWrongSize, {"8x6 CV_16UC1"}));
  Frame no_colour = frame(3, 0.0);
  no_colour.bgr = cv::Mat();
  EXPECT_TRUE(rejected(validator_.check(no_colour), kRejectWrongSize, {"colour image is empty"}));
  Frame labels = frame(4, 0.0);
  labels.labels = cv::Mat(5, 8, CV_8UC1, cv::Scalar(0));
  EXPECT_TRUE(rejected(validator_.check(labels), kRejectWrongSize, {"labels are 8x5"}));
  // Labels are optional (the network needs none); a frame without them is not the capture's
  // concern.
  Frame unlabelled = frame(5, 0.0);
  unlabelled.labels = cv::Mat();
  EXPECT_TRUE(validator_.check(unlabelled).ok());
}

TEST_F(FrameValidatorTest, NoReturnDepthIsNotACaptureRejection) {
  Frame f = frame(1, 0.0);
  f.depth.setTo(cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  f.depth.at<float>(0, 0) = 0.0f;
  f.depth.at<float>(1, 1) = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(validator_.check(f).ok());
}

TEST_F(FrameValidatorTest, RejectsDuplicateAndOutOfOrderStamps) {
  ASSERT_TRUE(validator_.check(frame(10, 1.0)).ok());
  EXPECT_TRUE(rejected(validator_.check(frame(10, 1.0)), kRejectStaleStamp,
                       {"frame 10", "not after 1 s of the last accepted frame 10", "duplicate"}));
  EXPECT_TRUE(rejected(validator_.check(frame(9, 0.9)), kRejectStaleStamp,
                       {"frame 9", "0.9 s", "out of order"}));
  Frame nan_stamp = frame(11, kNan);
  EXPECT_TRUE(rejected(validator_.check(nan_stamp), kRejectStaleStamp, {"frame 11", "not finite"}));
  // The rejected ones did not move the reference: frame 11 at 1.1 s follows frame 10.
  EXPECT_TRUE(validator_.check(frame(11, 1.1)).ok());
}

TEST_F(FrameValidatorTest, FirstFrameNeedsOnlyAFiniteStamp) {
  EXPECT_TRUE(rejected(validator_.check(frame(0, std::numeric_limits<double>::infinity())),
                       kRejectStaleStamp, {"not finite"}));
  EXPECT_TRUE(validator_.check(frame(1, -5.0, 1000.0, 170.0)).ok());
}

TEST_F(FrameValidatorTest, SpeedAtTheBoundPassesAndAboveItIsAJump) {
  ASSERT_TRUE(validator_.check(frame(0, 0.0, 0.0)).ok());
  // 2 m in 0.1 s = 20 m/s: at the bound. (Not exactly 2.0 m: 0.1 s is not exact in binary.)
  EXPECT_TRUE(validator_.check(frame(1, 0.1, 1.999)).ok());
  const FrameVerdict jump = validator_.check(frame(2, 0.2, 1.999 + 2.1));
  EXPECT_TRUE(
      rejected(jump, kRejectPoseJump,
               {"frame 2", "moved 2.1 m in 0.1 s since frame 1", "21 m/s", "max_speed_mps 20"}));
  // Against the last accepted frame (1): frame 3 at 0.3 s, 2 m on, is 10 m/s.
  EXPECT_TRUE(validator_.check(frame(3, 0.3, 3.999)).ok());
}

TEST_F(FrameValidatorTest, TurnRateAtTheBoundPassesAndAboveItIsAJump) {
  ASSERT_TRUE(validator_.check(frame(0, 0.0, 0.0, 0.0)).ok());
  EXPECT_TRUE(validator_.check(frame(1, 0.1, 0.0, 71.9)).ok());  // 719 degrees/s
  EXPECT_TRUE(rejected(validator_.check(frame(2, 0.2, 0.0, 71.9 + 73.0)), kRejectPoseJump,
                       {"frame 2", "turned 73 degrees in 0.1 s since frame 1", "730 degrees/s",
                        "max_yaw_rate_deg_s 720"}));
  // Across +-180 degrees the shorter way round counts: 170 -> -170 is a 20 degree turn.
  FrameValidator v({}, validator_camera());
  ASSERT_TRUE(v.check(frame(0, 0.0, 0.0, 170.0)).ok());
  EXPECT_TRUE(v.check(frame(1, 0.1, 0.0, -170.0)).ok());
}

TEST_F(FrameValidatorTest, BoundsComeFromTheConfig) {
  FrameValidator slow({1.0, 10.0}, validator_camera());
  ASSERT_TRUE(slow.check(frame(0, 0.0, 0.0)).ok());
  EXPECT_TRUE(rejected(slow.check(frame(1, 1.0, 1.5)), kRejectPoseJump, {"1.5 m/s"}));
  EXPECT_TRUE(rejected(slow.check(frame(2, 1.0 + 1.0, 0.0, 20.0 + 1.0)), kRejectPoseJump,
                       {"21 degrees in 2 s", "10.5 degrees/s"}));
}

TEST_F(FrameValidatorTest, ChecksComeInOrderPoseSizeStampMotion) {
  ASSERT_TRUE(validator_.check(frame(0, 1.0)).ok());
  Frame everything = frame(0, 1.0, 500.0);  // duplicate stamp and a 500 m jump
  everything.depth = cv::Mat(2, 2, CV_32FC1);
  everything.T_W_C.translation().x() = kNan;
  EXPECT_EQ(validator_.check(everything).reason, kRejectBadPose);
  everything.T_W_C.translation().x() = 500.0;
  EXPECT_EQ(validator_.check(everything).reason, kRejectWrongSize);
  everything.depth = cv::Mat(6, 8, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_EQ(validator_.check(everything).reason, kRejectStaleStamp);
  everything.stamp = 1.1;
  EXPECT_EQ(validator_.check(everything).reason, kRejectPoseJump);
}

// A relocalisation at frame 10: the pose estimate moves 50 m in one step and the flight goes
// on from there at 1 m/s. With relocalise_after_frames 3, frames 10 and 11 are rejected
// (the track is 1, then 2 long) and frame 12 is accepted as the new reference.
TEST_F(FrameValidatorTest, ATrackOfConsistentJumpsBecomesTheNewReference) {
  FrameValidator v({20.0, 720.0, 3}, validator_camera());
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(v.check(frame(i, 0.1 * i, 0.1 * i)).ok());
  EXPECT_TRUE(
      rejected(v.check(frame(10, 1.0, 51.0)), kRejectPoseJump, {"frame 10", "since frame 9"}));
  EXPECT_TRUE(rejected(v.check(frame(11, 1.1, 51.1)), kRejectPoseJump, {"since frame 9"}));
  const FrameVerdict moved = v.check(frame(12, 1.2, 51.2));
  ASSERT_TRUE(moved.ok()) << moved.reason << ": " << moved.detail;
  EXPECT_TRUE(moved.relocalised);
  for (const std::string_view part :
       {"relocalised: frames 10 to 12 (3 in a row)", "not with frame 9", "moved 50.3 m in 0.3 s"}) {
    EXPECT_NE(moved.detail.find(part), std::string::npos) << moved.detail;
  }
  EXPECT_EQ(v.relocalisations(), 1u);
  // Frame 12 is the reference now: frame 13 flies on from it, and a return to the old track
  // is the jump.
  const FrameVerdict next = v.check(frame(13, 1.3, 51.3));
  EXPECT_TRUE(next.ok());
  EXPECT_FALSE(next.relocalised);
  EXPECT_TRUE(
      rejected(v.check(frame(14, 1.4, 1.4)), kRejectPoseJump, {"frame 14", "since frame 13"}));
}

TEST_F(FrameValidatorTest, ScatteredOutliersNeverMakeATrack) {
  FrameValidator v({20.0, 720.0, 2}, validator_camera());
  ASSERT_TRUE(v.check(frame(0, 0.0, 0.0)).ok());
  // Teleports in alternating directions: each disagrees with the one before, so each starts
  // a track of 1 again.
  for (int i = 1; i <= 8; ++i) {
    const double x = (i % 2 == 0 ? 100.0 : -100.0) + 0.1 * i;
    EXPECT_EQ(v.check(frame(i, 0.1 * i, x)).reason, kRejectPoseJump) << "frame " << i;
  }
  // An outlier between good frames: the good frame clears the track, so the next outlier,
  // which agrees with the first, is only 1 long.
  ASSERT_TRUE(v.check(frame(9, 0.9, 0.9)).ok());
  EXPECT_EQ(v.check(frame(10, 1.0, 60.0)).reason, kRejectPoseJump);
  ASSERT_TRUE(v.check(frame(11, 1.1, 1.1)).ok());
  EXPECT_EQ(v.check(frame(12, 1.2, 60.2)).reason, kRejectPoseJump);
  EXPECT_EQ(v.relocalisations(), 0u);
}

TEST_F(FrameValidatorTest, AClockRestartBecomesTheNewReference) {
  FrameValidator v({20.0, 720.0, 3}, validator_camera());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(v.check(frame(i, 100.0 + 0.1 * i, 0.1 * i)).ok());
  // The source restarts its clock at 0 s; duplicates of a stamp never make a track.
  EXPECT_EQ(v.check(frame(5, 0.0, 0.5)).reason, kRejectStaleStamp);
  EXPECT_EQ(v.check(frame(6, 0.0, 0.5)).reason, kRejectStaleStamp);
  EXPECT_EQ(v.check(frame(7, 0.1, 0.6)).reason, kRejectStaleStamp);
  const FrameVerdict restarted = v.check(frame(8, 0.2, 0.7));
  EXPECT_TRUE(restarted.ok() && restarted.relocalised) << restarted.detail;
  EXPECT_NE(restarted.detail.find("frames 6 to 8"), std::string::npos) << restarted.detail;
  EXPECT_TRUE(v.check(frame(9, 0.3, 0.8)).ok());
}

TEST_F(FrameValidatorTest, BadFramesNeitherExtendNorBreakATrack) {
  FrameValidator v({20.0, 720.0, 3}, validator_camera());
  ASSERT_TRUE(v.check(frame(0, 0.0, 0.0)).ok());
  EXPECT_EQ(v.check(frame(1, 0.1, 50.0)).reason, kRejectPoseJump);
  Frame broken = frame(2, 0.2, 50.1);
  broken.depth = cv::Mat(2, 2, CV_32FC1);
  EXPECT_EQ(v.check(broken).reason, kRejectWrongSize);
  Frame nan_stamp = frame(3, kNan, 50.2);
  EXPECT_EQ(v.check(nan_stamp).reason, kRejectStaleStamp);
  EXPECT_EQ(v.check(frame(4, 0.4, 50.3)).reason, kRejectPoseJump);  // the track is 2 long
  EXPECT_TRUE(v.check(frame(5, 0.5, 50.4)).relocalised);
}

TEST_F(FrameValidatorTest, ZeroNeverRelocalises) {
  FrameValidator v({20.0, 720.0, 0}, validator_camera());
  ASSERT_TRUE(v.check(frame(0, 0.0, 0.0)).ok());
  for (int i = 1; i < 50; ++i) {  // 500 m in at most 4.9 s: over 100 m/s
    EXPECT_EQ(v.check(frame(i, 0.1 * i, 500.0 + 0.1 * i)).reason, kRejectPoseJump);
  }
  EXPECT_EQ(v.relocalisations(), 0u);
}

TEST(FrameValidatorConfigTest, RejectsBoundsThatAreNotPositiveAndFinite) {
  for (const double bad : {0.0, -1.0, kNan, std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(FrameValidator({bad, 720.0}, validator_camera()), InvalidField);
    EXPECT_THROW(FrameValidator({20.0, bad}, validator_camera()), InvalidField);
  }
  try {
    FrameValidatorConfig{20.0, 0.0}.validate();
    FAIL() << "no throw";
  } catch (const InvalidField& e) {
    EXPECT_EQ(e.field(), "max_yaw_rate_deg_s");
  }
  for (const int bad : {-1, 1, 100001}) {
    try {
      FrameValidatorConfig{20.0, 720.0, bad}.validate();
      FAIL() << "no throw for " << bad;
    } catch (const InvalidField& e) {
      EXPECT_EQ(e.field(), "relocalise_after_frames");
    }
  }
  EXPECT_NO_THROW((FrameValidatorConfig{20.0, 720.0, 2}.validate()));
  PinholeCamera empty = validator_camera();
  empty.width = 0;
  EXPECT_THROW(FrameValidator({}, empty), Error);
}

TEST(FrameValidatorReasons, NamesAreStable) {
  EXPECT_EQ(kRejectBadPose, "bad_pose");
  EXPECT_EQ(kRejectWrongSize, "wrong_size");
  EXPECT_EQ(kRejectStaleStamp, "stale_stamp");
  EXPECT_EQ(kRejectPoseJump, "pose_jump");
}

}  // namespace
}  // namespace semex::pipeline
