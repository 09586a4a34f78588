#include "semex/projection/cloud_projector.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstddef>
#include <sstream>
#include <utility>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/core/size_text.hpp"
#include "semex/projection/voxel_downsample.hpp"

namespace semex {
namespace {

// The first bad class distribution found in a row; kNone when the row has none.
struct ProbabilityIssue {
  RejectReason reason = RejectReason::kNone;
  int u = 0;
  int v = 0;
  int class_id = 0;    // the offending class (negative / non-finite)
  float value = 0.0f;  // the offending probability, or the sum when not normalised
};

// What one image row contributes; rows are concatenated in order afterwards, so the cloud
// does not depend on how TBB schedules them.
struct RowOutput {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> ranges;
  std::vector<float> probs;
  std::vector<Eigen::Vector3f> free_ray_ends;
  ProjectionStats stats;
  ProbabilityIssue issue;
};

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

std::string frame_prefix(const Frame& frame) { return "frame " + std::to_string(frame.id) + ": "; }

ProjectionResult reject(const Frame& frame, RejectReason reason, const std::string& message) {
  ProjectionResult r;
  r.reason = reason;
  r.detail = frame_prefix(frame) + message;
  r.cloud.frame_id = frame.id;
  r.cloud.stamp = frame.stamp;
  return r;
}

std::string describe(const ProbabilityIssue& issue, double tolerance) {
  std::ostringstream s;
  s << "class probabilities at pixel (u=" << issue.u << ", v=" << issue.v << ") ";
  switch (issue.reason) {
    case RejectReason::kProbabilityNonFinite:
      s << "are not finite: class " << issue.class_id << " = " << issue.value;
      break;
    case RejectReason::kProbabilityNegative:
      s << "are negative: class " << issue.class_id << " = " << issue.value;
      break;
    default:
      s << "sum to " << issue.value << ", more than " << tolerance << " from 1";
      break;
  }
  return s.str();
}

}  // namespace

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kWrongDepthType:
      return "wrong_depth_type";
    case RejectReason::kWrongImageSize:
      return "wrong_image_size";
    case RejectReason::kWrongClassCount:
      return "wrong_class_count";
    case RejectReason::kWrongProbabilityType:
      return "wrong_probability_type";
    case RejectReason::kNonFinitePose:
      return "non_finite_pose";
    case RejectReason::kProbabilityNotNormalised:
      return "probability_not_normalised";
    case RejectReason::kProbabilityNegative:
      return "probability_negative";
    case RejectReason::kProbabilityNonFinite:
      return "probability_non_finite";
    case RejectReason::kNoValidDepth:
      return "no_valid_depth";
  }
  return "unknown";
}

CloudProjector::CloudProjector(ProjectionConfig config, PinholeCamera camera, int num_classes)
    : config_(config), camera_(camera), num_classes_(num_classes) {
  config_.validate();
  const auto finite = [](double x) { return std::isfinite(x); };
  if (camera_.width < 1 || camera_.height < 1 || !(camera_.fx > 0.0) || !(camera_.fy > 0.0) ||
      !finite(camera_.fx) || !finite(camera_.fy) || !finite(camera_.cx) || !finite(camera_.cy)) {
    throw Error(
        "CloudProjector: camera intrinsics must have a positive size and finite, positive "
        "focal lengths");
  }
  if (!finite(camera_.min_range) || camera_.min_range < 0.0 || !finite(camera_.max_range) ||
      !(camera_.max_range > camera_.min_range)) {
    throw Error(
        "CloudProjector: camera range limits must be finite with 0 <= min_range < "
        "max_range");
  }
  if (num_classes_ < 1) {
    throw Error("CloudProjector: num_classes must be >= 1, got " + std::to_string(num_classes_));
  }
}

ProjectionResult CloudProjector::check_inputs(const Frame& frame) const {
  const cv::Size expected(camera_.width, camera_.height);
  const std::string camera_size = size_text(expected);
  if (frame.depth.empty() || frame.depth.type() != CV_32FC1) {
    return reject(frame, RejectReason::kWrongDepthType,
                  frame.depth.empty() ? "depth image is empty"
                                      : "depth image is not CV_32FC1 (type " +
                                            std::to_string(frame.depth.type()) + ")");
  }
  if (frame.depth.size() != expected) {
    return reject(frame, RejectReason::kWrongImageSize,
                  "depth image is " + size_text(frame.depth.size()) + ", camera is " + camera_size);
  }
  if (static_cast<int>(frame.class_probs.size()) != num_classes_) {
    return reject(frame, RejectReason::kWrongClassCount,
                  std::to_string(frame.class_probs.size()) + " probability planes, expected " +
                      std::to_string(num_classes_));
  }
  for (std::size_t c = 0; c < frame.class_probs.size(); ++c) {
    const cv::Mat& plane = frame.class_probs[c];
    if (plane.type() != CV_32FC1) {
      return reject(frame, RejectReason::kWrongProbabilityType,
                    "probability plane " + std::to_string(c) + " is not CV_32FC1");
    }
    if (plane.size() != expected) {
      return reject(frame, RejectReason::kWrongImageSize,
                    "probability plane " + std::to_string(c) + " is " + size_text(plane.size()) +
                        ", camera is " + camera_size);
    }
  }
  if (!frame.T_W_C.matrix().allFinite()) {
    return reject(frame, RejectReason::kNonFinitePose, "T_W_C is not finite");
  }
  return {};
}

ProjectionResult CloudProjector::project(const Frame& frame) const {
  if (ProjectionResult bad = check_inputs(frame); !bad.ok()) return bad;

  const int stride = config_.pixel_stride;
  const int rows = (camera_.height + stride - 1) / stride;
  const auto k = static_cast<std::size_t>(num_classes_);
  const Eigen::Matrix3d R_W_C = frame.T_W_C.linear();
  const Eigen::Vector3d t_W_C = frame.T_W_C.translation();
  const double tolerance = config_.probability_tolerance;
  const double max_range = camera_.max_range;
  std::vector<RowOutput> out(static_cast<std::size_t>(rows));

  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
    std::vector<const float*> plane_rows(k);
    std::vector<float> p(k);
    for (int row = range.begin(); row != range.end(); ++row) {
      const int v = row * stride;
      RowOutput& o = out[static_cast<std::size_t>(row)];
      const float* depth_row = frame.depth.ptr<float>(v);
      for (std::size_t c = 0; c < k; ++c) plane_rows[c] = frame.class_probs[c].ptr<float>(v);

      const auto add_free_ray = [&](const Eigen::Vector3d& ray_C) {
        o.free_ray_ends.push_back((R_W_C * (ray_C.normalized() * max_range) + t_W_C).cast<float>());
      };

      for (int u = 0; u < camera_.width && o.issue.reason == RejectReason::kNone; u += stride) {
        ++o.stats.pixels;
        const float z = depth_row[u];
        const Eigen::Vector3d ray_C = camera_.ray(u, v);
        bool no_return = false;
        if (std::isnan(z)) {
          ++o.stats.nan;
          no_return = true;
        } else if (std::isinf(z)) {
          ++o.stats.inf;
          no_return = z > 0.0f;  // +inf: nothing came back (REP 117); -inf is garbage
        } else if (z == 0.0f) {
          ++o.stats.zero;
          no_return = true;
        } else if (z < 0.0f) {
          ++o.stats.negative;
        } else {
          const Eigen::Vector3d p_C = ray_C * static_cast<double>(z);
          const double r = p_C.norm();
          if (r < camera_.min_range) {
            ++o.stats.below_min_range;
          } else if (r > max_range) {
            ++o.stats.beyond_max_range;
            add_free_ray(ray_C);  // clears free space, no endpoint (docs/architecture.md, Fusion)
          } else {
            // Only pixels that become endpoints carry semantics, so only they are checked.
            double sum = 0.0;
            for (std::size_t c = 0; c < k && o.issue.reason == RejectReason::kNone; ++c) {
              p[c] = plane_rows[c][u];
              if (!std::isfinite(p[c])) {
                o.issue = {RejectReason::kProbabilityNonFinite, u, v, static_cast<int>(c), p[c]};
              } else if (p[c] < 0.0f) {
                o.issue = {RejectReason::kProbabilityNegative, u, v, static_cast<int>(c), p[c]};
              }
              sum += p[c];
            }
            if (o.issue.reason == RejectReason::kNone && std::abs(sum - 1.0) > tolerance) {
              o.issue = {RejectReason::kProbabilityNotNormalised, u, v, 0, static_cast<float>(sum)};
            }
            if (o.issue.reason != RejectReason::kNone) break;
            ++o.stats.valid;
            o.points.push_back((R_W_C * p_C + t_W_C).cast<float>());
            o.ranges.push_back(static_cast<float>(r));
            // Within tolerance, renormalise so the fusion multiplies true distributions.
            for (std::size_t c = 0; c < k; ++c) {
              o.probs.push_back(static_cast<float>(p[c] / sum));
            }
          }
        }
        if (no_return && config_.no_return_as_free) add_free_ray(ray_C);
      }
    }
  });

  for (const RowOutput& o : out) {
    if (o.issue.reason != RejectReason::kNone) {
      return reject(frame, o.issue.reason, describe(o.issue, tolerance));
    }
  }

  ProjectionStats totals;
  for (const RowOutput& o : out) {
    totals.pixels += o.stats.pixels;
    totals.valid += o.stats.valid;
    totals.nan += o.stats.nan;
    totals.inf += o.stats.inf;
    totals.zero += o.stats.zero;
    totals.negative += o.stats.negative;
    totals.below_min_range += o.stats.below_min_range;
    totals.beyond_max_range += o.stats.beyond_max_range;
  }
  // A return is any finite depth > 0, in range or not. A frame with none that holds
  // non-finite or negative values is a dropout; one of plain zeros is the simulator's "nothing
  // within range" (the sky, a turn towards open water) and clears free space.
  if (config_.reject_without_returns &&
      totals.valid + totals.below_min_range + totals.beyond_max_range == 0 &&
      totals.nan + totals.inf + totals.negative > 0) {
    return reject(frame, RejectReason::kNoValidDepth,
                  "no depth return in " + std::to_string(totals.pixels) + " pixels (" +
                      std::to_string(totals.nan) + " NaN, " + std::to_string(totals.zero) +
                      " zero, " + std::to_string(totals.inf) + " inf, " +
                      std::to_string(totals.negative) + " negative)");
  }

  ProjectionResult result;
  SemanticCloud& cloud = result.cloud;
  cloud.frame_id = frame.id;
  cloud.stamp = frame.stamp;
  cloud.origin_W = t_W_C.cast<float>();
  cloud.num_classes = num_classes_;
  std::size_t n = 0;
  std::size_t n_free = 0;
  for (const RowOutput& o : out) {
    n += o.points.size();
    n_free += o.free_ray_ends.size();
  }
  cloud.points.reserve(n);
  cloud.ranges.reserve(n);
  cloud.probs.reserve(n * k);
  cloud.free_ray_ends.reserve(n_free);
  ProjectionStats& s = cloud.stats;
  s = totals;
  for (const RowOutput& o : out) {
    append(cloud.points, o.points);
    append(cloud.ranges, o.ranges);
    append(cloud.probs, o.probs);
    append(cloud.free_ray_ends, o.free_ray_ends);
  }
  if (config_.downsample_voxel > 0.0) {
    s.downsampled = downsample_voxels(cloud, config_.downsample_voxel);
  }
  return result;
}

}  // namespace semex
