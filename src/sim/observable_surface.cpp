#include "semex/sim/observable_surface.hpp"

#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/triangle_box_grid.hpp"

namespace semex {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// --- The pose lattice ---------------------------------------------------------------------

struct Lattice {
  Eigen::Vector3d origin;
  Eigen::Vector3d step;  // per axis, <= pose_spacing (0 on a flat axis)
  std::array<int, 3> n{};
  std::vector<std::uint8_t> free;  // per point: the box fits there

  [[nodiscard]] std::size_t flat(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i;
  }
  [[nodiscard]] Eigen::Vector3d point(int i, int j, int k) const {
    return origin + Eigen::Vector3d(i * step.x(), j * step.y(), k * step.z());
  }
};

Lattice make_lattice(const Scene& scene, const ObservabilityParams& p) {
  Lattice l;
  l.origin = p.bounds_min;
  for (int k = 0; k < 3; ++k) {
    const double extent = p.bounds_max[k] - p.bounds_min[k];
    l.n[k] = 1 + static_cast<int>(std::ceil(extent / p.pose_spacing - 1e-9));
    l.step[k] = l.n[k] > 1 ? extent / (l.n[k] - 1) : 0.0;
  }
  const Eigen::Vector3f half(static_cast<float>(p.box_half_horizontal),
                             static_cast<float>(p.box_half_horizontal),
                             static_cast<float>(p.box_half_vertical));
  Aabb region;
  region.min = p.bounds_min.cast<float>() - half - Eigen::Vector3f::Constant(0.01f);
  region.max = p.bounds_max.cast<float>() + half + Eigen::Vector3f::Constant(0.01f);
  const TriangleBoxGrid grid(scene.geometry(), region, 1.0f);
  l.free.assign(static_cast<std::size_t>(l.n[0]) * l.n[1] * l.n[2], 0);
  tbb::parallel_for(0, l.n[2], [&](int k) {
    for (int j = 0; j < l.n[1]; ++j) {
      for (int i = 0; i < l.n[0]; ++i) {
        const Eigen::Vector3f b = l.point(i, j, k).cast<float>();
        l.free[l.flat(i, j, k)] = !grid.box_hits(b, half) && !scene.inside_solid(b);
      }
    }
  });
  return l;
}

struct Offset {
  int di, dj, dk;
  double dist;
};

// Lattice offsets within `radius` of a point, nearest first (ties in index order, so the
// order is fixed).
std::vector<Offset> offsets_within(const Lattice& l, double radius) {
  std::array<int, 3> reach{};
  for (int k = 0; k < 3; ++k) {
    reach[k] = l.step[k] > 0.0 ? static_cast<int>(std::ceil(radius / l.step[k])) : 0;
  }
  std::vector<Offset> out;
  for (int dk = -reach[2]; dk <= reach[2]; ++dk) {
    for (int dj = -reach[1]; dj <= reach[1]; ++dj) {
      for (int di = -reach[0]; di <= reach[0]; ++di) {
        const double d = Eigen::Vector3d(di * l.step.x(), dj * l.step.y(), dk * l.step.z()).norm();
        if (d <= radius) out.push_back({di, dj, dk, d});
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const Offset& a, const Offset& b) {
    if (a.dist != b.dist) return a.dist < b.dist;
    if (a.dk != b.dk) return a.dk < b.dk;
    if (a.dj != b.dj) return a.dj < b.dj;
    return a.di < b.di;
  });
  return out;
}

// --- One sample's visibility --------------------------------------------------------------

class Searcher {
 public:
  Searcher(const Scene& scene, const ObservabilityParams& p, const Lattice& lattice)
      : scene_(scene), p_(p), l_(lattice) {
    R_BC_ = p.T_B_C.linear();
    t_B_ = p.T_B_C.translation();
    mount_reach_ = t_B_.norm();
    const Eigen::Vector3d axis = R_BC_.col(2);  // optical axis in the body frame
    axis_heading_ = std::atan2(axis.y(), axis.x());
    const double half_vfov = std::atan(0.5 * p.camera.height / p.camera.fy);
    const double axis_elevation = std::asin(std::clamp(axis.z(), -1.0, 1.0));
    const bool rolled = std::fabs(R_BC_.col(0).z()) > 1e-9;
    if (rolled || std::fabs(axis_elevation) > half_vfov) {
      const double half_hfov = std::atan(0.5 * p.camera.width / p.camera.fx);
      extra_yaws_ = {0.9 * half_hfov, -0.9 * half_hfov};
    }
    sin_incidence_ = std::sin(p.min_incidence_deg * kDegToRad);
    offsets_ = offsets_within(l_, p.max_range + mount_reach_ + 0.5 * l_.step.norm());
  }

  [[nodiscard]] bool sees(const Eigen::Vector3d& x, const Eigen::Vector3d& n) const {
    const double reach = p_.max_range + mount_reach_;
    // The lattice points within reach of x lie in this index box.
    std::array<int, 3> base{}, lo{}, hi{};
    std::size_t box_points = 1;
    for (int k = 0; k < 3; ++k) {
      if (l_.step[k] > 0.0) {
        const double u = (x[k] - l_.origin[k]) / l_.step[k];
        base[k] = static_cast<int>(std::lround(u));
        lo[k] = std::max(0, static_cast<int>(std::ceil(u - reach / l_.step[k])));
        hi[k] = std::min(l_.n[k] - 1, static_cast<int>(std::floor(u + reach / l_.step[k])));
      } else if (std::fabs(x[k] - l_.origin[k]) > reach) {
        return false;
      }
      if (lo[k] > hi[k]) return false;
      box_points *= static_cast<std::size_t>(hi[k] - lo[k] + 1);
    }
    const auto candidate = [&](int i, int j, int k) {
      if (!l_.free[l_.flat(i, j, k)]) return false;
      const Eigen::Vector3d b = l_.point(i, j, k);
      const Eigen::Vector3d d = x - b;
      // The camera is within mount_reach_ of b: cheap rejections before the yaw is chosen.
      if (d.squaredNorm() > reach * reach || -d.dot(n) < -mount_reach_) return false;
      return sees_from(b, x, n);
    };
    if (box_points * 4 < offsets_.size()) {
      // Few lattice points in reach (near a corner of a small lattice): visit them all.
      for (int k = lo[2]; k <= hi[2]; ++k) {
        for (int j = lo[1]; j <= hi[1]; ++j) {
          for (int i = lo[0]; i <= hi[0]; ++i) {
            if (candidate(i, j, k)) return true;
          }
        }
      }
      return false;
    }
    for (const Offset& o : offsets_) {
      const int i = base[0] + o.di, j = base[1] + o.dj, k = base[2] + o.dk;
      if (i < lo[0] || j < lo[1] || k < lo[2] || i > hi[0] || j > hi[1] || k > hi[2]) continue;
      if (candidate(i, j, k)) return true;
    }
    return false;
  }

 private:
  [[nodiscard]] bool sees_from(const Eigen::Vector3d& b, const Eigen::Vector3d& x,
                               const Eigen::Vector3d& n) const {
    // The yaw that puts x on the image's middle column: the optical axis's heading points at
    // x from the camera, whose position itself turns with the yaw (two fixed-point steps
    // settle it for a mount offset small against the distance).
    double yaw = std::atan2(x.y() - b.y(), x.x() - b.x()) - axis_heading_;
    for (int it = 0; it < 2; ++it) {
      const Eigen::Vector3d c = b + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * t_B_;
      if (std::hypot(x.x() - c.x(), x.y() - c.y()) < 1e-6) break;
      yaw = std::atan2(x.y() - c.y(), x.x() - c.x()) - axis_heading_;
    }
    if (sees_at_yaw(b, yaw, x, n)) return true;
    for (double dy : extra_yaws_) {
      if (sees_at_yaw(b, yaw + dy, x, n)) return true;
    }
    return false;
  }

  [[nodiscard]] bool sees_at_yaw(const Eigen::Vector3d& b, double yaw, const Eigen::Vector3d& x,
                                 const Eigen::Vector3d& n) const {
    const Eigen::Matrix3d R_WB =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d c = b + R_WB * t_B_;
    const Eigen::Vector3d to_cam = c - x;
    const double range = to_cam.norm();
    if (range < p_.camera.min_range || range > p_.max_range || range <= 0.0) return false;
    if (to_cam.dot(n) < sin_incidence_ * range) return false;
    const Eigen::Vector3d p_C = (R_WB * R_BC_).transpose() * (x - c);
    if (!(p_C.z() > 0.0)) return false;
    const Eigen::Vector2d uv = p_.camera.project(p_C);
    if (uv.x() < -0.5 || uv.x() > p_.camera.width - 0.5 || uv.y() < -0.5 ||
        uv.y() > p_.camera.height - 0.5) {
      return false;
    }
    // Line of sight: nothing between the camera and the sample (which lies 2 mm in front of
    // its face, so its own face is not in the way).
    const Eigen::Vector3f origin = c.cast<float>();
    const Eigen::Vector3f dir = (x - c).cast<float>();
    const float t_max = 1.0f - static_cast<float>(1e-4 / range);
    return !scene_.geometry().bvh.raycast(origin, dir, 1e-6f, t_max).has_value();
  }

  const Scene& scene_;
  const ObservabilityParams& p_;
  const Lattice& l_;
  Eigen::Matrix3d R_BC_;
  Eigen::Vector3d t_B_;
  double mount_reach_ = 0.0;
  double axis_heading_ = 0.0;
  double sin_incidence_ = 0.0;
  std::vector<double> extra_yaws_;
  std::vector<Offset> offsets_;
};

// The samples of one voxel to try, in order: per face normal, the one nearest the group's
// centre, then each time the one farthest from those already taken.
std::vector<const SurfaceSample*> samples_to_try(const SurfaceSample* first,
                                                 const SurfaceSample* last, int per_face) {
  struct Group {
    Eigen::Vector3f normal;
    std::vector<const SurfaceSample*> members;
  };
  std::vector<Group> groups;
  for (const SurfaceSample* s = first; s != last; ++s) {
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const Group& gr) { return gr.normal.dot(s->normal) > 0.99f; });
    if (g == groups.end()) {
      groups.push_back({s->normal, {}});
      g = std::prev(groups.end());
    }
    g->members.push_back(s);
  }
  std::vector<const SurfaceSample*> out;
  for (const Group& g : groups) {
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (const SurfaceSample* s : g.members) mean += s->point;
    mean /= static_cast<float>(g.members.size());
    const auto take = static_cast<std::size_t>(per_face);
    std::vector<const SurfaceSample*> chosen;
    std::vector<float> nearest(g.members.size(), std::numeric_limits<float>::max());
    std::size_t next = 0;
    float best = std::numeric_limits<float>::max();
    for (std::size_t i = 0; i < g.members.size(); ++i) {
      const float d = (g.members[i]->point - mean).squaredNorm();
      if (d < best) {
        best = d;
        next = i;
      }
    }
    while (chosen.size() < std::min(take, g.members.size())) {
      chosen.push_back(g.members[next]);
      float far = -1.0f;
      for (std::size_t i = 0; i < g.members.size(); ++i) {
        nearest[i] =
            std::min(nearest[i], (g.members[i]->point - g.members[next]->point).squaredNorm());
      }
      std::size_t pick = next;
      for (std::size_t i = 0; i < g.members.size(); ++i) {
        if (nearest[i] > far) {
          far = nearest[i];
          pick = i;
        }
      }
      if (far <= 0.0f) break;  // every remaining sample coincides with a chosen one
      next = pick;
    }
    out.insert(out.end(), chosen.begin(), chosen.end());
  }
  return out;
}

// --- Hashing ------------------------------------------------------------------------------

constexpr std::uint32_t kFormatVersion = 1;
constexpr char kMagic[8] = {'S', 'E', 'M', 'E', 'X', 'O', 'B', 'S'};

class Fnv1a {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 1099511628211ull;
    }
  }
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  void vec(const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) value(v[k]);
  }
  [[nodiscard]] std::uint64_t get() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

std::uint64_t hash_surface(const GroundTruthSurface& gt) {
  Fnv1a h;
  h.value(gt.resolution);
  for (const SurfaceVoxel& v : gt.voxels) {
    h.value(v.index.x());
    h.value(v.index.y());
    h.value(v.index.z());
    h.value(v.class_id);
  }
  return h.get();
}

std::uint64_t hash_flags(const std::vector<std::uint8_t>& flags) {
  Fnv1a h;
  h.bytes(flags.data(), flags.size());
  return h.get();
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
bool take(const std::string& in, std::size_t& at, T& v) {
  if (in.size() - at < sizeof v) return false;
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return true;
}

// Reads a cache file; on any mismatch returns false with the reason.
bool read_cache(const std::filesystem::path& file, std::uint64_t key, const GroundTruthSurface& gt,
                std::vector<std::uint8_t>& flags, std::string& why) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    why = "cannot be read";
    return false;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t at = 0;
  char magic[8];
  std::uint32_t version = 0;
  std::uint64_t file_key = 0, count = 0, surface_hash = 0, checksum = 0;
  if (!take(bytes, at, magic) || std::memcmp(magic, kMagic, sizeof magic) != 0) {
    why = "is not an observability cache file";
    return false;
  }
  if (!take(bytes, at, version) || version != kFormatVersion) {
    why =
        "has format version " + std::to_string(version) + ", not " + std::to_string(kFormatVersion);
    return false;
  }
  if (!take(bytes, at, file_key) || !take(bytes, at, count) || !take(bytes, at, surface_hash)) {
    why = "is truncated (header)";
    return false;
  }
  if (file_key != key) {
    why = "holds another scene's or configuration's result (key mismatch)";
    return false;
  }
  if (count != gt.voxels.size() || surface_hash != hash_surface(gt)) {
    why = "holds " + std::to_string(count) + " voxels of another ground truth, not the " +
          std::to_string(gt.voxels.size()) + " computed";
    return false;
  }
  if (bytes.size() != at + count + sizeof checksum) {
    why = "has " + std::to_string(bytes.size()) + " bytes, not the " +
          std::to_string(at + count + sizeof checksum) + " its header announces";
    return false;
  }
  flags.assign(bytes.begin() + static_cast<std::ptrdiff_t>(at),
               bytes.begin() + static_cast<std::ptrdiff_t>(at + count));
  at += count;
  (void)take(bytes, at, checksum);
  if (checksum != hash_flags(flags) ||
      std::any_of(flags.begin(), flags.end(), [](std::uint8_t f) { return f > 1; })) {
    why = "fails its checksum";
    return false;
  }
  return true;
}

std::string cache_bytes(std::uint64_t key, const GroundTruthSurface& gt,
                        const std::vector<std::uint8_t>& flags) {
  std::string out;
  out.append(kMagic, sizeof kMagic);
  put(out, kFormatVersion);
  put(out, key);
  put(out, static_cast<std::uint64_t>(flags.size()));
  put(out, hash_surface(gt));
  out.append(reinterpret_cast<const char*>(flags.data()), flags.size());
  put(out, hash_flags(flags));
  return out;
}

}  // namespace

void validate_observability_search(double min_incidence_deg, double pose_spacing,
                                   int samples_per_face) {
  check_field(
      std::isfinite(min_incidence_deg) && min_incidence_deg >= 0.0 && min_incidence_deg < 90.0,
      "min_incidence_deg", "must be in [0, 90) degrees");
  check_field(std::isfinite(pose_spacing) && pose_spacing >= 0.05 && pose_spacing <= 10.0,
              "pose_spacing", "must be in [0.05, 10] m");
  check_field(samples_per_face >= 1 && samples_per_face <= 1000, "samples_per_face",
              "must be in [1, 1000]");
}

void ObservabilityParams::validate() const {
  check_field(bounds_min.allFinite() && bounds_max.allFinite() &&
                  (bounds_min.array() <= bounds_max.array()).all(),
              "bounds", "must be finite with min <= max on every axis");
  check_field(std::isfinite(box_half_horizontal) && box_half_horizontal >= 0.0 &&
                  std::isfinite(box_half_vertical) && box_half_vertical >= 0.0,
              "body_half_extents", "must be finite and >= 0");
  check_field(camera.width > 0 && camera.height > 0 && camera.fx > 0.0 && camera.fy > 0.0, "camera",
              "needs a positive image size and focal length");
  check_field(std::isfinite(max_range) && max_range > 0.0, "max_range", "must be finite and > 0 m");
  validate_observability_search(min_incidence_deg, pose_spacing, samples_per_face);
}

GroundTruthSurface ObservableSurface::observable_surface() const {
  GroundTruthSurface out;
  out.resolution = surface.resolution;
  for (std::size_t i = 0; i < surface.voxels.size(); ++i) {
    if (observable[i] != 0) out.voxels.push_back(surface.voxels[i]);
  }
  return out;
}

std::vector<std::size_t> ObservableSurface::observable_per_class(int num_classes) const {
  std::vector<std::size_t> counts(static_cast<std::size_t>(std::max(num_classes, 0)), 0);
  for (std::size_t i = 0; i < surface.voxels.size(); ++i) {
    const int c = surface.voxels[i].class_id;
    if (observable[i] != 0 && c >= 0 && c < num_classes) ++counts[static_cast<std::size_t>(c)];
  }
  return counts;
}

std::size_t ObservableSurface::observable_count() const {
  return static_cast<std::size_t>(std::count(observable.begin(), observable.end(), 1));
}

std::vector<std::uint8_t> compute_observable_voxels(const Scene& scene,
                                                    const GroundTruthSurface& gt,
                                                    const ObservabilityParams& p) {
  p.validate();
  const std::vector<SurfaceSample> samples = compute_surface_samples(scene, gt.resolution);
  // Each voxel's run of samples (both lists are sorted by index).
  std::vector<std::size_t> begin(gt.voxels.size() + 1, samples.size());
  {
    std::size_t s = 0;
    for (std::size_t v = 0; v < gt.voxels.size(); ++v) {
      while (s < samples.size() && samples[s].index != gt.voxels[v].index) ++s;
      begin[v] = s;
      while (s < samples.size() && samples[s].index == gt.voxels[v].index) ++s;
      begin[v + 1] = s;
    }
  }
  const Lattice lattice = make_lattice(scene, p);
  const Searcher searcher(scene, p, lattice);
  std::vector<std::uint8_t> flags(gt.voxels.size(), 0);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, gt.voxels.size(), 64),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t v = r.begin(); v < r.end(); ++v) {
          const SurfaceSample* first = samples.data() + begin[v];
          const SurfaceSample* last = samples.data() + begin[v + 1];
          for (const SurfaceSample* s : samples_to_try(first, last, p.samples_per_face)) {
            if (searcher.sees(s->point.cast<double>(), s->normal.cast<double>())) {
              flags[v] = 1;
              break;
            }
          }
        }
      });
  return flags;
}

ObservableSurface compute_observable_surface(const Scene& scene, double resolution,
                                             const ObservabilityParams& p) {
  ObservableSurface out;
  out.surface = compute_surface_voxels(scene, resolution);
  out.observable = compute_observable_voxels(scene, out.surface, p);
  return out;
}

std::uint64_t observability_key(const Scene& scene, double resolution,
                                const ObservabilityParams& p) {
  Fnv1a h;
  h.value(kFormatVersion);
  h.value(resolution);
  const SceneGeometry& g = scene.geometry();
  for (const Eigen::Vector3f& v : g.vertices) h.bytes(v.data(), sizeof(float) * 3);
  for (const Eigen::Vector3i& t : g.triangles) h.bytes(t.data(), sizeof(int) * 3);
  for (int o : g.triangle_object) h.value(o);
  // What the inside tests read: each object's class, solidity and analytic shape.
  for (const SceneObject& o : scene.objects) {
    h.value(o.class_id);
    h.value(o.solid);
    h.value(static_cast<int>(o.shape));
    h.vec(o.centre);
    h.vec(o.half);
    h.value(o.yaw);
  }
  h.bytes(scene.workspace.min.data(), sizeof(float) * 3);
  h.bytes(scene.workspace.max.data(), sizeof(float) * 3);
  h.vec(p.bounds_min);
  h.vec(p.bounds_max);
  h.value(p.box_half_horizontal);
  h.value(p.box_half_vertical);
  h.value(p.camera.width);
  h.value(p.camera.height);
  h.value(p.camera.fx);
  h.value(p.camera.fy);
  h.value(p.camera.cx);
  h.value(p.camera.cy);
  h.value(p.camera.min_range);
  h.value(p.camera.max_range);
  const Eigen::Matrix4d T = p.T_B_C.matrix();
  h.bytes(T.data(), sizeof(double) * 16);
  h.value(p.max_range);
  h.value(p.min_incidence_deg);
  h.value(p.pose_spacing);
  h.value(p.samples_per_face);
  return h.get();
}

std::filesystem::path default_cache_dir() {
  if (const char* d = std::getenv("SEMEX_CACHE_DIR"); d != nullptr && *d != '\0') return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d != nullptr && *d != '\0') {
    return std::filesystem::path(d) / "semex";
  }
  if (const char* d = std::getenv("HOME"); d != nullptr && *d != '\0') {
    return std::filesystem::path(d) / ".cache" / "semex";
  }
  return std::filesystem::temp_directory_path() / "semex-cache";
}

std::filesystem::path observability_cache_file(const std::filesystem::path& dir,
                                               std::uint64_t key) {
  char name[64];
  std::snprintf(name, sizeof name, "observable_%016llx.bin", static_cast<unsigned long long>(key));
  return dir / name;
}

ObservableLoad load_or_compute_observable_surface(const Scene& scene, double resolution,
                                                  const ObservabilityParams& p,
                                                  const std::filesystem::path& dir) {
  p.validate();
  ObservableLoad load;
  const std::uint64_t key = observability_key(scene, resolution, p);
  load.file = observability_cache_file(dir, key);
  load.result.surface = compute_surface_voxels(scene, resolution);
  std::error_code ec;
  if (std::filesystem::exists(load.file, ec)) {
    std::string why;
    if (read_cache(load.file, key, load.result.surface, load.result.observable, why)) {
      load.from_cache = true;
      return load;
    }
    load.warning = "observability cache " + load.file.string() + " " + why + "; recomputing";
    spdlog::warn("{}", load.warning);
  }
  const auto t0 = std::chrono::steady_clock::now();
  load.result.observable = compute_observable_voxels(scene, load.result.surface, p);
  load.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  try {
    std::filesystem::create_directories(dir);
    write_file_atomically(load.file, cache_bytes(key, load.result.surface, load.result.observable));
  } catch (const std::exception& e) {
    spdlog::warn("observability cache {} not written: {}", load.file.string(), e.what());
  }
  return load;
}

}  // namespace semex
