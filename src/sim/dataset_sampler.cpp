#include "semex/sim/dataset_sampler.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/renderer.hpp"
#include "semex/sim/scene_loader.hpp"

namespace semex {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Poses closer than this to a solid are redrawn: a camera touching a wall sees one colour.
constexpr double kClearance = 0.6;
constexpr int kMaxPoseDraws = 1000;

bool clear_of_solids(const Scene& scene, const Eigen::Vector3d& p) {
  static const std::array<Eigen::Vector3d, 7> kOffsets = {
      Eigen::Vector3d(0, 0, 0),           Eigen::Vector3d(kClearance, 0, 0),
      Eigen::Vector3d(-kClearance, 0, 0), Eigen::Vector3d(0, kClearance, 0),
      Eigen::Vector3d(0, -kClearance, 0), Eigen::Vector3d(0, 0, kClearance),
      Eigen::Vector3d(0, 0, -kClearance)};
  for (const auto& d : kOffsets) {
    if (scene.inside_solid((p + d).cast<float>())) return false;
  }
  return true;
}

// Moves the pose `from` along its line of sight to a random point of one of `targets` until it is
// close_view_distance_min..max from the surface hit there, looking straight at it. Nothing
// when that line first meets another class or the surface is already nearer than the
// minimum, or the pose would leave the allowed heights or pitches (the caller draws again).
std::optional<DatasetPose> close_view(const Scene& scene, const DomainRandomizationConfig& c,
                                      const std::vector<const SceneObject*>& targets,
                                      const DatasetPose& from, double z_lo, double z_hi,
                                      std::mt19937_64& rng) {
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const SceneObject& o =
      *targets[std::uniform_int_distribution<std::size_t>(0, targets.size() - 1)(rng)];
  const Eigen::Vector3d target(uniform(o.bounds.min.x(), o.bounds.max.x()),
                               uniform(o.bounds.min.y(), o.bounds.max.y()),
                               uniform(o.bounds.min.z(), o.bounds.max.z()));
  const double distance = uniform(c.close_view_distance_min, c.close_view_distance_max);
  const Eigen::Vector3d ray = target - from.position;
  const double length = ray.norm();
  if (length < 1e-6) return std::nullopt;
  const Eigen::Vector3d dir = ray / length;
  const auto hit = scene.geometry().bvh.raycast(from.position.cast<float>(), dir.cast<float>(),
                                                0.0f, static_cast<float>(length) + 50.0f);
  if (!hit || hit->t < c.close_view_distance_min ||
      scene.objects[scene.object_of_triangle(hit->triangle)].class_id != o.class_id) {
    return std::nullopt;
  }
  const Eigen::Vector3d surface = from.position + dir * hit->t;
  DatasetPose pose = from;
  if (hit->t > distance) pose.position = surface - dir * distance;
  if (pose.position.z() < z_lo || pose.position.z() > z_hi) return std::nullopt;
  const Eigen::Vector3d look = surface - pose.position;
  pose.yaw = std::atan2(look.y(), look.x());
  pose.pitch = std::atan2(-look.z(), look.head<2>().norm());  // positive = down
  if (c.camera_pose &&
      (pose.pitch < c.camera_pitch_min_deg * kDeg || pose.pitch > c.camera_pitch_max_deg * kDeg)) {
    return std::nullopt;
  }
  return pose;
}

DatasetPose sample_pose(const Scene& scene, const DomainRandomizationConfig& c,
                        const CameraConfig& camera, int look_at_class, std::mt19937_64& rng) {
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const Aabb& ws = scene.workspace;
  const double floor_z = ws.min.z();
  // Without the camera switch, poses keep the configured mount pitch and fly at mid height.
  const double h_lo = c.camera_pose ? c.camera_height_min : 0.5 * (ws.max.z() - ws.min.z());
  const double h_hi = c.camera_pose ? c.camera_height_max : h_lo;
  std::vector<const SceneObject*> targets;  // objects of the class looked at (none for -1)
  for (const auto& o : scene.objects) {
    if (o.class_id == look_at_class) targets.push_back(&o);
  }
  for (int attempt = 0; attempt < kMaxPoseDraws; ++attempt) {
    DatasetPose pose;
    pose.position = {uniform(ws.min.x() + kClearance, ws.max.x() - kClearance),
                     uniform(ws.min.y() + kClearance, ws.max.y() - kClearance),
                     floor_z + uniform(h_lo, h_hi)};
    pose.yaw = uniform(-M_PI, M_PI);
    const double look = uniform(0.0, 1.0);
    // Drawn only when asked for, so that renders without close views keep their poses.
    if (c.close_view_probability > 0.0f && !targets.empty() &&
        uniform(0.0, 1.0) < c.close_view_probability) {
      const auto close = close_view(scene, c, targets, pose, floor_z + h_lo, floor_z + h_hi, rng);
      if (close && clear_of_solids(scene, close->position)) return *close;
      continue;
    }
    if (!targets.empty() && look < c.look_at_probability) {
      const SceneObject& o =
          *targets[std::uniform_int_distribution<std::size_t>(0, targets.size() - 1)(rng)];
      const Eigen::Vector3d target(uniform(o.bounds.min.x(), o.bounds.max.x()),
                                   uniform(o.bounds.min.y(), o.bounds.max.y()), 0.0);
      pose.yaw = std::atan2(target.y() - pose.position.y(), target.x() - pose.position.x());
    }
    pose.pitch = c.camera_pose ? uniform(c.camera_pitch_min_deg, c.camera_pitch_max_deg) * kDeg
                               : camera.mount_rpy_deg.y() * kDeg;
    if (clear_of_solids(scene, pose.position)) return pose;
  }
  throw Error("dataset: no camera pose clear of solids found in " + std::to_string(kMaxPoseDraws) +
              " draws in scene '" + scene.name + "'");
}

}  // namespace

std::string_view to_string(DatasetSplit split) {
  switch (split) {
    case DatasetSplit::kTrain:
      return "train";
    case DatasetSplit::kVal:
      return "val";
    case DatasetSplit::kTest:
      return "test";
  }
  return "?";
}

DatasetSplit parse_dataset_split(std::string_view text) {
  if (text == "train") return DatasetSplit::kTrain;
  if (text == "val") return DatasetSplit::kVal;
  if (text == "test") return DatasetSplit::kTest;
  throw Error("unknown split '" + std::string(text) + "' (train, val, test)");
}

DatasetSampler::DatasetSampler(ConfigDocument scene_source, ClassSet classes, CameraConfig camera,
                               DomainRandomizationConfig randomization, bool randomize,
                               DatasetSplit split, std::uint64_t seed)
    : scene_source_(std::move(scene_source)),
      classes_(std::move(classes)),
      camera_(std::move(camera)),
      randomization_(randomization),
      randomize_(randomize),
      split_(split),
      seed_(seed) {
  const auto sky = classes_.find("sky");
  if (!sky) throw ConfigError("dataset: a class named 'sky' is needed for pixels that hit nothing");
  sky_class_ = *sky;
  if (randomize_ && randomization_.shared_appearance_probability > 0.0f) {
    const auto vessel = classes_.find(randomization_.look_at_class);
    const auto other = classes_.find(randomization_.shared_appearance_class);
    if (!vessel)
      throw ConfigError("domain_randomization.look_at_class: no class named '" +
                        randomization_.look_at_class +
                        "' (shared_appearance_probability paints it alike with another)");
    if (!other)
      throw ConfigError("domain_randomization.shared_appearance_class: no class named '" +
                        randomization_.shared_appearance_class + "'");
    vessel_class_ = *vessel;
    shared_class_ = *other;
  }
  if (!randomize_) fixed_scene_ = load_scene(scene_source_.reader(), classes_);
}

std::uint64_t DatasetSampler::sample_seed(int index) const {
  const auto split_id = static_cast<std::uint64_t>(split_) + 1;
  return splitmix64(splitmix64(seed_ * 0x100000001b3ULL + split_id) +
                    static_cast<std::uint64_t>(index));
}

DatasetSample DatasetSampler::render(int index) const {
  DatasetSample sample;
  sample.seed = sample_seed(index);
  Scene scene = fixed_scene_
                    ? *fixed_scene_
                    : randomize_appearance(load_scene(scene_source_.reader(), classes_,
                                                      scene_variation(randomization_, sample.seed)),
                                           randomization_, splitmix64(sample.seed ^ 1));
  if (!fixed_scene_ && randomization_.shared_appearance_probability > 0.0f)
    paint_alike(scene, vessel_class_, shared_class_, randomization_.shared_appearance_probability,
                splitmix64(sample.seed ^ 4));
  std::mt19937_64 rng(splitmix64(sample.seed ^ 2));
  const auto look_at = classes_.find(randomization_.look_at_class);
  sample.pose = sample_pose(scene, randomization_, camera_, look_at ? *look_at : -1, rng);
  CameraConfig camera = camera_;
  camera.mount_rpy_deg.y() = sample.pose.pitch / kDeg;
  const Renderer renderer(scene, camera, sky_class_);
  const Eigen::Isometry3d T_W_B = Eigen::Translation3d(sample.pose.position) *
                                  Eigen::AngleAxisd(sample.pose.yaw, Eigen::Vector3d::UnitZ());
  RenderedImages images = renderer.render_body(T_W_B, splitmix64(sample.seed ^ 3));
  sample.bgr = std::move(images.bgr);
  sample.labels = std::move(images.labels);
  return sample;
}

}  // namespace semex
