#include "semex/sim/ground_truth.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "semex/core/errors.hpp"

namespace semex {
namespace {

constexpr float kFrontOffset = 0.002f;  // metres in front of a face for the inside test
constexpr int kKeyBias = 1 << 20;       // index range +-2^20 voxels per axis

// One observation: a voxel key and the class of the sample that landed in it.
struct Sample {
  std::uint64_t key;
  int class_id;
  std::uint32_t count;  // samples merged into this one
  bool operator<(const Sample& o) const {
    return key != o.key ? key < o.key : class_id < o.class_id;
  }
};

std::uint64_t pack_index(const Eigen::Vector3i& i) {
  return (static_cast<std::uint64_t>(i.x() + kKeyBias) << 42) |
         (static_cast<std::uint64_t>(i.y() + kKeyBias) << 21) |
         static_cast<std::uint64_t>(i.z() + kKeyBias);
}

Eigen::Vector3i unpack_index(std::uint64_t k) {
  constexpr std::uint64_t mask = (1u << 21) - 1;
  return {static_cast<int>((k >> 42) & mask) - kKeyBias,
          static_cast<int>((k >> 21) & mask) - kKeyBias, static_cast<int>(k & mask) - kKeyBias};
}

bool centre_in_workspace(const Eigen::Vector3i& index, double res, const Aabb& ws) {
  const Eigen::Vector3f c = ((index.cast<double>().array() + 0.5) * res).matrix().cast<float>();
  return ws.contains(c);
}

}  // namespace

std::vector<std::size_t> GroundTruthSurface::count_per_class(int num_classes) const {
  std::vector<std::size_t> counts(static_cast<std::size_t>(num_classes), 0);
  for (const auto& v : voxels) {
    if (v.class_id >= 0 && v.class_id < num_classes) ++counts[v.class_id];
  }
  return counts;
}

namespace {

void check_resolution(const Scene& scene, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw Error("ground truth: resolution must be positive, got " + std::to_string(resolution));
  }
  const float extent =
      (scene.workspace.max.cwiseAbs().cwiseMax(scene.workspace.min.cwiseAbs())).maxCoeff();
  if (extent / resolution >= static_cast<double>(kKeyBias) - 2.0) {
    throw Error("ground truth: workspace too large for resolution " + std::to_string(resolution) +
                " (voxel keys hold +-2^20 voxels per axis)");
  }
}

// The face samples both ground-truth functions keep, one block of triangles per task:
// emit(local, key, class_id, point, normal) for every kept sample of a triangle (point: the
// point just in front of the face), then finish(local, out) once per triangle. Blocks come
// back in triangle order, so the result does not depend on the thread count.
template <class T, class Emit, class Finish>
std::vector<std::vector<T>> sample_faces(const Scene& scene, double resolution, Emit emit,
                                         Finish finish) {
  check_resolution(scene, resolution);
  const SceneGeometry& g = scene.geometry();
  const double spacing = resolution / 3.0;
  const int n_tris = static_cast<int>(g.triangles.size());
  constexpr int kBlock = 16;
  const int n_blocks = (n_tris + kBlock - 1) / kBlock;
  std::vector<std::vector<T>> blocks(n_blocks);
  // Grow the workspace by a voxel so samples whose voxel centre is inside are not cut early.
  Aabb grown = scene.workspace;
  grown.min.array() -= static_cast<float>(resolution);
  grown.max.array() += static_cast<float>(resolution);

  tbb::parallel_for(0, n_blocks, [&](int b) {
    std::vector<T>& out = blocks[b];
    std::vector<T> local;
    for (int tri = b * kBlock; tri < std::min(n_tris, (b + 1) * kBlock); ++tri) {
      const int object = g.triangle_object[tri];
      const int class_id = scene.objects[object].class_id;
      const auto& ids = g.triangles[tri];
      const Eigen::Vector3d a = g.vertices[ids[0]].cast<double>();
      const Eigen::Vector3d e1 = g.vertices[ids[1]].cast<double>() - a;
      const Eigen::Vector3d e2 = g.vertices[ids[2]].cast<double>() - a;
      const Eigen::Vector3f n = g.face_normals[tri];
      // Skip triangles entirely outside the (grown) workspace.
      Aabb box;
      for (int q = 0; q < 3; ++q) box.extend(g.vertices[ids[q]]);
      if ((box.max.array() < grown.min.array()).any() ||
          (box.min.array() > grown.max.array()).any()) {
        continue;
      }
      // A parallelogram grid with steps <= spacing along both edges, cut at the third edge:
      // every point of the triangle is within about 2 * spacing of a sample (<= res / 1.5),
      // so no voxel the surface crosses by more than a sliver is missed.
      const int nu = std::max(1, static_cast<int>(std::ceil(e1.norm() / spacing)));
      const int nv = std::max(1, static_cast<int>(std::ceil(e2.norm() / spacing)));
      local.clear();
      for (int i = 0; i <= nu; ++i) {
        const double s = static_cast<double>(i) / nu;
        for (int j = 0; j <= nv; ++j) {
          const double t = static_cast<double>(j) / nv;
          if (s + t > 1.0 + 1e-12) break;
          // The point just in front of the face decides both the voxel and visibility: a
          // face lying exactly on a voxel boundary (a wall at y = 30 m) belongs to the voxel
          // on its free side, where the drone sees it, whatever the resolution.
          const Eigen::Vector3d p = a + s * e1 + t * e2 + kFrontOffset * n.cast<double>();
          if (!grown.contains(p.cast<float>())) continue;
          const Eigen::Vector3i index = voxel_index(p, resolution);
          if (!centre_in_workspace(index, resolution, scene.workspace)) continue;
          if (scene.inside_solid(p.cast<float>(), object)) continue;
          emit(local, pack_index(index), class_id, p.cast<float>(), n);
        }
      }
      finish(local, out);
    }
  });
  return blocks;
}

}  // namespace

GroundTruthSurface compute_surface_voxels(const Scene& scene, double resolution) {
  std::vector<std::vector<Sample>> blocks = sample_faces<Sample>(
      scene, resolution,
      [](std::vector<Sample>& local, std::uint64_t key, int class_id, const Eigen::Vector3f&,
         const Eigen::Vector3f&) {
        local.push_back({key, class_id, 1});
      },
      [](std::vector<Sample>& local, std::vector<Sample>& out) {
        // Merge repeated (voxel, class) samples of this triangle now, so blocks stay small.
        std::sort(local.begin(), local.end());
        for (const Sample& smp : local) {
          if (!out.empty() && out.back().key == smp.key && out.back().class_id == smp.class_id) {
            out.back().count += smp.count;
          } else {
            out.push_back(smp);
          }
        }
      });

  std::vector<Sample> all;
  std::size_t total = 0;
  for (const auto& b : blocks) total += b.size();
  all.reserve(total);
  for (auto& b : blocks) all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end());

  GroundTruthSurface gt;
  gt.resolution = resolution;
  for (std::size_t i = 0; i < all.size();) {
    // Majority class among the samples of this voxel (runs are sorted by class).
    const std::uint64_t key = all[i].key;
    int best_class = all[i].class_id;
    std::size_t best_count = 0;
    while (i < all.size() && all[i].key == key) {
      std::size_t j = i, count = 0;
      while (j < all.size() && all[j].key == key && all[j].class_id == all[i].class_id) {
        count += all[j++].count;
      }
      if (count > best_count) {  // strict: on a tie the lower class id (seen first) stays
        best_count = count;
        best_class = all[i].class_id;
      }
      i = j;
    }
    gt.voxels.push_back({unpack_index(key), best_class});
  }
  return gt;
}

std::vector<SurfaceSample> compute_surface_samples(const Scene& scene, double resolution) {
  struct Keyed {
    std::uint64_t key;
    SurfaceSample sample;
  };
  std::vector<std::vector<Keyed>> blocks = sample_faces<Keyed>(
      scene, resolution,
      [](std::vector<Keyed>& local, std::uint64_t key, int class_id, const Eigen::Vector3f& p,
         const Eigen::Vector3f& n) {
        local.push_back({key, {unpack_index(key), p, n, class_id}});
      },
      [](std::vector<Keyed>& local, std::vector<Keyed>& out) {
        out.insert(out.end(), local.begin(), local.end());
      });
  std::vector<Keyed> all;
  std::size_t total = 0;
  for (const auto& b : blocks) total += b.size();
  all.reserve(total);
  for (auto& b : blocks) all.insert(all.end(), b.begin(), b.end());
  // Stable: within a voxel the samples stay in triangle order, whatever the thread count.
  std::stable_sort(all.begin(), all.end(),
                   [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
  std::vector<SurfaceSample> samples;
  samples.reserve(all.size());
  for (const Keyed& k : all) samples.push_back(k.sample);
  return samples;
}

}  // namespace semex
