#include "semex/sim/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

constexpr double kEps = 1e-9;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double deg(double d) { return d * std::numbers::pi / 180.0; }

double wrap(double a) {
  double r = std::remainder(a, 2.0 * std::numbers::pi);
  if (r <= -std::numbers::pi) r += 2.0 * std::numbers::pi;
  return r;
}

Waypoint wp(double x, double y, double z, double yaw_deg) {
  return Waypoint{Eigen::Vector3d(x, y, z), deg(yaw_deg)};
}

// One sample per step: the state after it.
struct Sample {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
  double yaw;
  std::size_t reached;
};

// Steps until done (plus `extra` hover steps), at most max_steps; the first sample is
// the state before any step.
std::vector<Sample> run(Vehicle& v, double dt, int max_steps = 100000, int extra = 0) {
  std::vector<Sample> s{{v.position(), v.velocity(), v.yaw(), v.waypoints_reached()}};
  for (int i = 0; i < max_steps && !v.done(); ++i) {
    v.step(dt);
    s.push_back({v.position(), v.velocity(), v.yaw(), v.waypoints_reached()});
  }
  for (int i = 0; i < extra; ++i) {
    v.step(dt);
    s.push_back({v.position(), v.velocity(), v.yaw(), v.waypoints_reached()});
  }
  return s;
}

std::vector<Waypoint> zigzag() {
  return {wp(3, 0, 1, 90), wp(3, 4, 1, -135), wp(0.5, 0.2, 2.5, 170), wp(0.5, 0.2, 2.5, -170),
          wp(-2, 1, 1, 0)};
}

// --- config -------------------------------------------------------------------------

TEST(VehicleConfig, DefaultsAreValidAndMatchTheBrief) {
  const VehicleConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_DOUBLE_EQ(c.v_max, 1.0);
  EXPECT_DOUBLE_EQ(c.a_max, 1.0);
  EXPECT_DOUBLE_EQ(c.yaw_rate_max(), std::numbers::pi / 4.0);  // 45 deg/s
  EXPECT_DOUBLE_EQ(c.position_tolerance, 0.05);
  EXPECT_DOUBLE_EQ(c.yaw_tolerance(), deg(2.0));
  EXPECT_EQ(c.body_half_extents, Eigen::Vector3d(0.3, 0.3, 0.15));
}

TEST(VehicleConfig, ValidateNamesTheBadField) {
  const auto field_of = [](auto mutate) -> std::string {
    VehicleConfig c;
    mutate(c);
    try {
      c.validate();
    } catch (const InvalidField& e) {
      return e.field();
    }
    return "";
  };
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.v_max = 0.0; }), "v_max");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.v_max = kInf; }), "v_max");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.a_max = -1.0; }), "a_max");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.a_max = kNaN; }), "a_max");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.yaw_rate_max_deg = 0.0; }), "yaw_rate_max_deg");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.v_max = 1e308; }), "v_max");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.a_max = 51.0; }), "a_max");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.yaw_rate_max_deg = 721.0; }), "yaw_rate_max_deg");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.position_tolerance = 11.0; }), "position_tolerance");
  EXPECT_EQ(field_of([](VehicleConfig& c) {
              c.v_max = 50.0;
              c.a_max = 50.0;
              c.yaw_rate_max_deg = 720.0;
              c.position_tolerance = 10.0;
            }),
            "");  // the bounds themselves are allowed
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.position_tolerance = kInf; }), "position_tolerance");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.position_tolerance = 0.0; }), "position_tolerance");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.yaw_tolerance_deg = 180.0; }), "yaw_tolerance_deg");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.yaw_tolerance_deg = 0.0; }), "yaw_tolerance_deg");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.body_half_extents.z() = 0.0; }), "body_half_extents");
  EXPECT_EQ(field_of([](VehicleConfig& c) { c.body_half_extents.x() = kNaN; }),
            "body_half_extents");
}

TEST(VehicleConfig, ReadsTheVehicleMap) {
  const auto doc = ConfigDocument::from_string(
      "vehicle:\n  v_max: 2.5\n  yaw_rate_max_deg: 90\n  body_half_extents: [0.5, 0.4, 0.2]\n",
      "test.yaml");
  const VehicleConfig c = VehicleConfig::from_config(doc.reader());
  EXPECT_DOUBLE_EQ(c.v_max, 2.5);
  EXPECT_DOUBLE_EQ(c.yaw_rate_max(), std::numbers::pi / 2.0);
  EXPECT_EQ(c.body_half_extents, Eigen::Vector3d(0.5, 0.4, 0.2));
  EXPECT_DOUBLE_EQ(c.a_max, 1.0);  // absent: default
}

TEST(VehicleConfig, FromConfigErrorsNameFileAndKeyPath) {
  const auto message = [](const std::string& yaml) -> std::string {
    try {
      (void)VehicleConfig::from_config(ConfigDocument::from_string(yaml, "test.yaml").reader());
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("vehicle:\n  v_max: -1\n").find("test.yaml: vehicle.v_max"), std::string::npos);
  EXPECT_NE(message("vehicle:\n  v_maximum: 1\n").find("vehicle.v_maximum"), std::string::npos);
  EXPECT_NE(message("vehicle:\n  body_half_extents: [1, 2]\n").find("vehicle.body_half_extents"),
            std::string::npos);
  EXPECT_NE(message("vehicle:\n  a_max: fast\n").find("vehicle.a_max"), std::string::npos);
}

TEST(VehicleConfig, ShippedFileHoldsTheDefaults) {
  const auto doc = ConfigDocument::load(std::string(SEMEX_SOURCE_DIR) + "/config/vehicle.yaml");
  const VehicleConfig c = VehicleConfig::from_config(doc.reader());
  const VehicleConfig d;
  EXPECT_DOUBLE_EQ(c.v_max, d.v_max);
  EXPECT_DOUBLE_EQ(c.a_max, d.a_max);
  EXPECT_DOUBLE_EQ(c.yaw_rate_max_deg, d.yaw_rate_max_deg);
  EXPECT_DOUBLE_EQ(c.position_tolerance, d.position_tolerance);
  EXPECT_DOUBLE_EQ(c.yaw_tolerance_deg, d.yaw_tolerance_deg);
  EXPECT_EQ(c.body_half_extents, d.body_half_extents);
}

TEST(Vehicle, ConstructorRejectsBadConfigAndStart) {
  VehicleConfig bad;
  bad.a_max = 0.0;
  EXPECT_THROW(Vehicle(bad, Waypoint{}), InvalidField);
  EXPECT_THROW(Vehicle(VehicleConfig{}, wp(0, kNaN, 0, 0)), Error);
  EXPECT_THROW(Vehicle(VehicleConfig{}, wp(0, 0, 0, kInf)), Error);
}

// --- braking profile ----------------------------------------------------------------

TEST(Vehicle, BrakingSpeedIsTheDiscreteStoppingSpeed) {
  // a = 1, dt = 0.1, u = 0.1: from 0.3 the steps fly 0.3, 0.2, 0.1 -> 0.06 m.
  EXPECT_NEAR(Vehicle::braking_speed(0.06, 1.0, 0.1), 0.3, 1e-12);
  // Within one step's reach (d <= a dt^2) the last step lands: d / dt.
  EXPECT_NEAR(Vehicle::braking_speed(0.005, 1.0, 0.1), 0.05, 1e-12);
  // Between two grid points it is linear: F(v) = dt (3 v - 0.3) for v in [0.2, 0.3].
  EXPECT_NEAR(Vehicle::braking_speed(0.045, 1.0, 0.1), 0.25, 1e-12);
  EXPECT_EQ(Vehicle::braking_speed(0.0, 1.0, 0.1), 0.0);
  EXPECT_EQ(Vehicle::braking_speed(-1.0, 1.0, 0.1), 0.0);
  // dt -> 0: the continuous sqrt(2 a d).
  EXPECT_NEAR(Vehicle::braking_speed(2.0, 1.5, 1e-6), std::sqrt(2.0 * 1.5 * 2.0), 1e-5);
}

// --- limits -------------------------------------------------------------------------

TEST(Vehicle, RespectsSpeedLimit) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path(zigzag());
  const double dt = 0.02;
  const auto s = run(v, dt, 100000, 5);
  ASSERT_TRUE(v.done());
  for (std::size_t k = 1; k < s.size(); ++k) {
    ASSERT_LE((s[k].position - s[k - 1].position).norm() / dt, 1.0 + kEps) << "step " << k;
    ASSERT_LE(s[k].velocity.norm(), 1.0 + kEps) << "step " << k;
  }
}

TEST(Vehicle, RespectsAccelerationLimit) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path(zigzag());
  const double dt = 0.02;
  const auto s = run(v, dt, 100000, 5);
  ASSERT_TRUE(v.done());
  for (std::size_t k = 1; k < s.size(); ++k) {
    ASSERT_LE((s[k].velocity - s[k - 1].velocity).norm() / dt, 1.0 + kEps) << "step " << k;
  }
  EXPECT_EQ(s.back().velocity, Eigen::Vector3d::Zero());  // stopped at the end
}

TEST(Vehicle, RespectsYawRateLimit) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path(zigzag());
  const double dt = 0.02;
  const auto s = run(v, dt);
  ASSERT_TRUE(v.done());
  for (std::size_t k = 1; k < s.size(); ++k) {
    ASSERT_LE(std::abs(wrap(s[k].yaw - s[k - 1].yaw)), deg(45.0) * dt + kEps) << "step " << k;
    ASSERT_GT(s[k].yaw, -std::numbers::pi);
    ASSERT_LE(s[k].yaw, std::numbers::pi);
  }
}

TEST(Vehicle, ReachesEveryWaypointInOrder) {
  Vehicle v(VehicleConfig{}, wp(0, 0, 1, 0));
  const auto path = zigzag();
  v.set_path(path);
  const auto s = run(v, 0.05);
  ASSERT_TRUE(v.done());
  EXPECT_EQ(v.waypoints_reached(), path.size());
  std::size_t reached = 0;
  for (const Sample& x : s) {
    ASSERT_LE(x.reached, reached + 1);  // one at a time, never skipping one
    if (x.reached == reached + 1) {
      const Waypoint& w = path[reached];
      EXPECT_LE((x.position - w.position).norm(), 1e-12) << "waypoint " << reached;
      EXPECT_LE(std::abs(wrap(x.yaw - w.yaw)), deg(2.0)) << "waypoint " << reached;
      reached = x.reached;
    }
  }
  EXPECT_EQ(reached, path.size());
}

TEST(Vehicle, StopsAtWaypointWithoutOvershoot) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(3, 0, 0, 0)});
  const auto s = run(v, 0.01, 100000, 20);
  ASSERT_TRUE(v.done());
  for (std::size_t k = 1; k < s.size(); ++k) {
    ASSERT_LE(s[k].position.x(), 3.0) << "step " << k;
    ASSERT_GE(s[k].position.x(), s[k - 1].position.x()) << "step " << k;  // never backs up
    ASSERT_EQ(s[k].position.y(), 0.0);
  }
  EXPECT_EQ(v.position(), Eigen::Vector3d(3, 0, 0));  // lands exactly, no creeping
  EXPECT_EQ(v.speed(), 0.0);
}

TEST(Vehicle, YawTakesShortestWay) {
  Vehicle v(VehicleConfig{}, wp(0, 0, 0, 170));
  v.set_path({wp(0, 0, 0, -170)});
  const double dt = 0.01;
  const auto s = run(v, dt);
  ASSERT_TRUE(v.done());
  double turned = 0.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    const double d = wrap(s[k].yaw - s[k - 1].yaw);
    ASSERT_GE(d, 0.0) << "step " << k;  // always turning positive, through 180
    turned += d;
    ASSERT_GE(std::abs(s[k].yaw), deg(170.0) - kEps);
  }
  EXPECT_NEAR(turned, deg(20.0), 1e-9);
  // 20 deg at 45 deg/s; the yaw lands exactly, so no extra step.
  EXPECT_NEAR(static_cast<double>(s.size() - 1) * dt, 20.0 / 45.0, dt);
  EXPECT_NEAR(v.yaw(), deg(-170.0), 1e-12);
}

TEST(Vehicle, TimeToTraverseMatchesTrapezoidalProfile) {
  // 10 m at v_max 1, a_max 1: 1 s up to speed (0.5 m), 9 s cruise, 1 s braking = 11 s.
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(10, 0, 0, 0)});
  const double dt = 0.01;
  const auto s = run(v, dt);
  ASSERT_TRUE(v.done());
  EXPECT_NEAR(static_cast<double>(s.size() - 1) * dt, 11.0, dt + 1e-9);
  EXPECT_NEAR(v.time(), 11.0, dt + 1e-9);
  EXPECT_NEAR(v.path_length(), 10.0, 1e-9);
}

TEST(Vehicle, ShortLegHasTriangularProfile) {
  // 0.25 m never reaches v_max: accelerate 0.5 s to 0.5 m/s, brake 0.5 s.
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(0, 0.25, 0, 0)});
  const double dt = 0.01;
  const auto s = run(v, dt);
  ASSERT_TRUE(v.done());
  double peak = 0.0;
  for (const Sample& x : s) peak = std::max(peak, x.velocity.norm());
  EXPECT_NEAR(peak, 0.5, dt + 1e-9);
  EXPECT_NEAR(static_cast<double>(s.size() - 1) * dt, 1.0, dt + 1e-9);
}

TEST(Vehicle, RandomPathsRespectAllLimits) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> xy(-5.0, 5.0);
  std::uniform_real_distribution<double> z(0.5, 3.0);
  std::uniform_real_distribution<double> yaw(-720.0, 720.0);  // unwrapped on purpose
  const std::vector<double> dts = {0.01, 0.05, 0.3, 2.5};     // 2.5 s: a_max dt > v_max
  VehicleConfig c;
  c.v_max = 1.7;
  c.a_max = 0.8;
  c.yaw_rate_max_deg = 60.0;
  for (int trial = 0; trial < 8; ++trial) {
    const double dt = dts[static_cast<std::size_t>(trial) % dts.size()];
    std::vector<Waypoint> path;
    for (int i = 0; i < 4; ++i) path.push_back(wp(xy(rng), xy(rng), z(rng), yaw(rng)));
    Vehicle v(c, wp(0, 0, 1, 0));
    v.set_path(path);
    const auto s = run(v, dt, 100000, 3);
    ASSERT_TRUE(v.done()) << "trial " << trial;
    for (std::size_t k = 1; k < s.size(); ++k) {
      ASSERT_LE((s[k].position - s[k - 1].position).norm() / dt, c.v_max + kEps);
      ASSERT_LE((s[k].velocity - s[k - 1].velocity).norm() / dt, c.a_max + kEps);
      ASSERT_LE(std::abs(wrap(s[k].yaw - s[k - 1].yaw)), deg(60.0) * dt + kEps);
    }
    EXPECT_LE((v.position() - path.back().position).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(Vehicle, NeverOvershootsWhenDtVaries) {
  // A jittery clock: no overshoot and no speeding, whatever the steps (the acceleration
  // limit is only promised at a constant dt).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(0.005, 0.2);
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(0, 0, 4, 0)});
  double previous = 0.0;
  for (int i = 0; i < 10000 && !v.done(); ++i) {
    const double dt = jitter(rng);
    v.step(dt);
    ASSERT_LE(v.position().z(), 4.0);
    ASSERT_GE(v.position().z(), previous);
    ASSERT_LE(v.speed(), 1.0 + kEps);
    previous = v.position().z();
  }
  EXPECT_TRUE(v.done());
  EXPECT_EQ(v.position(), Eigen::Vector3d(0, 0, 4));
}

TEST(Vehicle, SetPathMidFlightKeepsLimitsAndArrives) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(10, 0, 0, 0)});
  const double dt = 0.02;
  for (int i = 0; i < 150; ++i) v.step(dt);  // cruising at 1 m/s along +x
  ASSERT_NEAR(v.speed(), 1.0, 1e-9);
  const Eigen::Vector3d before = v.velocity();
  v.set_path({wp(1, 2, 0, 90)});  // behind and to the side
  EXPECT_EQ(v.waypoints_reached(), 0u);
  EXPECT_EQ(v.velocity(), before);       // velocity is kept, not reset
  const auto s = run(v, dt, 100000, 3);  // s[0] holds the cruise velocity
  ASSERT_TRUE(v.done());
  for (std::size_t k = 1; k < s.size(); ++k) {
    ASSERT_LE((s[k].velocity - s[k - 1].velocity).norm() / dt, 1.0 + kEps) << "step " << k;
    ASSERT_LE(s[k].velocity.norm(), 1.0 + kEps);
  }
  EXPECT_LE((v.position() - Eigen::Vector3d(1, 2, 0)).norm(), 0.05);
}

// --- robustness ---------------------------------------------------------------------

TEST(Vehicle, RejectsNonFiniteWaypoint) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(1, 0, 0, 0)});
  try {
    v.set_path({wp(1, 0, 0, 0), wp(2, 0, 0, 0), wp(kNaN, 0, 0, 0)});
    FAIL() << "expected semex::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(v.set_path({wp(0, 0, kInf, 0)}), Error);
  EXPECT_THROW(v.set_path({wp(0, 0, 0, kNaN)}), Error);
  ASSERT_EQ(v.path().size(), 1u);  // the old path is untouched
  EXPECT_EQ(v.path()[0].position, Eigen::Vector3d(1, 0, 0));
}

TEST(Vehicle, IgnoresNonPositiveAndNonFiniteDt) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(1, 0, 0, 45)});
  v.step(0.1);
  const Eigen::Vector3d p = v.position();
  const double yaw = v.yaw();
  for (double dt : {0.0, -0.1, kNaN, kInf, -kInf}) v.step(dt);
  EXPECT_EQ(v.position(), p);
  EXPECT_EQ(v.yaw(), yaw);
  EXPECT_DOUBLE_EQ(v.time(), 0.1);
}

TEST(Vehicle, EmptyPathIsDoneAndHovers) {
  Vehicle v(VehicleConfig{}, wp(1, 2, 3, 30));
  EXPECT_TRUE(v.done());
  for (int i = 0; i < 10; ++i) v.step(0.1);
  EXPECT_EQ(v.position(), Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(v.yaw(), deg(30.0), 1e-15);
  EXPECT_EQ(v.path_length(), 0.0);
}

TEST(Vehicle, PathLengthIsDistanceFlown) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(3, 0, 0, 0), wp(3, 4, 0, 0)});
  (void)run(v, 0.05, 100000, 5);
  ASSERT_TRUE(v.done());
  EXPECT_NEAR(v.path_length(), 7.0, 1e-9);
}

TEST(Vehicle, BodyFrameIsYawedAboutWorldZ) {
  const Vehicle v(VehicleConfig{}, wp(1, 2, 3, 90));
  const Eigen::Isometry3d T = v.T_W_B();
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ()));
  // A point 1 m ahead of the body lands 1 m along +y from the vehicle.
  EXPECT_TRUE((T * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 3, 3)));
}

// --- fly ----------------------------------------------------------------------------

TEST(Vehicle, FlyYieldsPosesAtCameraRateUntilDone) {
  Vehicle v(VehicleConfig{}, wp(0, 0, 1, 0));
  v.set_path({wp(2, 0, 1, 0), wp(2, 1, 1, 90)});
  const Flight f = v.fly(10.0, 60.0);
  ASSERT_TRUE(f.done);
  ASSERT_GE(f.poses.size(), 2u);
  EXPECT_EQ(f.poses.front().stamp, 0.0);
  EXPECT_TRUE(f.poses.front().T_W_B.translation().isApprox(Eigen::Vector3d(0, 0, 1)));
  for (std::size_t k = 1; k < f.poses.size(); ++k) {
    EXPECT_NEAR(f.poses[k].stamp, 0.1 * static_cast<double>(k), 1e-12);
  }
  EXPECT_TRUE(f.poses.back().T_W_B.isApprox(v.T_W_B()));
  EXPECT_LE((f.poses.back().T_W_B.translation() - Eigen::Vector3d(2, 1, 1)).norm(), 1e-9);
}

TEST(Vehicle, FlyMarksThePoseAndPathLengthAtWhichEachWaypointIsReached) {
  Vehicle v(VehicleConfig{}, wp(0, 0, 1, 0));
  // The second waypoint is a turn on the spot: reached later, at the same path length.
  v.set_path({wp(2, 0, 1, 0), wp(2, 0, 1, 90), wp(2, 3, 1, 90)});
  const Flight f = v.fly(10.0, 60.0);
  ASSERT_TRUE(f.done);
  ASSERT_EQ(f.reached.size(), 3u);
  const Eigen::Vector3d at[] = {{2, 0, 1}, {2, 0, 1}, {2, 3, 1}};
  const double length[] = {2.0, 2.0, 5.0};
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_LT(f.reached[i].pose, f.poses.size());
    EXPECT_LE((f.poses[f.reached[i].pose].T_W_B.translation() - at[i]).norm(), 1e-9) << i;
    EXPECT_NEAR(f.reached[i].path_length, length[i], 1e-9) << i;
    if (i > 0) EXPECT_GT(f.reached[i].pose, f.reached[i - 1].pose) << i;
  }
  EXPECT_EQ(f.reached.back().pose, f.poses.size() - 1);
}

TEST(Vehicle, FlyStopsAtTimeoutAndSaysNotDone) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  v.set_path({wp(10, 0, 0, 0)});
  const Flight first = v.fly(10.0, 5.0);
  EXPECT_FALSE(first.done);
  EXPECT_TRUE(first.reached.empty());
  EXPECT_FALSE(v.done());
  ASSERT_EQ(first.poses.size(), 51u);  // t = 0, 0.1, ..., 5.0
  EXPECT_NEAR(first.poses.back().stamp, 5.0, 1e-12);
  // Carrying on resumes from where it stopped, on the same clock.
  const Flight rest = v.fly(10.0, 60.0);
  EXPECT_TRUE(rest.done);
  ASSERT_EQ(rest.reached.size(), 1u);
  EXPECT_EQ(rest.reached[0].pose, rest.poses.size() - 1);
  EXPECT_NEAR(rest.poses.front().stamp, 5.0, 1e-12);
  EXPECT_NEAR(rest.poses.back().stamp, 11.0, 0.1 + 1e-9);
  // Zero timeout: just the current pose.
  const Flight none = v.fly(10.0, 0.0);
  EXPECT_EQ(none.poses.size(), 1u);
  EXPECT_TRUE(none.done);
}

TEST(Vehicle, FlyRejectsBadRateAndTimeout) {
  Vehicle v(VehicleConfig{}, Waypoint{});
  EXPECT_THROW((void)v.fly(0.0, 1.0), Error);
  EXPECT_THROW((void)v.fly(-10.0, 1.0), Error);
  EXPECT_THROW((void)v.fly(kNaN, 1.0), Error);
  EXPECT_THROW((void)v.fly(10.0, -1.0), Error);
  EXPECT_THROW((void)v.fly(10.0, kInf), Error);
}

}  // namespace
}  // namespace semex
