#pragma once
// The capture stage's check of incoming frames (docs/architecture.md, Stages and threads:
// bad frames are rejected with a reason and counted). Stateful: a frame is compared with the last
// frame it accepted, so a duplicate, an out-of-order frame or a pose that teleports is caught at
// the door, before segmentation spends time on it.
//
// What it checks, in this order (the first failure is the verdict):
//   bad_pose     T_W_C not finite, or not a rigid motion: the rotation block not orthonormal
//                with determinant +1 (tolerance 1e-6), or the last row not (0, 0, 0, 1)
//   wrong_size   colour image not CV_8UC3, depth not CV_32FC1, either not the camera's
//                width x height, or labels (when present) not of that size
//   stale_stamp  stamp not finite, or not later than the last accepted frame's (duplicates
//                and out-of-order frames)
//   pose_jump    against the last accepted frame: translation / dt above max_speed_mps, or
//                the rotation angle between the two camera orientations / dt above
//                max_yaw_rate_deg_s (the whole relative rotation: for this vehicle, which
//                neither rolls nor pitches, that is its yaw)
// What it leaves to the stages that own it: the content of depth (NaN / 0 / inf pixels are
// "no return", skipped by projection, which rejects a frame without any return), labels'
// type and ids (segmentation), class probabilities (projection).
//
// Only accepted frames update the state, so a single teleported or stale frame cannot move
// the reference. A real relocalisation (the state estimator corrects its drift in one step)
// or a source that restarts its clock would then have every later frame rejected against a
// reference the vehicle will never return to, and the mission would map nothing more. So
// the validator keeps a second, candidate track of the frames it rejected for stale_stamp
// or pose_jump: a rejected frame that passes the stamp and motion checks against the
// previous rejected one extends the track, any other starts it again, and an accepted
// frame clears it. When relocalise_after_frames frames in a row make up one track, its
// last frame is accepted as a relocalisation (FrameVerdict::relocalised, counted) and
// becomes the reference. A single outlier, or outliers scattered at random, never make a
// track; frames that fail bad_pose or wrong_size neither extend nor break one.
//
// One thread (the capture stage's) uses a validator.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "semex/core/frame.hpp"
#include "semex/core/pinhole_camera.hpp"

namespace semex::pipeline {

// The reasons, as frame accounting keys (stage "capture").
inline constexpr std::string_view kRejectBadPose = "bad_pose";
inline constexpr std::string_view kRejectWrongSize = "wrong_size";
inline constexpr std::string_view kRejectStaleStamp = "stale_stamp";
inline constexpr std::string_view kRejectPoseJump = "pose_jump";

struct FrameValidatorConfig {
  double max_speed_mps = 20.0;        // (0, 1e6]; the simulated vehicle flies at 1 m/s
  double max_yaw_rate_deg_s = 720.0;  // (0, 1e6]; the simulated vehicle turns at 45 deg/s
  // Consistent rejected frames in a row that are taken as a relocalisation: 0 (never: every
  // frame after a relocalisation is rejected) or [2, 100000].
  int relocalise_after_frames = 10;
  void validate() const;  // throws InvalidField naming the field
};

struct FrameVerdict {
  std::string reason;  // empty: accepted; else one of the kReject* names
  // Rejected: names the frame id and the values, e.g. "frame 12: ...". Accepted: empty, or
  // for a relocalisation what the frame was accepted against.
  std::string detail;
  bool relocalised = false;  // accepted as the end of a relocalisation track
  [[nodiscard]] bool ok() const { return reason.empty(); }
};

class FrameValidator {
 public:
  // Throws InvalidField for a bad config, semex::Error for a camera without a positive size.
  FrameValidator(FrameValidatorConfig config, PinholeCamera camera);

  // The verdict on `frame`; accepted frames become the reference for the next ones.
  [[nodiscard]] FrameVerdict check(const Frame& frame);

  [[nodiscard]] const FrameValidatorConfig& config() const { return config_; }
  [[nodiscard]] const PinholeCamera& camera() const { return camera_; }
  // Relocalisations accepted so far.
  [[nodiscard]] std::uint64_t relocalisations() const { return relocalisations_; }

 private:
  struct Accepted {
    std::uint64_t id = 0;
    double stamp = 0.0;
    Eigen::Isometry3d T_W_C = Eigen::Isometry3d::Identity();
  };

  [[nodiscard]] FrameVerdict check_pose(const Frame& frame) const;
  [[nodiscard]] FrameVerdict check_images(const Frame& frame) const;
  // Stamp and motion of `frame` against `reference` (none: only a finite stamp is needed).
  [[nodiscard]] FrameVerdict check_motion(const Frame& frame,
                                          const std::optional<Accepted>& reference) const;
  // A frame rejected for stale_stamp or pose_jump: extends or restarts the candidate track;
  // the relocalisation verdict when the track is long enough, else `rejection`.
  [[nodiscard]] FrameVerdict follow_candidate(const Frame& frame, FrameVerdict rejection);
  void drop_candidate();  // no track: after an accepted frame or a relocalisation

  FrameValidatorConfig config_;
  PinholeCamera camera_;
  std::optional<Accepted> last_;
  std::optional<Accepted> candidate_;  // the newest frame of the candidate track
  std::uint64_t candidate_first_id_ = 0;
  int candidate_length_ = 0;
  std::uint64_t relocalisations_ = 0;
};

}  // namespace semex::pipeline
