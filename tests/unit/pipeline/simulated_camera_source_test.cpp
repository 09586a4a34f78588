// SimulatedCameraSource: fast pacing (frame 0 at the start pose, stamps one period apart,
// waiting for the planner at the end of a path, nullptr after end() or a stop) and real-time
// pacing (never early, no burst after a late consumer, which late_frames() counts). The
// release time of a frame is its capture started_ns, taken after the pacing wait. Sleeps
// appear only to make the consumer late, never to synchronise threads.

#include "pipeline/simulation/simulated_camera_source.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <latch>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/app_config.hpp"
#include "pipeline/exploration_mission.hpp"
#include "profiling/recorder/stage_recorder.hpp"
#include "semex/core/errors.hpp"
#include "support/durations.hpp"

namespace semex::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

MissionConfig small_mission() {
  return app::mission_config(app::load_app_config(
      app::default_config_path(),
      {"camera.width=128", "camera.height=72", "segmentation.backend=oracle"}));
}

std::int64_t released_ns(const Frame& f) {
  return f.stamps[static_cast<int>(Stage::kCapture)].started_ns;
}

class SimulatedCameraSourceTest : public ::testing::Test {
 protected:
  SimulatedCameraSourceTest()
      : config_(small_mission()),
        renderer_(config_.scene, config_.camera, config_.sky_class),
        start_(mission_start_pose(config_.planner)) {}

  MissionConfig config_;
  Renderer renderer_;
  Waypoint start_;
};

TEST_F(SimulatedCameraSourceTest, RejectsABadRate) {
  FlightController flight(config_.vehicle, start_, 10.0);
  EXPECT_THROW(SimulatedCameraSource(renderer_, flight, CapturePacing::kFast, 0.0, 1), Error);
  EXPECT_THROW(SimulatedCameraSource(renderer_, flight, CapturePacing::kRealTime, -1.0, 1), Error);
}

TEST_F(SimulatedCameraSourceTest, FastPacingRendersTheFlightAtTheFrameRate) {
  const double rate = 10.0;
  FlightController flight(config_.vehicle, start_, rate);
  flight.extend(turn_on_spot(start_, 90.0));  // 2 s at 45 deg/s
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kFast, rate, 7);
  EXPECT_EQ(source.camera().width, 128);

  std::unique_ptr<Frame> first = source.next();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->id, 0u);
  EXPECT_EQ(first->stamp, 0.0);
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.linear() = Eigen::AngleAxisd(start_.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_B.translation() = start_.position;
  EXPECT_TRUE(first->T_W_C.isApprox(T_W_B * config_.camera.T_B_C(), 1e-12));
  EXPECT_EQ(first->depth.cols, 128);
  EXPECT_EQ(first->depth.rows, 72);
  EXPECT_GT(released_ns(*first), 0);

  std::vector<std::unique_ptr<Frame>> frames;
  while (!flight.path_end().hovering) {
    std::unique_ptr<Frame> f = source.next();
    ASSERT_NE(f, nullptr);
    frames.push_back(std::move(f));
    ASSERT_LT(frames.size(), 100u);
  }
  // 2 s of turning at 10 Hz: about 20 frames after the first.
  EXPECT_GE(frames.size(), 19u);
  EXPECT_LE(frames.size(), 22u);
  double last = first->stamp;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i]->id, i + 1);
    EXPECT_NEAR(frames[i]->stamp - last, 1.0 / rate, 1e-9) << i;
    last = frames[i]->stamp;
  }
  EXPECT_EQ(source.frames(), frames.size() + 1);
  EXPECT_EQ(flight.trajectory_size(), frames.size() + 1);
  EXPECT_EQ(source.late_frames(), 0u);
}

TEST_F(SimulatedCameraSourceTest, FastPacingWaitsForThePlannersNextPath) {
  FlightController flight(config_.vehicle, start_, 10.0);
  flight.extend(turn_on_spot(start_, 45.0));
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kFast, 10.0, 7);
  while (!flight.path_end().hovering) ASSERT_NE(source.next(), nullptr);
  const std::size_t rendered = flight.trajectory_size();

  // The capture waits (no hover frames rendered) until the planner extends the path.
  std::latch waiting(1);
  std::unique_ptr<Frame> next;
  double waited_s = 0.0;
  std::thread capture([&] {
    waiting.count_down();
    const auto t0 = Clock::now();
    next = source.next();
    waited_s = test::seconds_since(t0);
  });
  waiting.wait();
  const Waypoint here = flight.path_end().pose;
  flight.extend({{here.position + Eigen::Vector3d(1.0, 0.0, 0.0), here.yaw}});
  capture.join();
  ASSERT_NE(next, nullptr);
  EXPECT_LT(waited_s, 5.0);
  EXPECT_EQ(next->id, rendered);
  EXPECT_EQ(flight.trajectory_size(), rendered + 1);
}

TEST_F(SimulatedCameraSourceTest, NextReturnsNullptrAfterEnd) {
  FlightController flight(config_.vehicle, start_, 10.0);
  flight.extend(turn_on_spot(start_, 90.0));
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kFast, 10.0, 7);
  ASSERT_NE(source.next(), nullptr);
  ASSERT_NE(source.next(), nullptr);
  flight.end();
  EXPECT_EQ(source.next(), nullptr);
  EXPECT_EQ(source.next(), nullptr);
  EXPECT_EQ(source.frames(), 2u);
}

TEST_F(SimulatedCameraSourceTest, EndWakesAFastCaptureWaitingForAPath) {
  FlightController flight(config_.vehicle, start_, 10.0);
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kFast, 10.0, 7);
  ASSERT_NE(source.next(), nullptr);  // the first frame needs no path
  std::latch waiting(1);
  bool got_frame = true;
  double waited_s = 0.0;
  std::thread capture([&] {
    waiting.count_down();
    const auto t0 = Clock::now();
    got_frame = source.next() != nullptr;
    waited_s = test::seconds_since(t0);
  });
  waiting.wait();
  flight.end();
  capture.join();
  EXPECT_FALSE(got_frame);
  EXPECT_LT(waited_s, 5.0);
}

TEST_F(SimulatedCameraSourceTest, RequestStopWakesAWaitingNext) {
  FlightController flight(config_.vehicle, start_, 10.0);
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kFast, 10.0, 7);
  ASSERT_NE(source.next(), nullptr);
  std::latch waiting(1);
  bool got_frame = true;
  double waited_s = 0.0;
  std::thread capture([&] {
    waiting.count_down();
    const auto t0 = Clock::now();
    got_frame = source.next() != nullptr;  // hovering: waits for a path
    waited_s = test::seconds_since(t0);
  });
  waiting.wait();
  source.request_stop();
  capture.join();
  EXPECT_FALSE(got_frame);
  EXPECT_LT(waited_s, 5.0);
  // Stopped for good, even with a path now.
  flight.extend(turn_on_spot(start_, 90.0));
  EXPECT_EQ(source.next(), nullptr);
}

TEST_F(SimulatedCameraSourceTest, RequestStopWakesARealTimeNextWaitingForItsPeriod) {
  // 1 Hz: the second frame is due a second after the first; a stop must not wait for it.
  FlightController flight(config_.vehicle, start_, 1.0);
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kRealTime, 1.0, 7);
  ASSERT_NE(source.next(), nullptr);
  std::latch waiting(1);
  bool got_frame = true;
  double waited_s = 0.0;
  std::thread capture([&] {
    waiting.count_down();
    const auto t0 = Clock::now();
    got_frame = source.next() != nullptr;
    waited_s = test::seconds_since(t0);
  });
  waiting.wait();
  source.request_stop();
  capture.join();
  EXPECT_FALSE(got_frame);
  EXPECT_LT(waited_s, 0.9);
}

TEST_F(SimulatedCameraSourceTest, RealTimePacingIsNeverEarlyAndRendersTheHover) {
  const double rate = 200.0;
  const std::int64_t period_ns = 5'000'000;
  FlightController flight(config_.vehicle, start_, rate);  // no path: hovering
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kRealTime, rate, 7);
  const std::int64_t before = profiling::steady_now_ns();
  std::vector<std::int64_t> released;
  for (int i = 0; i < 30; ++i) {
    std::unique_ptr<Frame> f = source.next();
    ASSERT_NE(f, nullptr);  // real time renders the hover instead of waiting for a path
    EXPECT_EQ(f->id, static_cast<std::uint64_t>(i));
    released.push_back(released_ns(*f));
  }
  // Frame i is due no earlier than i periods after the first call: a late frame only moves
  // the schedule later, so this is both "never early" and "no burst" (by any time t at most
  // (t - before) / period + 1 frames are out). Gaps between consecutive releases are not
  // checked: a release the scheduler woke late shortens the gap to the next, on-time one,
  // and that is correct pacing, not a burst.
  for (std::size_t i = 0; i < released.size(); ++i) {
    EXPECT_GE(released[i], before + static_cast<std::int64_t>(i) * period_ns) << i;
  }
  EXPECT_NEAR(flight.time(), 29.0 / rate, 1e-9);  // sim time is frames / rate
}

TEST_F(SimulatedCameraSourceTest, ALateConsumerGetsNoBurstAndIsCounted) {
  // 25 Hz: a 40 ms period is far longer than a 128x72 render or a scheduler hiccup, so the
  // only late frame is the one this test makes late.
  const double rate = 25.0;
  const std::int64_t period_ns = 40'000'000;
  FlightController flight(config_.vehicle, start_, rate);
  SimulatedCameraSource source(renderer_, flight, CapturePacing::kRealTime, rate, 7);
  for (int i = 0; i < 3; ++i) ASSERT_NE(source.next(), nullptr);
  const std::uint64_t late_before = source.late_frames();
  // Make the consumer late by three periods (a sleep to be late, not to synchronise).
  std::this_thread::sleep_for(std::chrono::nanoseconds(3 * period_ns));
  const std::int64_t asked = profiling::steady_now_ns();
  std::unique_ptr<Frame> a = source.next();
  std::unique_ptr<Frame> b = source.next();
  std::unique_ptr<Frame> c = source.next();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_NE(c, nullptr);
  // The late frame is counted (a further hiccup longer than a period would count again).
  EXPECT_GE(source.late_frames(), late_before + 1);
  // The late frame comes at once, not at the next slot of the old schedule...
  EXPECT_LT(released_ns(*a) - asked, period_ns);
  // ...and the schedule restarts when it was asked for: the old one would have released b
  // and c at once, to catch up with the missed periods.
  EXPECT_GE(released_ns(*b), asked + period_ns);
  EXPECT_GE(released_ns(*c), asked + 2 * period_ns);
  // Sim time still advances one period per frame, late or not.
  EXPECT_NEAR(c->stamp - a->stamp, 2.0 / rate, 1e-9);
}

}  // namespace
}  // namespace semex::pipeline
