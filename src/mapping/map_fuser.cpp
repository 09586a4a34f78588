#include "semex/mapping/map_fuser.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include "frame_window.hpp"
#include "semex/core/ns_since.hpp"
#include "semex/mapping/fast_log.hpp"
#include "semex/mapping/ray_keys.hpp"
#include "semex/mapping/sensor_model.hpp"
#include "semex/mapping/voxel_key.hpp"

namespace semex {

std::string_view to_string(FusionReject reason) {
  switch (reason) {
    case FusionReject::kNone:
      return "none";
    case FusionReject::kWrongClassCount:
      return "wrong_class_count";
    case FusionReject::kBadOrigin:
      return "bad_origin";
    case FusionReject::kExtentTooLarge:
      return "extent_too_large";
    case FusionReject::kMalformedCloud:
      return "malformed_cloud";
  }
  return "none";
}

namespace {

using Clock = std::chrono::steady_clock;

// Points per chunk of the parallel key pass. Fixed (not derived from the thread count) so
// the per-chunk results, and everything computed from them, do not depend on it.
constexpr std::size_t kPointChunk = 2048;

std::uint64_t pack(const octomap::OcTreeKey& k) {
  return std::uint64_t{k[0]} | (std::uint64_t{k[1]} << 16) | (std::uint64_t{k[2]} << 32);
}
octomap::OcTreeKey unpack(std::uint64_t c) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(c & 0xFFFFu),
                            static_cast<octomap::key_type>((c >> 16) & 0xFFFFu),
                            static_cast<octomap::key_type>((c >> 32) & 0xFFFFu));
}

}  // namespace

// A named namespace, not the anonymous one, for the types that MapFuser::Scratch holds: a
// member of a class with external linkage should not hold a type without linkage (GCC's
// -Wsubobject-linkage, which fires in a unity build, where this file is not the main file).
namespace map_fuser_scratch {

struct FrameKeyBox {
  octomap::OcTreeKey lo{0xFFFF, 0xFFFF, 0xFFFF};
  octomap::OcTreeKey hi{0, 0, 0};
  bool empty = true;

  void add(const octomap::OcTreeKey& k) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], k[i]);
      hi[i] = std::max(hi[i], k[i]);
    }
    empty = false;
  }
  void add(const FrameKeyBox& b) {
    if (b.empty) return;
    add(b.lo);
    add(b.hi);
  }
  // Grows by one voxel per side (clamped to the key range): a DDA may step one voxel past
  // its end point's coordinate at a corner before it stops.
  void pad() {
    for (int i = 0; i < 3; ++i) {
      if (lo[i] > 0) --lo[i];
      if (hi[i] < 0xFFFF) ++hi[i];
    }
  }
  [[nodiscard]] double voxels() const {
    double v = 1.0;
    for (int i = 0; i < 3; ++i) v *= static_cast<double>(hi[i] - lo[i] + 1);
    return v;
  }
};

// One voxel holding returns.
struct Endpoint {
  std::uint64_t key = 0;  // packed
  std::uint32_t voxel = 0;
  std::uint32_t count = 0;
  float min_range = std::numeric_limits<float>::infinity();
  Eigen::Vector3f nearest = Eigen::Vector3f::Zero();  // the return at min_range
};

// The points of one chunk that fall in one voxel.
struct Run {
  std::uint64_t code = 0;  // packed key
  std::uint32_t count = 0;
  float min_range = 0.0f;
  Eigen::Vector3f nearest = Eigen::Vector3f::Zero();  // the return at min_range
};

// What one chunk of points gives: its runs (with K log-probability sums each), the box of
// their keys and the points that have no key.
struct ChunkRuns {
  std::vector<Run> runs;
  std::vector<float> log_sums;
  FrameKeyBox box;
  std::size_t outside = 0;
};

// Thread-local scratch of collect_voxels: an open-addressing table from packed key to the
// chunk's voxel record, and the running class products of each record.
struct ChunkTable {
  static constexpr std::size_t kCapacity = 4 * kPointChunk;  // load <= 1/4
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::vector<std::uint64_t> keys = std::vector<std::uint64_t>(kCapacity, kEmpty);
  std::vector<std::uint32_t> records = std::vector<std::uint32_t>(kCapacity, 0);
  std::vector<std::uint32_t> used;
  std::vector<double> products;  // K per record
  std::vector<int> in_product;   // factors in the product since its last logarithm
};

}  // namespace map_fuser_scratch

namespace {

using map_fuser_scratch::ChunkRuns;
using map_fuser_scratch::ChunkTable;
using map_fuser_scratch::Endpoint;
using map_fuser_scratch::FrameKeyBox;
using map_fuser_scratch::Run;

// How many factors a class product takes before its logarithm: each factor is >= the
// pixel floor f, so n of them stay >= f^n, which must stay a normal double (1e-300 keeps a
// margin above DBL_MIN, 2.2e-308; below it fast_log is wrong). 32 at f = 1e-6 and 1e-8
// (floors 1e-3 and 1e-4), 25 at 1e-12; MappingConfig bounds f below by 1e-24.
int flush_every(float prob_floor) {
  const double n = std::floor(-300.0 / std::log10(static_cast<double>(prob_floor)));
  return static_cast<int>(std::clamp(n, 1.0, 32.0));
}

// The voxels of points [begin, end) of a cloud (see prepare, step 1), in first-seen order.
// K is a template parameter so the class loops unroll; K = 0: no classes.
template <int K>
void collect_voxels_k(const SemanticCloud& cloud, const VoxelGrid& grid, std::size_t begin,
                      std::size_t end, float prob_floor, ChunkTable& table, ChunkRuns& out) {
  out.runs.clear();
  out.log_sums.clear();
  out.box = FrameKeyBox{};
  out.outside = 0;
  table.products.clear();
  table.in_product.clear();
  std::uint64_t previous = ChunkTable::kEmpty;
  std::uint32_t record = 0;
  const int flush_at = flush_every(prob_floor);
  auto flush = [&](std::uint32_t r) {
    double* product = table.products.data() + static_cast<std::size_t>(r) * K;
    float* sum = out.log_sums.data() + static_cast<std::size_t>(r) * K;
    for (int k = 0; k < K; ++k) {
      sum[k] += fast_log(product[k]);
      product[k] = 1.0;
    }
    table.in_product[r] = 0;
  };
  for (std::size_t i = begin; i < end; ++i) {
    octomap::OcTreeKey k;
    const Eigen::Vector3f& p = cloud.points[i];
    if (!grid.point_to_key(p.x(), p.y(), p.z(), k)) {
      ++out.outside;
      continue;
    }
    const std::uint64_t code = pack(k);
    if (code != previous) {
      previous = code;
      std::size_t h = static_cast<std::size_t>((code * 0x9E3779B97F4A7C15ull) >> 40) &
                      (ChunkTable::kCapacity - 1);
      while (table.keys[h] != ChunkTable::kEmpty && table.keys[h] != code) {
        h = (h + 1) & (ChunkTable::kCapacity - 1);
      }
      if (table.keys[h] == ChunkTable::kEmpty) {
        table.keys[h] = code;
        table.records[h] = static_cast<std::uint32_t>(out.runs.size());
        table.used.push_back(static_cast<std::uint32_t>(h));
        out.runs.push_back(Run{code, 0, std::numeric_limits<float>::infinity(), p});
        out.box.add(k);
        if constexpr (K > 0) {
          table.products.insert(table.products.end(), K, 1.0);
          table.in_product.push_back(0);
          out.log_sums.insert(out.log_sums.end(), K, 0.0f);
        }
      }
      record = table.records[h];
    }
    Run& run = out.runs[record];
    // A point the voxel filter merged from several returns counts as all of them.
    const std::uint32_t returns = cloud.returns.empty() ? 1u : cloud.returns[i];
    run.count += returns;
    if (cloud.ranges[i] < run.min_range) {
      run.min_range = cloud.ranges[i];
      run.nearest = p;
    }
    if constexpr (K > 0) {
      const float* probs = cloud.probs.data() + i * K;
      // Measured: without it the class loop waits on memory (the cloud was written long
      // before, by another stage) and costs as much as the rest of this pass; 1.9 -> 1.3 ms.
      if (i + 16 < end) __builtin_prefetch(probs + 16 * K);
      if (returns == 1) {
        double* product = table.products.data() + static_cast<std::size_t>(record) * K;
        for (int j = 0; j < K; ++j) {
          product[j] *= static_cast<double>(probs[j] > prob_floor ? probs[j] : prob_floor);
        }
        if (++table.in_product[record] == flush_at) flush(record);
      } else {
        // Its distribution to the power `returns`, straight into the logarithms: the
        // product could leave the doubles' range in one factor.
        float* sum = out.log_sums.data() + static_cast<std::size_t>(record) * K;
        for (int j = 0; j < K; ++j) {
          sum[j] += static_cast<float>(returns) *
                    fast_log(static_cast<double>(probs[j] > prob_floor ? probs[j] : prob_floor));
        }
      }
    }
  }
  if constexpr (K > 0) {
    for (std::uint32_t r = 0; r < out.runs.size(); ++r) {
      if (table.in_product[r] > 0) flush(r);
    }
  }
  for (const std::uint32_t h : table.used) table.keys[h] = ChunkTable::kEmpty;
  table.used.clear();
}

// One endpoint's class row: the log of the normalised geometric mean of its returns'
// distributions (sum = the K sums of logs, inv = 1 / returns), mixed with the uniform by
// `mixing` (MappingConfig::class_measurement_mixing). Unmixed, the row stays unnormalised:
// the tree normalises the product anyway.
void push_class_row(const float* sum, float inv, std::size_t K, float mixing,
                    std::vector<float>& rows) {
  if (mixing <= 0.0f) {
    for (std::size_t k = 0; k < K; ++k) rows.push_back(sum[k] * inv);
    return;
  }
  float max_l = -std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < K; ++k) max_l = std::max(max_l, sum[k] * inv);
  ClassArray q{};
  float total = 0.0f;
  for (std::size_t k = 0; k < K; ++k) total += q[k] = std::exp(sum[k] * inv - max_l);
  const float keep = (1.0f - mixing) / total;
  const float uniform = mixing / static_cast<float>(K);
  for (std::size_t k = 0; k < K; ++k) rows.push_back(std::log(q[k] * keep + uniform));
}

void collect_voxels(int num_classes, const SemanticCloud& cloud, const VoxelGrid& grid,
                    std::size_t begin, std::size_t end, float prob_floor, ChunkTable& table,
                    ChunkRuns& out) {
  switch (num_classes) {
    case 2:
      return collect_voxels_k<2>(cloud, grid, begin, end, prob_floor, table, out);
    case 3:
      return collect_voxels_k<3>(cloud, grid, begin, end, prob_floor, table, out);
    case 4:
      return collect_voxels_k<4>(cloud, grid, begin, end, prob_floor, table, out);
    case 5:
      return collect_voxels_k<5>(cloud, grid, begin, end, prob_floor, table, out);
    case 6:
      return collect_voxels_k<6>(cloud, grid, begin, end, prob_floor, table, out);
    case 7:
      return collect_voxels_k<7>(cloud, grid, begin, end, prob_floor, table, out);
    case 8:
      return collect_voxels_k<8>(cloud, grid, begin, end, prob_floor, table, out);
    default:
      return collect_voxels_k<0>(cloud, grid, begin, end, prob_floor, table, out);
  }
}

}  // namespace

struct MapFuser::Scratch {
  std::vector<ChunkRuns> chunks;
  tbb::enumerable_thread_specific<ChunkTable> chunk_tables;
  // Per endpoint voxel.
  std::vector<Endpoint> endpoints;
  std::vector<float> log_sums;  // K per endpoint
  detail::VoxelSlotMap slots;
  // The window and the sets on it.
  detail::FrameWindow window;
  tbb::enumerable_thread_specific<detail::VoxelBitSet> thread_free;
  detail::VoxelBitSet free_set;
  detail::VoxelBitSet endpoint_set;
  detail::VoxelBitSet grazed_set;  // keep_grazed: voxels beside a return at its depth
  // Free rays, one per distinct end voxel (as for endpoints): a sky of no-return pixels
  // ends in ~1,500 voxels at 10 m, not 40,000 rays.
  detail::VoxelBitSet free_end_set;
  std::vector<octomap::OcTreeKey> free_ends;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> block_order;
  // The prepared frame.
  std::vector<VoxelUpdate> updates;
  std::vector<float> class_rows;
  FusionStats stats;
  bool prepared = false;
  bool applied = false;  // `updates` holds what the last apply() wrote
};

MapFuser::MapFuser(MappingConfig config, int num_classes)
    : config_(config), num_classes_(num_classes), scratch_(std::make_unique<Scratch>()) {
  config_.validate();
  if (num_classes < 2 || num_classes > kMaxClasses) {
    throw std::invalid_argument("MapFuser: num_classes must be in [2, 8], got " +
                                std::to_string(num_classes));
  }
}

MapFuser::~MapFuser() = default;

namespace {

// The prefix of a rejected frame's detail: "frame 12: ".
std::string frame_prefix(const SemanticCloud& cloud) {
  return "frame " + std::to_string(cloud.frame_id) + ": ";
}

}  // namespace

FusionResult MapFuser::prepare(const SemanticCloud& cloud) {
  Scratch& s = *scratch_;
  s.prepared = false;
  s.applied = false;
  s.updates.clear();
  s.class_rows.clear();
  FusionResult result;
  FusionStats& stats = result.stats;
  stats.points = cloud.points.size();
  if (!check_cloud(cloud, result)) return result;
  const VoxelGrid grid(config_.resolution);
  octomap::OcTreeKey origin_key;
  const float origin[3] = {cloud.origin_W.x(), cloud.origin_W.y(), cloud.origin_W.z()};
  if (!grid.point_to_key(origin[0], origin[1], origin[2], origin_key)) {
    result.reason = FusionReject::kBadOrigin;
    result.detail = frame_prefix(cloud) + "the camera centre is not finite or outside the map";
    return result;
  }
  if (!collect_keys(cloud, grid, origin_key, result)) return result;
  merge_endpoints((cloud.points.size() + kPointChunk - 1) / kPointChunk, stats);
  mark_rays(grid, origin, stats);
  if (keeps_grazed()) mark_grazed(grid, origin);
  list_updates(stats);
  s.stats = stats;
  s.prepared = true;
  return result;
}

// One range per point, return counts one per point (none 0) or none, and (semantic mode) K
// probabilities per point for the map's K.
bool MapFuser::check_cloud(const SemanticCloud& cloud, FusionResult& result) const {
  const std::string frame = frame_prefix(cloud);
  const bool semantic = config_.mode == FusionMode::kSemantic;
  const std::size_t num_points = cloud.points.size();
  const auto K = static_cast<std::size_t>(num_classes_);
  const bool returns_ok =
      cloud.returns.empty() ||
      (cloud.returns.size() == num_points &&
       std::find(cloud.returns.begin(), cloud.returns.end(), 0u) == cloud.returns.end());
  if (cloud.ranges.size() != num_points || !returns_ok) {
    result.reason = FusionReject::kMalformedCloud;
    result.detail = frame + std::to_string(num_points) + " points with " +
                    std::to_string(cloud.ranges.size()) + " ranges and " +
                    std::to_string(cloud.returns.size()) +
                    " return counts (one per point, none 0; or none at all)";
    return false;
  }
  if (semantic && (cloud.num_classes != num_classes_ || cloud.probs.size() != num_points * K)) {
    result.reason = FusionReject::kWrongClassCount;
    result.detail = frame + "the cloud carries " + std::to_string(cloud.num_classes) +
                    " classes (" + std::to_string(cloud.probs.size()) +
                    " probabilities), the map has " + std::to_string(num_classes_);
    return false;
  }
  return true;
}

bool MapFuser::collect_keys(const SemanticCloud& cloud, const VoxelGrid& grid,
                            const octomap::OcTreeKey& origin_key, FusionResult& result) {
  Scratch& s = *scratch_;
  FusionStats& stats = result.stats;
  const bool semantic = config_.mode == FusionMode::kSemantic;
  const std::size_t num_points = cloud.points.size();
  // 1. Keys and runs, in parallel over fixed chunks of points. Consecutive points
  // (neighbouring pixels of a row) mostly share a voxel: a chunk merges each run of equal
  // keys into one record, so the serial merge below sees runs, not points. In a run the
  // class probabilities are multiplied (in double) and their logarithm taken at the run's
  // end or every flush_every(floor^2) points, so the product stays a normal double.
  auto t = Clock::now();
  const std::size_t num_chunks = (num_points + kPointChunk - 1) / kPointChunk;
  if (s.chunks.size() < num_chunks) s.chunks.resize(num_chunks);
  // A pixel's class probability is floored at floor^2 before the geometric mean: one
  // overconfident pixel cannot veto a class the voxel's other returns support, and a single
  // return's ratio below floor^2 could not lift a class off the map's floor anyway. NaN or
  // negative values count as the floor (the projection has rejected such frames already).
  const float prob_floor =
      static_cast<float>(config_.class_probability_floor * config_.class_probability_floor);
  tbb::parallel_for(std::size_t{0}, num_chunks, [&](std::size_t c) {
    const std::size_t begin = c * kPointChunk;
    const std::size_t end = std::min(num_points, begin + kPointChunk);
    collect_voxels(semantic ? num_classes_ : 0, cloud, grid, begin, end, prob_floor,
                   s.chunk_tables.local(), s.chunks[c]);
  });
  FrameKeyBox box;
  box.add(origin_key);
  for (std::size_t c = 0; c < num_chunks; ++c) {
    box.add(s.chunks[c].box);
    stats.points_outside_map += s.chunks[c].outside;
  }
  stats.free_rays = cloud.free_ray_ends.size();
  for (const Eigen::Vector3f& e : cloud.free_ray_ends) {
    octomap::OcTreeKey k;
    if (grid.point_to_key(e.x(), e.y(), e.z(), k)) {
      box.add(k);
    } else {
      ++stats.free_rays_outside_map;
    }
  }
  box.pad();
  if (box.voxels() > static_cast<double>(kMaxWindowVoxels)) {
    result.reason = FusionReject::kExtentTooLarge;
    result.detail = frame_prefix(cloud) + "the returns span " +
                    std::to_string(box.hi[0] - box.lo[0] + 1) + " x " +
                    std::to_string(box.hi[1] - box.lo[1] + 1) + " x " +
                    std::to_string(box.hi[2] - box.lo[2] + 1) +
                    " voxels, more than the fusion window allows; use a coarser resolution "
                    "or a shorter max_range";
    return false;
  }
  s.window.reset(box.lo, box.hi);
  stats.window_voxels = s.window.num_voxels();
  s.free_ends.clear();
  s.free_end_set.resize(s.window.num_blocks());
  for (const Eigen::Vector3f& e : cloud.free_ray_ends) {
    octomap::OcTreeKey k;
    if (!grid.point_to_key(e.x(), e.y(), e.z(), k) || !s.window.contains(k)) continue;
    const std::uint32_t v = s.window.index(k);
    if (s.free_end_set.contains(v)) continue;
    s.free_end_set.insert(v);
    s.free_ends.push_back(k);
  }
  s.free_end_set.clear();
  stats.keys_ns = ns_since(t);
  return true;
}

void MapFuser::merge_endpoints(std::size_t num_chunks, FusionStats& stats) {
  Scratch& s = *scratch_;
  const bool semantic = config_.mode == FusionMode::kSemantic;
  const auto K = static_cast<std::size_t>(num_classes_);
  // 2. Endpoint voxels: the runs of all chunks, in chunk order, merged by voxel.
  const auto t = Clock::now();
  s.endpoints.clear();
  s.log_sums.clear();
  std::size_t num_runs = 0;
  for (std::size_t c = 0; c < num_chunks; ++c) num_runs += s.chunks[c].runs.size();
  stats.runs = num_runs;
  s.slots.clear(num_runs / 2);
  for (std::size_t c = 0; c < num_chunks; ++c) {
    const ChunkRuns& chunk = s.chunks[c];
    for (std::size_t r = 0; r < chunk.runs.size(); ++r) {
      const Run& run = chunk.runs[r];
      const std::uint32_t voxel = s.window.index(unpack(run.code));
      bool inserted = false;
      const std::uint32_t slot =
          s.slots.find_or_insert(voxel, static_cast<std::uint32_t>(s.endpoints.size()), inserted);
      if (inserted) {
        s.endpoints.push_back(Endpoint{run.code, voxel, 0, run.min_range, run.nearest});
        if (semantic) s.log_sums.resize(s.log_sums.size() + K, 0.0f);
      }
      Endpoint& ep = s.endpoints[slot];
      ep.count += run.count;
      if (run.min_range < ep.min_range) {
        ep.min_range = run.min_range;
        ep.nearest = run.nearest;
      }
      if (semantic) {
        float* to = s.log_sums.data() + static_cast<std::size_t>(slot) * K;
        const float* from = chunk.log_sums.data() + r * K;
        for (std::size_t k = 0; k < K; ++k) to[k] += from[k];
      }
    }
  }
  stats.endpoint_voxels = s.endpoints.size();
  stats.endpoints_ns = ns_since(t);
}

void MapFuser::mark_rays(const VoxelGrid& grid, const float (&origin)[3], FusionStats& stats) {
  Scratch& s = *scratch_;
  // 3. Rays, in parallel, into per-thread bit sets on the window.
  const auto t = Clock::now();
  const std::size_t num_free_rays = s.free_ends.size();
  const std::size_t num_rays = s.endpoints.size() + num_free_rays;
  stats.rays = num_rays;
  const std::size_t window_blocks = s.window.num_blocks();
  // OctoMap's rays (octomap mode) run to the endpoint voxel; ours stop short of it.
  const float margin_sigmas = config_.mode == FusionMode::kOctomap
                                  ? 0.0f
                                  : static_cast<float>(config_.free_ray_margin_sigmas);
  const auto lambda_a = static_cast<float>(config_.depth_noise_lambda_a);
  const bool to_nearest_return =
      config_.mode != FusionMode::kOctomap && config_.ray_end == RayEnd::kNearestReturn;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, num_rays, 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      detail::VoxelBitSet& bits = s.thread_free.local();
                      bits.resize(window_blocks);
                      auto mark = [&](const octomap::OcTreeKey& k) {
                        if (s.window.contains(k)) bits.insert(s.window.index(k));
                      };
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        float end[3];
                        if (i < s.endpoints.size() && to_nearest_return) {
                          for (int d = 0; d < 3; ++d) end[d] = s.endpoints[i].nearest[d];
                        } else if (i < s.endpoints.size()) {
                          const octomap::OcTreeKey k = unpack(s.endpoints[i].key);
                          for (int d = 0; d < 3; ++d)
                            end[d] = static_cast<float>(grid.key_to_coord(k[d]));
                        } else {
                          const octomap::OcTreeKey& k = s.free_ends[i - s.endpoints.size()];
                          for (int d = 0; d < 3; ++d)
                            end[d] = static_cast<float>(grid.key_to_coord(k[d]));
                        }
                        if (margin_sigmas > 0.0f) {
                          const float range = i < s.endpoints.size() ? s.endpoints[i].min_range
                                                                     : ray_length(origin, end);
                          if (!shorten_ray(origin, end, margin_sigmas * lambda_a * range * range)) {
                            continue;
                          }
                        }
                        (void)for_each_ray_key(grid, origin, end, mark);
                      }
                    });
  stats.rays_ns = ns_since(t);
}

void MapFuser::mark_grazed(const VoxelGrid& grid, const float (&origin)[3]) {
  Scratch& s = *scratch_;
  s.grazed_set.resize(s.window.num_blocks());
  const auto res = static_cast<float>(config_.resolution);
  for (const Endpoint& ep : s.endpoints) {
    const octomap::OcTreeKey k = unpack(ep.key);
    // The endpoint's centre relative to the camera; a neighbour's is one voxel step away.
    float e[3];
    for (int a = 0; a < 3; ++a) e[a] = static_cast<float>(grid.key_to_coord(k[a])) - origin[a];
    const float r2 = ep.min_range * ep.min_range;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const float cx = e[0] + res * static_cast<float>(dx);
          const float cy = e[1] + res * static_cast<float>(dy);
          const float cz = e[2] + res * static_cast<float>(dz);
          if (cx * cx + cy * cy + cz * cz < r2) continue;  // in front of the return: a plain miss
          const int n[3] = {k[0] + dx, k[1] + dy, k[2] + dz};
          if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] > 0xFFFF || n[1] > 0xFFFF || n[2] > 0xFFFF) {
            continue;
          }
          const octomap::OcTreeKey nk(static_cast<octomap::key_type>(n[0]),
                                      static_cast<octomap::key_type>(n[1]),
                                      static_cast<octomap::key_type>(n[2]));
          if (s.window.contains(nk)) s.grazed_set.insert(s.window.index(nk));
        }
      }
    }
  }
}

void MapFuser::list_updates(FusionStats& stats) {
  Scratch& s = *scratch_;
  const bool semantic = config_.mode == FusionMode::kSemantic;
  const auto K = static_cast<std::size_t>(num_classes_);
  const std::size_t window_blocks = s.window.num_blocks();
  // 4. Merge, then list the updates in depth-first order.
  const auto t = Clock::now();
  s.free_set.resize(window_blocks);
  s.endpoint_set.resize(window_blocks);
  for (detail::VoxelBitSet& bits : s.thread_free) {
    if (!bits.touched_blocks().empty()) s.free_set.absorb(bits);
  }
  for (const Endpoint& ep : s.endpoints) {  // free_set becomes the union of both
    s.endpoint_set.insert(ep.voxel);
    s.free_set.insert(ep.voxel);
  }
  std::vector<std::uint32_t>& blocks = s.free_set.touched_blocks();
  s.block_order.clear();
  for (const std::uint32_t b : blocks) s.block_order.emplace_back(s.window.block_morton(b), b);
  std::sort(s.block_order.begin(), s.block_order.end());

  const bool octomap_mode = config_.mode == FusionMode::kOctomap;
  const bool keep_grazed = keeps_grazed();
  const float miss = log_odds(octomap_mode ? config_.octomap_prob_miss : config_.p_free);
  const float octomap_hit = log_odds(config_.octomap_prob_hit);
  const auto mixing = static_cast<float>(config_.class_measurement_mixing);
  s.updates.reserve(s.endpoints.size() * 4);
  for (const auto& [morton, block] : s.block_order) {
    for (int w = 0; w < detail::kBlockWords; ++w) {
      std::uint64_t bits = s.free_set.word(block, w);
      while (bits != 0) {
        const int bit = std::countr_zero(bits);
        bits &= bits - 1;
        const auto in_block = static_cast<std::uint32_t>(w * 64 + bit);
        const std::uint32_t voxel = block * detail::kBlockVoxels + in_block;
        const std::uint64_t code = morton | in_block;
        if (!s.endpoint_set.contains(voxel)) {
          const bool grazed = keep_grazed && s.grazed_set.contains(voxel);
          s.updates.push_back(
              VoxelUpdate{code, miss, grazed ? VoxelUpdate::kMissUnlessOccupied : -1});
          ++stats.free_updates;
          if (grazed) ++stats.grazed_updates;
          continue;
        }
        const std::uint32_t ep_slot = s.slots.find(voxel);
        const Endpoint& ep = s.endpoints[ep_slot];
        if (octomap_mode) {
          s.updates.push_back(VoxelUpdate{code, octomap_hit, -1});
          ++stats.occupied_updates;
          continue;
        }
        const double p_hit = endpoint_hit_probability(ep.min_range, config_.depth_noise_lambda_a,
                                                      config_.resolution, config_.p_hit_max);
        if (!(p_hit > 0.5)) {
          ++stats.uninformative_endpoints;
          continue;
        }
        std::int32_t row = -1;
        if (semantic) {
          row = static_cast<std::int32_t>(s.class_rows.size() / K);
          const float* sum = s.log_sums.data() + static_cast<std::size_t>(ep_slot) * K;
          push_class_row(sum, 1.0f / static_cast<float>(ep.count), K, mixing, s.class_rows);
          ++stats.class_updates;
        }
        s.updates.push_back(VoxelUpdate{code, log_odds(p_hit), row});
        ++stats.occupied_updates;
      }
    }
  }
  s.free_set.clear();
  s.endpoint_set.clear();
  if (keep_grazed) s.grazed_set.clear();
  stats.collect_ns = ns_since(t);
}

FusionStats MapFuser::apply(SemanticOcTree& tree) {
  Scratch& s = *scratch_;
  if (std::fabs(tree.getResolution() - config_.resolution) > 1e-9 ||
      tree.num_classes() != num_classes_) {
    throw std::invalid_argument(
        "MapFuser::apply: the tree's resolution or class count differs "
        "from the fuser's");
  }
  if (tree.getClampingThresMinLog() != log_odds(config_.clamp_min) ||
      tree.getClampingThresMaxLog() != log_odds(config_.clamp_max)) {
    throw std::invalid_argument(
        "MapFuser::apply: the tree's clamping differs from the mapping "
        "config (configure_semantic_octree sets it)");
  }
  if (!s.prepared) return FusionStats{};
  const auto t = Clock::now();
  tree.apply_sorted_updates(s.updates, s.class_rows);
  s.stats.apply_ns = ns_since(t);
  s.stats.nodes_after = tree.size();
  s.prepared = false;
  s.applied = true;
  return s.stats;
}

std::span<const VoxelUpdate> MapFuser::last_applied_updates() const {
  if (!scratch_->applied) return {};
  return scratch_->updates;
}

std::span<const float> MapFuser::last_applied_class_rows() const {
  if (!scratch_->applied) return {};
  return scratch_->class_rows;
}

FusionResult MapFuser::fuse(const SemanticCloud& cloud, SemanticOcTree& tree) {
  FusionResult result = prepare(cloud);
  if (result.ok()) result.stats = apply(tree);
  return result;
}

std::unique_ptr<SemanticOcTree> make_semantic_octree(const MappingConfig& config, int num_classes) {
  config.validate();
  auto tree = std::make_unique<SemanticOcTree>(
      config.resolution, num_classes, static_cast<float>(std::log(config.class_probability_floor)));
  configure_semantic_octree(*tree, config);
  return tree;
}

void configure_semantic_octree(SemanticOcTree& tree, const MappingConfig& config) {
  tree.setClampingThresMin(config.clamp_min);
  tree.setClampingThresMax(config.clamp_max);
  tree.setOccupancyThres(config.occupied_threshold);
  tree.setProbHit(config.octomap_prob_hit);
  tree.setProbMiss(config.octomap_prob_miss);
}

}  // namespace semex
