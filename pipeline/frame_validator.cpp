#include "pipeline/frame_validator.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <sstream>
#include <utility>

#include "semex/core/errors.hpp"
#include "semex/core/size_text.hpp"

namespace semex::pipeline {
namespace {

constexpr double kRigidTolerance = 1e-6;

std::string prefix(const Frame& frame) { return "frame " + std::to_string(frame.id) + ": "; }

FrameVerdict reject(const Frame& frame, std::string_view reason, const std::string& message) {
  return {std::string(reason), prefix(frame) + message};
}

std::string describe(const cv::Mat& m) {
  if (m.empty()) return "empty";
  return size_text(m.size()) + " " + cv::typeToString(m.type());
}

}  // namespace

void FrameValidatorConfig::validate() const {
  check_field(std::isfinite(max_speed_mps) && max_speed_mps > 0.0 && max_speed_mps <= 1e6,
              "max_speed_mps", "must be in (0, 1e6] m/s");
  check_field(
      std::isfinite(max_yaw_rate_deg_s) && max_yaw_rate_deg_s > 0.0 && max_yaw_rate_deg_s <= 1e6,
      "max_yaw_rate_deg_s", "must be in (0, 1e6] degrees/s");
  // One frame would take every jump at once, which is no check at all.
  check_field(relocalise_after_frames == 0 ||
                  (relocalise_after_frames >= 2 && relocalise_after_frames <= 100000),
              "relocalise_after_frames", "must be 0 (never) or in [2, 100000] frames");
}

FrameValidator::FrameValidator(FrameValidatorConfig config, PinholeCamera camera)
    : config_(config), camera_(camera) {
  config_.validate();
  if (camera_.width < 1 || camera_.height < 1) {
    throw Error("FrameValidator: the camera needs a positive size, got " +
                size_text(cv::Size(camera_.width, camera_.height)));
  }
}

FrameVerdict FrameValidator::check_pose(const Frame& frame) const {
  const Eigen::Matrix4d& m = frame.T_W_C.matrix();
  if (!m.allFinite()) return reject(frame, kRejectBadPose, "T_W_C is not finite");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double orthogonality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (orthogonality > kRigidTolerance || std::abs(det - 1.0) > kRigidTolerance) {
    std::ostringstream s;
    s << "T_W_C is not a rigid motion: max |R^T R - I| = " << orthogonality << ", det R = " << det
      << " (tolerance " << kRigidTolerance << ")";
    return reject(frame, kRejectBadPose, s.str());
  }
  const Eigen::RowVector4d last_row = m.row(3);
  if ((last_row - Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)).cwiseAbs().maxCoeff() > kRigidTolerance) {
    std::ostringstream s;
    s << "T_W_C's last row is (" << last_row(0) << ", " << last_row(1) << ", " << last_row(2)
      << ", " << last_row(3) << "), not (0, 0, 0, 1)";
    return reject(frame, kRejectBadPose, s.str());
  }
  return {};
}

FrameVerdict FrameValidator::check_images(const Frame& frame) const {
  const cv::Size expected(camera_.width, camera_.height);
  const std::string camera =
      "camera is " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height);
  if (frame.bgr.empty() || frame.bgr.type() != CV_8UC3 || frame.bgr.size() != expected) {
    return reject(frame, kRejectWrongSize,
                  "colour image is " + describe(frame.bgr) + ", expected CV_8UC3; " + camera);
  }
  if (frame.depth.empty() || frame.depth.type() != CV_32FC1 || frame.depth.size() != expected) {
    return reject(frame, kRejectWrongSize,
                  "depth image is " + describe(frame.depth) + ", expected CV_32FC1; " + camera);
  }
  if (!frame.labels.empty() && frame.labels.size() != expected) {
    return reject(frame, kRejectWrongSize, "labels are " + describe(frame.labels) + "; " + camera);
  }
  return {};
}

FrameVerdict FrameValidator::check_motion(const Frame& frame,
                                          const std::optional<Accepted>& reference) const {
  if (!std::isfinite(frame.stamp)) {
    std::ostringstream s;
    s << "stamp " << frame.stamp << " is not finite";
    return reject(frame, kRejectStaleStamp, s.str());
  }
  if (!reference) return {};
  const Accepted& last = *reference;
  const double dt = frame.stamp - last.stamp;
  if (!(dt > 0.0)) {
    std::ostringstream s;
    s.precision(9);
    s << "stamp " << frame.stamp << " s is not after " << last.stamp
      << " s of the last accepted frame " << last.id
      << (dt == 0.0 ? " (a duplicate)" : " (out of order)");
    return reject(frame, kRejectStaleStamp, s.str());
  }
  const double distance = (frame.T_W_C.translation() - last.T_W_C.translation()).norm();
  const double speed = distance / dt;
  if (speed > config_.max_speed_mps) {
    std::ostringstream s;
    s << "moved " << distance << " m in " << dt << " s since frame " << last.id << ": " << speed
      << " m/s, above max_speed_mps " << config_.max_speed_mps;
    return reject(frame, kRejectPoseJump, s.str());
  }
  const Eigen::AngleAxisd relative(last.T_W_C.linear().transpose() * frame.T_W_C.linear());
  const double angle_deg = std::abs(relative.angle()) * 180.0 / M_PI;
  const double rate = angle_deg / dt;
  if (rate > config_.max_yaw_rate_deg_s) {
    std::ostringstream s;
    s << "turned " << angle_deg << " degrees in " << dt << " s since frame " << last.id << ": "
      << rate << " degrees/s, above max_yaw_rate_deg_s " << config_.max_yaw_rate_deg_s;
    return reject(frame, kRejectPoseJump, s.str());
  }
  return {};
}

void FrameValidator::drop_candidate() {
  candidate_.reset();
  candidate_length_ = 0;
}

FrameVerdict FrameValidator::follow_candidate(const Frame& frame, FrameVerdict rejection) {
  // A stamp that is not finite can start nothing: no later stamp can be after it.
  if (!std::isfinite(frame.stamp) || config_.relocalise_after_frames == 0) return rejection;
  if (candidate_ && check_motion(frame, candidate_).ok()) {
    ++candidate_length_;
  } else {
    candidate_first_id_ = frame.id;
    candidate_length_ = 1;
  }
  candidate_ = Accepted{frame.id, frame.stamp, frame.T_W_C};
  if (candidate_length_ < config_.relocalise_after_frames) return rejection;

  // The rejection's detail without its "frame N: ", which the message already names.
  const std::string own = prefix(frame);
  std::string_view why = rejection.detail;
  if (why.starts_with(own)) why.remove_prefix(own.size());
  std::ostringstream s;
  s << "relocalised: frames " << candidate_first_id_ << " to " << frame.id << " ("
    << candidate_length_ << " in a row) agree with each other and not with frame " << last_->id
    << ", the last accepted (" << why << "); frame " << frame.id << " is the new reference";
  last_ = candidate_;
  drop_candidate();
  ++relocalisations_;
  FrameVerdict accepted;
  accepted.detail = s.str();
  accepted.relocalised = true;
  return accepted;
}

FrameVerdict FrameValidator::check(const Frame& frame) {
  if (FrameVerdict v = check_pose(frame); !v.ok()) return v;
  if (FrameVerdict v = check_images(frame); !v.ok()) return v;
  if (FrameVerdict v = check_motion(frame, last_); !v.ok()) return follow_candidate(frame, v);
  last_ = Accepted{frame.id, frame.stamp, frame.T_W_C};
  drop_candidate();
  return {};
}

}  // namespace semex::pipeline
