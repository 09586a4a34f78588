// FlightController: the flight-time estimate against hand-computed trapezoids and turns,
// extend() appending after what is left of the path, path_end(), wait_for_path() (at once with
// a path, false once ended, woken by extend / wake from another thread) and the trajectory.
// No sleeps: a waiter signals a latch before it waits, and a generous timeout only a lost
// notification would run into.

#include "pipeline/simulation/flight_controller.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <latch>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include "semex/core/errors.hpp"
#include "support/durations.hpp"

namespace semex::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
// Long enough that only a missed notification reaches it.
constexpr std::chrono::seconds kLongWait{10};

Waypoint at(double x, double y, double z = 1.0, double yaw = 0.0) {
  return {Eigen::Vector3d(x, y, z), yaw};
}

TEST(FlightControllerTest, FlightTimeOfALongLegIsTheTrapezoid) {
  const VehicleConfig c;  // v_max 1, a_max 1, 45 deg/s
  // 1 s to speed up, 9 s at 1 m/s, 1 s to brake: d / v + v / a.
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {at(10, 0)}), 11.0);
  VehicleConfig fast = c;
  fast.v_max = 2.0;
  fast.a_max = 0.5;
  // 4 s to reach 2 m/s (4 m), 2 m at 2 m/s, 4 s to brake: 12 / 2 + 2 / 0.5.
  EXPECT_DOUBLE_EQ(FlightController::flight_time(fast, at(0, 0), {at(0, 12)}), 10.0);
}

TEST(FlightControllerTest, FlightTimeOfAShortLegIsTheTriangle) {
  const VehicleConfig c;
  // 0.25 m never reaches 1 m/s: accelerate half way, brake the other half, 2 sqrt(d / a).
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {at(0.25, 0)}), 1.0);
  // At d = v^2 / a both formulas agree (2 s).
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {at(0, 0, 2.0)}), 2.0);
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {at(0, 0)}), 0.0);
}

TEST(FlightControllerTest, FlightTimeOfATurnIsTheYawRate) {
  const VehicleConfig c;
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {at(0, 0, 1.0, kPi / 2)}), 2.0);
  // The shortest way round: from 170 to -170 degrees is 20 degrees.
  EXPECT_NEAR(FlightController::flight_time(c, at(0, 0, 1.0, 170.0 * kPi / 180.0),
                                            {at(0, 0, 1.0, -170.0 * kPi / 180.0)}),
              20.0 / 45.0, 1e-12);
}

TEST(FlightControllerTest, FlightTimeTakesTheLongerOfMoveAndTurnAndSumsTheLegs) {
  const VehicleConfig c;
  // 0.25 m (1 s) while turning 90 degrees (2 s): the turn decides.
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {at(0.25, 0, 1.0, kPi / 2)}), 2.0);
  // 10 m (11 s) while turning 90 degrees (2 s): the move decides.
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {at(10, 0, 1.0, kPi / 2)}), 11.0);
  // Each leg from rest at the previous waypoint: 11 + 2 (turn) + 1.
  EXPECT_DOUBLE_EQ(
      FlightController::flight_time(
          c, at(0, 0), {at(10, 0), at(10, 0, 1.0, kPi / 2), at(10, 0.25, 1.0, kPi / 2)}),
      14.0);
  EXPECT_DOUBLE_EQ(FlightController::flight_time(c, at(0, 0), {}), 0.0);
}

TEST(FlightControllerTest, FlightTimeMatchesTheVehicleOnALongLeg) {
  const VehicleConfig c;
  const double rate = 100.0;
  FlightController flight(c, at(0, 0), rate);
  flight.extend({at(10, 0)});
  int steps = 0;
  while (!flight.path_end().hovering && steps < 5000) {
    (void)flight.step();
    ++steps;
  }
  ASSERT_TRUE(flight.path_end().hovering);
  // "Exact for the trapezoid": within a couple of steps of the discrete vehicle.
  EXPECT_NEAR(flight.time(), 11.0, 3.0 / rate);
}

TEST(FlightControllerTest, RejectsABadRate) {
  const VehicleConfig c;
  EXPECT_THROW(FlightController(c, at(0, 0), 0.0), Error);
  EXPECT_THROW(FlightController(c, at(0, 0), -10.0), Error);
  EXPECT_THROW(FlightController(c, at(0, 0), std::numeric_limits<double>::quiet_NaN()), Error);
  EXPECT_THROW(FlightController(c, at(0, 0), std::numeric_limits<double>::infinity()), Error);
}

TEST(FlightControllerTest, PathEndHoversAtRestAndReportsTheRemainingPath) {
  FlightController flight(VehicleConfig{}, at(1, 2, 3, 0.5), 10.0);
  PathEnd end = flight.path_end();
  EXPECT_TRUE(end.hovering);
  EXPECT_EQ(end.remaining_s, 0.0);
  EXPECT_EQ(end.pose.position, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(end.pose.yaw, 0.5);
  EXPECT_EQ(end.sim_time_s, 0.0);

  flight.extend({at(11, 2, 3, 0.5)});
  end = flight.path_end();
  EXPECT_FALSE(end.hovering);
  EXPECT_EQ(end.pose.position, Eigen::Vector3d(11, 2, 3));
  EXPECT_DOUBLE_EQ(end.remaining_s, 11.0);  // at rest, the whole trapezoid

  for (int i = 0; i < 20; ++i) (void)flight.step();
  end = flight.path_end();
  EXPECT_FALSE(end.hovering);
  EXPECT_NEAR(end.sim_time_s, 2.0, 1e-9);
  // The estimate is from rest at the vehicle's position: shorter than at the start.
  EXPECT_LT(end.remaining_s, 11.0);
  EXPECT_GT(end.remaining_s, 0.0);
}

TEST(FlightControllerTest, ExtendAppendsAfterTheRemainingPath) {
  FlightController flight(VehicleConfig{}, at(0, 0), 20.0);
  const Waypoint a = at(2, 0);
  const Waypoint b = at(2, 2);
  flight.extend({a});
  for (int i = 0; i < 10; ++i) (void)flight.step();  // half a second: on the way to a
  const Eigen::Vector3d mid = flight.trajectory().back().T_W_B.translation();
  ASSERT_GT(mid.x(), 0.0);
  ASSERT_LT(mid.x(), 2.0);

  flight.extend({b});
  const PathEnd end = flight.path_end();
  EXPECT_FALSE(end.hovering);
  EXPECT_EQ(end.pose.position, b.position);

  // It keeps flying to a first (x only, never back), then on to b (y only).
  double last_x = mid.x();
  bool reached_a = false;
  int steps = 0;
  for (; steps < 2000 && !flight.path_end().hovering; ++steps) {
    const Eigen::Vector3d p = flight.step().T_W_B.translation();
    if (!reached_a) {
      EXPECT_GE(p.x(), last_x - 1e-12) << "went back at step " << steps;
      EXPECT_NEAR(p.y(), 0.0, 1e-9) << "turned off towards b before reaching a";
      last_x = p.x();
      reached_a = (p - a.position).norm() <= 1e-9;
    } else {
      EXPECT_NEAR(p.x(), 2.0, 1e-9);
      EXPECT_GE(p.y(), -1e-12);
    }
  }
  EXPECT_TRUE(reached_a);
  ASSERT_TRUE(flight.path_end().hovering);
  EXPECT_NEAR((flight.trajectory().back().T_W_B.translation() - b.position).norm(), 0.0, 1e-9);
}

TEST(FlightControllerTest, ExtendWhileHoveringFliesFromWhereTheVehicleIs) {
  FlightController flight(VehicleConfig{}, at(0, 0), 20.0);
  flight.extend({at(1, 0)});
  while (!flight.path_end().hovering) (void)flight.step();
  flight.extend({at(1, 1)});
  const PathEnd end = flight.path_end();
  EXPECT_FALSE(end.hovering);
  EXPECT_EQ(end.pose.position, Eigen::Vector3d(1, 1, 1));
  EXPECT_DOUBLE_EQ(end.remaining_s, 2.0);  // 1 m from rest at (1, 0)
  while (!flight.path_end().hovering) {
    const Eigen::Vector3d p = flight.step().T_W_B.translation();
    EXPECT_NEAR(p.x(), 1.0, 1e-9);
  }
  EXPECT_NEAR(flight.path_length(), 2.0, 1e-9);
}

TEST(FlightControllerTest, ExtendWithABadWaypointThrowsAndChangesNothing) {
  FlightController flight(VehicleConfig{}, at(0, 0), 10.0);
  flight.extend({at(3, 0)});
  Waypoint bad = at(5, 0);
  bad.position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(flight.extend({at(4, 0), bad}), Error);
  EXPECT_EQ(flight.path_end().pose.position, Eigen::Vector3d(3, 0, 1));
}

TEST(FlightControllerTest, WaitForPathReturnsAtOnceWithAPath) {
  FlightController flight(VehicleConfig{}, at(0, 0), 10.0);
  flight.extend({at(1, 0)});
  const auto t0 = Clock::now();
  EXPECT_TRUE(flight.wait_for_path(kLongWait));
  EXPECT_LT(test::seconds_since(t0), 1.0);
}

TEST(FlightControllerTest, WaitForPathTimesOutWithoutAPath) {
  FlightController flight(VehicleConfig{}, at(0, 0), 10.0);
  EXPECT_FALSE(flight.wait_for_path(std::chrono::milliseconds(1)));
}

TEST(FlightControllerTest, WaitForPathIsFalseAfterEndEvenWithAPath) {
  FlightController flight(VehicleConfig{}, at(0, 0), 10.0);
  flight.extend({at(1, 0)});
  EXPECT_FALSE(flight.ended());
  flight.end();
  EXPECT_TRUE(flight.ended());
  const auto t0 = Clock::now();
  EXPECT_FALSE(flight.wait_for_path(kLongWait));
  EXPECT_LT(test::seconds_since(t0), 1.0);
}

TEST(FlightControllerTest, WaitForPathIsWokenByExtendFromAnotherThread) {
  FlightController flight(VehicleConfig{}, at(0, 0), 10.0);
  std::latch waiting(1);
  bool result = false;
  double waited_s = 0.0;
  std::thread waiter([&] {
    waiting.count_down();
    const auto t0 = Clock::now();
    result = flight.wait_for_path(kLongWait);
    waited_s = test::seconds_since(t0);
  });
  waiting.wait();
  flight.extend({at(1, 0)});
  waiter.join();
  EXPECT_TRUE(result);
  EXPECT_LT(waited_s, 5.0);  // woken, not timed out
}

TEST(FlightControllerTest, WaitForPathIsWokenByEndFromAnotherThread) {
  FlightController flight(VehicleConfig{}, at(0, 0), 10.0);
  std::latch waiting(1);
  bool result = true;
  double waited_s = 0.0;
  std::thread waiter([&] {
    waiting.count_down();
    const auto t0 = Clock::now();
    result = flight.wait_for_path(kLongWait);
    waited_s = test::seconds_since(t0);
  });
  waiting.wait();
  flight.end();
  waiter.join();
  EXPECT_FALSE(result);
  EXPECT_LT(waited_s, 5.0);
}

TEST(FlightControllerTest, WakeReleasesAWaiterOnceWithoutAPath) {
  FlightController flight(VehicleConfig{}, at(0, 0), 10.0);
  std::latch waiting(1);
  bool result = true;
  double waited_s = 0.0;
  std::thread waiter([&] {
    waiting.count_down();
    const auto t0 = Clock::now();
    result = flight.wait_for_path(kLongWait);
    waited_s = test::seconds_since(t0);
  });
  waiting.wait();
  flight.wake();
  waiter.join();
  EXPECT_FALSE(result);  // no path to fly: woken only
  EXPECT_LT(waited_s, 5.0);
  // The wake is used up: the next wait waits again (here until its short timeout).
  EXPECT_FALSE(flight.wait_for_path(std::chrono::milliseconds(1)));
  EXPECT_FALSE(flight.ended());
}

TEST(FlightControllerTest, TrajectoryRecordsEveryPoseAtTheFrameStamps) {
  const double rate = 10.0;
  FlightController flight(VehicleConfig{}, at(0, 0), rate);
  flight.extend({at(5, 0)});
  const StampedPose first = flight.current();
  EXPECT_EQ(first.stamp, 0.0);
  EXPECT_EQ(first.T_W_B.translation(), Eigen::Vector3d(0, 0, 1));
  for (int i = 0; i < 5; ++i) (void)flight.step();
  EXPECT_EQ(flight.trajectory_size(), 6u);
  const std::vector<StampedPose> all = flight.trajectory();
  ASSERT_EQ(all.size(), 6u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_NEAR(all[i].stamp, static_cast<double>(i) / rate, 1e-12) << i;
  }
  const std::vector<StampedPose> tail = flight.trajectory_since(4);
  ASSERT_EQ(tail.size(), 2u);
  EXPECT_EQ(tail[0].stamp, all[4].stamp);
  EXPECT_TRUE(tail[1].T_W_B.isApprox(all[5].T_W_B));
  EXPECT_EQ(flight.trajectory_since(0).size(), 6u);
  EXPECT_TRUE(flight.trajectory_since(6).empty());
  EXPECT_TRUE(flight.trajectory_since(100).empty());
  EXPECT_NEAR(flight.time(), 0.5, 1e-12);
}

}  // namespace
}  // namespace semex::pipeline
