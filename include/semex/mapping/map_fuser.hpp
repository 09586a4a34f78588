#pragma once
// The fusion stage: one semantic cloud -> one update of the semantic octree.
//
// Per frame, every voxel gets at most one update:
// - endpoint voxels (those holding returns): a hit. `octomap` mode: OctoMap's prob_hit.
//   `geometric` / `semantic`: p_hit = min(p_in(r), p_hit_max) with r the nearest return in
//   the voxel (the largest p_hit: the strongest evidence wins); p_hit <= 0.5 gives no update.
//   `semantic` also fuses the normalised geometric mean of the voxel's class distributions
//   into the voxel (only with a hit update: a return too uncertain to place in its voxel
//   says nothing about that voxel's class either), mixed with the uniform by
//   class_measurement_mixing (MappingConfig) before the Bayes product.
// - voxels the rays traverse: a miss (OctoMap's prob_miss, or p_free). Endpoint voxels are
//   never cleared in the frame that holds their return, even when the hit carries no
//   information (occupied wins). With keep_grazed (MappingConfig), a miss of a voxel beside
//   one of the frame's returns, at least as far from the camera as that return, leaves the
//   voxel unchanged when the map holds it as occupied.
// - free rays (cloud.free_ray_ends) clear up to their end and update no endpoint; like the
//   returns, one ray is cast per distinct end voxel, to its centre.
// One ray is cast per endpoint VOXEL, from the camera to the voxel's centre, as OctoMap's
// insertPointCloud does with discretize = true; the `octomap` mode gives the same occupied
// and free voxel sets as that call (tested on rendered frames).
//
// How it is fast: keys, logarithms and rays are computed in parallel (oneTBB, in the
// caller's task arena) into per-thread bit sets on a dense window around the frame, merged
// with OR; the window lists the touched voxels in octree depth-first order, and the tree
// takes them in one walk that visits each inner node once (SemanticOcTree::
// apply_sorted_updates). Results do not depend on the number of threads.
//
// Thread-safety contract: a MapFuser is used by one thread at a time (the fusion stage).
// prepare() reads only the cloud, so readers of the tree (the planner) may query while it
// runs; apply() writes the tree and must not overlap any reader or other writer; the
// pipeline guards it with the map's reader-writer lock.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "semex/mapping/mapping_config.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "semex/projection/semantic_cloud.hpp"

namespace semex {

class VoxelGrid;

enum class FusionReject {
  kNone,
  kWrongClassCount,  // semantic mode and cloud.num_classes != the map's K
  kBadOrigin,        // the camera centre is not finite or outside the map
  kExtentTooLarge,   // the frame's returns span more voxels than the window allows
  kMalformedCloud,   // ranges (or returns, when given) not one per point, or a return count 0
};

[[nodiscard]] std::string_view to_string(FusionReject reason);

struct FusionStats {
  std::size_t points = 0;                   // returns in the cloud
  std::size_t points_outside_map = 0;       // returns with no key (outside the map or not finite)
  std::size_t runs = 0;                     // runs of consecutive returns in one voxel
  std::size_t endpoint_voxels = 0;          // distinct voxels holding returns
  std::size_t occupied_updates = 0;         // endpoint voxels given a hit
  std::size_t uninformative_endpoints = 0;  // p_hit <= 0.5: no update, not cleared
  std::size_t free_updates = 0;             // traversed voxels given a miss
  std::size_t grazed_updates = 0;           // ... of which an occupied voxel ignores (keep_grazed)
  std::size_t class_updates = 0;            // voxels whose class distribution was fused
  std::size_t rays = 0;                     // rays cast (endpoint voxels + free-ray end voxels)
  std::size_t free_rays = 0;                // free rays in the cloud
  std::size_t free_rays_outside_map = 0;    // ... whose end has no key (outside the map)
  std::size_t window_voxels = 0;            // voxels of the frame's dense window
  std::size_t nodes_after = 0;              // tree nodes after apply()
  // Steady-clock nanoseconds per phase: keys + logarithms, endpoint merge, ray casting,
  // collecting the update list, writing the tree.
  std::int64_t keys_ns = 0;
  std::int64_t endpoints_ns = 0;
  std::int64_t rays_ns = 0;
  std::int64_t collect_ns = 0;
  std::int64_t apply_ns = 0;

  [[nodiscard]] std::int64_t total_ns() const {
    return keys_ns + endpoints_ns + rays_ns + collect_ns + apply_ns;
  }
};

struct FusionResult {
  FusionReject reason = FusionReject::kNone;
  std::string detail;  // names the frame when rejected
  FusionStats stats;
  [[nodiscard]] bool ok() const { return reason == FusionReject::kNone; }
};

class MapFuser {
 public:
  // Most voxels a frame's window may hold (2^27: 16 MiB of bits per thread). The default
  // camera (10 m) at 0.4 m needs about 60 thousand; 0.05 m with 10 m range about 30 million.
  static constexpr std::size_t kMaxWindowVoxels = std::size_t{1} << 27;

  // num_classes: the map's K. Throws InvalidField for a bad config, std::invalid_argument
  // for num_classes outside [2, kMaxClasses].
  MapFuser(MappingConfig config, int num_classes);
  ~MapFuser();
  MapFuser(const MapFuser&) = delete;
  MapFuser& operator=(const MapFuser&) = delete;

  // Computes the frame's voxel updates without touching any tree. A rejected frame
  // leaves nothing prepared. Never throws for bad cloud content.
  [[nodiscard]] FusionResult prepare(const SemanticCloud& cloud);
  // Writes the prepared updates into `tree` (then nothing is prepared). Throws
  // std::invalid_argument if the tree's resolution, K or clamping differs from the fuser's
  // config (a loaded map needs configure_semantic_octree first).
  FusionStats apply(SemanticOcTree& tree);
  // prepare() then, if accepted, apply().
  FusionResult fuse(const SemanticCloud& cloud, SemanticOcTree& tree);

  // The voxel updates the last apply() wrote, sorted by Morton code, each voxel once: what
  // a mirror of the map (the planner's ExplorationGrid) must refresh. Empty after a
  // rejected or unapplied frame; valid until the next prepare().
  [[nodiscard]] std::span<const VoxelUpdate> last_applied_updates() const;
  // The class rows those updates name (VoxelUpdate::class_row), K log-likelihoods each: what
  // the frame alone said of each voxel's class. Empty and valid as last_applied_updates().
  [[nodiscard]] std::span<const float> last_applied_class_rows() const;

  [[nodiscard]] const MappingConfig& config() const { return config_; }
  [[nodiscard]] int num_classes() const { return num_classes_; }

 private:
  struct Scratch;

  // The steps of prepare(), in order (map_fuser.cpp). Each fills scratch_ and the stats; the
  // two that can reject a frame return false and set the result's reason and detail.
  [[nodiscard]] bool check_cloud(const SemanticCloud& cloud, FusionResult& result) const;
  [[nodiscard]] bool collect_keys(const SemanticCloud& cloud, const VoxelGrid& grid,
                                  const octomap::OcTreeKey& origin_key, FusionResult& result);
  void merge_endpoints(std::size_t num_chunks, FusionStats& stats);
  void mark_rays(const VoxelGrid& grid, const float (&origin)[3], FusionStats& stats);
  void mark_grazed(const VoxelGrid& grid, const float (&origin)[3]);
  // keep_grazed applies (not in the `octomap` parity mode).
  [[nodiscard]] bool keeps_grazed() const {
    return config_.keep_grazed && config_.mode != FusionMode::kOctomap;
  }
  void list_updates(FusionStats& stats);

  MappingConfig config_;
  int num_classes_;
  std::unique_ptr<Scratch> scratch_;
};

// An empty semantic octree with the config's resolution, clamping, occupancy threshold,
// OctoMap hit/miss probabilities and class floor.
[[nodiscard]] std::unique_ptr<SemanticOcTree> make_semantic_octree(const MappingConfig& config,
                                                                   int num_classes);

// Sets clamping, occupancy threshold and OctoMap hit/miss from the config: needed after
// SemanticOcTree::load, because OctoMap's .ot format does not store them.
void configure_semantic_octree(SemanticOcTree& tree, const MappingConfig& config);

}  // namespace semex
