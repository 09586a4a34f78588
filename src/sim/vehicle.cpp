#include "semex/sim/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// (-pi, pi]; std::remainder is exact, so wrapping never drifts an angle.
double wrap_angle(double radians) {
  double r = std::remainder(radians, 2.0 * std::numbers::pi);
  if (r <= -std::numbers::pi) r += 2.0 * std::numbers::pi;
  return r;
}

bool is_finite(const Waypoint& w) { return w.position.allFinite() && std::isfinite(w.yaw); }

}  // namespace

void VehicleConfig::validate() const {
  // Upper bounds a multirotor can reach: past them a value is a typo, and 1e308 (accepted
  // before) flew poses that the pipeline's frame gate then rejects as jumps.
  check_field(is_positive_finite(v_max) && v_max <= 50.0, "v_max", "must be in (0, 50] m/s");
  check_field(is_positive_finite(a_max) && a_max <= 50.0, "a_max", "must be in (0, 50] m/s^2");
  check_field(is_positive_finite(yaw_rate_max_deg) && yaw_rate_max_deg <= 720.0, "yaw_rate_max_deg",
              "must be in (0, 720] degrees/s");
  check_field(is_positive_finite(position_tolerance) && position_tolerance <= 10.0,
              "position_tolerance", "must be in (0, 10] m");
  // At 180 degrees any yaw would count as reached.
  check_field(
      std::isfinite(yaw_tolerance_deg) && yaw_tolerance_deg > 0.0 && yaw_tolerance_deg < 180.0,
      "yaw_tolerance_deg", "must be in (0, 180) degrees");
  check_field(body_half_extents.allFinite() && body_half_extents.minCoeff() > 0.0,
              "body_half_extents", "must be three positive, finite half sizes (m)");
}

double VehicleConfig::yaw_rate_max() const { return yaw_rate_max_deg * kDegToRad; }

double VehicleConfig::yaw_tolerance() const { return yaw_tolerance_deg * kDegToRad; }

VehicleConfig VehicleConfig::from_config(const ConfigReader& root) {
  VehicleConfig c;
  ConfigReader r = root.child("vehicle");
  r.get("v_max", c.v_max)
      .get("a_max", c.a_max)
      .get("yaw_rate_max_deg", c.yaw_rate_max_deg)
      .get("position_tolerance", c.position_tolerance)
      .get("yaw_tolerance_deg", c.yaw_tolerance_deg)
      .get("body_half_extents", c.body_half_extents);
  r.finish();
  r.validate(c);
  return c;
}

Vehicle::Vehicle(VehicleConfig config, Waypoint start)
    : config_(std::move(config)), position_(start.position), yaw_(wrap_angle(start.yaw)) {
  config_.validate();
  if (!is_finite(start)) {
    throw Error("vehicle start pose: position and yaw must be finite");
  }
}

void Vehicle::set_path(std::vector<Waypoint> path) {
  // Check everything before replacing anything, so a bad path leaves the old one flying.
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!is_finite(path[i])) {
      throw Error("vehicle path: waypoint " + std::to_string(i) +
                  ": position and yaw must be finite");
    }
  }
  path_ = std::move(path);
  next_ = 0;
}

double Vehicle::braking_speed(double distance, double a_max, double dt) {
  if (!(distance > 0.0)) return 0.0;
  const double u = a_max * dt;  // speed change per step
  // Flying at v for this step and then at v - u, v - 2u, ... covers
  // F(v) = dt * sum_{k>=0} max(0, v - k u); F(n u) = u dt n(n+1)/2 and F is linear in
  // between, so find n with F(n u) <= distance < F((n+1) u) and solve the linear piece.
  const double c = distance / (u * dt);
  if (!std::isfinite(c)) return std::sqrt(2.0 * a_max * distance);  // dt -> 0 limit
  double n = std::floor((std::sqrt(1.0 + 8.0 * c) - 1.0) / 2.0);
  // One correction each way absorbs the rounding of the closed form.
  if ((n + 1.0) * (n + 2.0) / 2.0 <= c) {
    n += 1.0;
  } else if (n > 0.0 && n * (n + 1.0) / 2.0 > c) {
    n -= 1.0;
  }
  return (distance / dt + u * n * (n + 1.0) / 2.0) / (n + 1.0);
}

void Vehicle::translate(const Eigen::Vector3d& target, double dt) {
  const Eigen::Vector3d to_target = target - position_;
  const double distance = to_target.norm();
  const double dv_max = config_.a_max * dt;

  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  bool on_line = false;
  if (distance > 0.0) {
    direction = to_target / distance;
    const double wanted = std::min(config_.v_max, braking_speed(distance, config_.a_max, dt));
    // Fly along the line to the target: the speeds s >= 0 with |s d - v| <= dv_max form
    // [b - r, b + r], b = v.d, r = sqrt(dv_max^2 - |v - b d|^2). Picking s from it keeps
    // the acceleration limit and the straight line even when the previous leg ended
    // with a little velocity in another direction (a corner).
    const double b = velocity_.dot(direction);
    const double lateral2 = (velocity_ - b * direction).squaredNorm();
    const double r2 = dv_max * dv_max - lateral2;
    if (r2 >= 0.0 && b + std::sqrt(r2) >= 0.0) {
      const double r = std::sqrt(r2);
      // Below b - r would brake harder than a_max; at a constant dt the profile never
      // asks for that (see braking_speed), and the no-overshoot guard below still holds.
      const double s = std::clamp(wanted, std::max(0.0, b - r), b + r);
      velocity = s * direction;
      on_line = true;
    } else {
      velocity = wanted * direction;  // steered towards below
    }
  }
  if (!on_line) {
    // Too much velocity off the line (a set_path in mid-flight) or hovering: steer the
    // velocity vector towards the wanted one within the acceleration limit. The result
    // lies between two vectors no longer than v_max, so it is no longer either.
    Eigen::Vector3d dv = velocity - velocity_;
    const double dv_norm = dv.norm();
    if (dv_norm > dv_max) dv *= dv_max / dv_norm;
    velocity = velocity_ + dv;
  }
  Eigen::Vector3d step = velocity * dt;

  Eigen::Vector3d next = position_ + step;
  if (distance > 0.0) {
    // Never pass the target along the line to it. At a constant dt the profile lands on
    // it by itself and this only removes rounding; if dt changes while braking it can cut
    // the step short, and then not overshooting wins over the acceleration limit.
    const double along = step.dot(direction);
    if (along >= distance * (1.0 - 1e-12)) {
      const Eigen::Vector3d lateral = step - direction * along;
      if (lateral.norm() <= 1e-12 * std::max(1.0, distance)) {
        step = to_target;
        next = target;  // exactly, so a reached waypoint is where the vehicle is
      } else {
        step = to_target + lateral;
        next = position_ + step;
      }
    }
  }
  velocity_ = step / dt;
  path_length_ += step.norm();
  position_ = next;
}

bool Vehicle::rotate(double target_yaw, double dt) {
  const double error = wrap_angle(target_yaw - yaw_);  // shortest way round
  const double max_turn = config_.yaw_rate_max() * dt;
  if (std::abs(error) <= max_turn) {
    yaw_ = wrap_angle(target_yaw);
    return true;
  }
  yaw_ = wrap_angle(yaw_ + std::copysign(max_turn, error));
  return false;
}

void Vehicle::step(double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) return;
  time_ += dt;
  if (done()) {
    translate(position_, dt);  // hover: brake whatever velocity is left
    return;
  }
  const Waypoint& target = path_[next_];
  translate(target.position, dt);
  const bool yaw_landed = rotate(target.yaw, dt);
  // Reached = within the tolerances and settled: slow enough to stop within one step (so
  // the next leg starts from nearly rest within the acceleration limit) and no longer
  // turning at full rate. Both profiles end exactly on the waypoint, so on a normal leg it
  // is reached exactly; the tolerances bound states off a profile (after a mid-flight
  // set_path, or a start next to the waypoint) and keep the test from waiting on
  // rounding.
  const bool slow = speed() <= config_.a_max * dt * (1.0 + 1e-9);
  if (slow && yaw_landed && (position_ - target.position).norm() <= config_.position_tolerance &&
      std::abs(wrap_angle(target.yaw - yaw_)) <= config_.yaw_tolerance()) {
    ++next_;
  }
}

Flight Vehicle::fly(double rate_hz, double timeout_s) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw Error("vehicle fly: rate_hz must be positive and finite, got " + std::to_string(rate_hz));
  }
  if (!std::isfinite(timeout_s) || timeout_s < 0.0) {
    throw Error("vehicle fly: timeout_s must be >= 0 and finite, got " + std::to_string(timeout_s));
  }
  const double dt = 1.0 / rate_hz;
  // Steps whose stamp is within the timeout; the epsilon keeps 11 s at 10 Hz at 110 steps.
  const double max_steps = std::floor(timeout_s * rate_hz + 1e-9);
  const double t0 = time_;

  Flight flight;
  flight.poses.reserve(static_cast<std::size_t>(std::min(max_steps + 1.0, 4096.0)));
  flight.poses.push_back({t0, T_W_B()});
  for (std::uint64_t k = 1; !done() && static_cast<double>(k) <= max_steps; ++k) {
    const std::size_t reached_before = next_;
    step(dt);
    // Stamps from the step count, not a running sum, so they stay on the frame grid.
    time_ = t0 + static_cast<double>(k) * dt;
    flight.poses.push_back({time_, T_W_B()});
    if (next_ > reached_before) flight.reached.push_back({flight.poses.size() - 1, path_length_});
  }
  flight.done = done();
  return flight;
}

Eigen::Isometry3d Vehicle::T_W_B() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = position_;
  return T;
}

}  // namespace semex
