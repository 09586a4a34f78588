#pragma once
// The semantic occupancy octree (docs/architecture.md, Fusion): OctoMap occupancy plus, per voxel,
// a class distribution fused by a Bayes product in log space, clamped from below so the map can
// change its mind. After OctoMap's ColorOcTree, with two fixes for semantics: pruning compares the
// class data too, and inner nodes take the class of their most occupied child.

#include <octomap/OccupancyOcTreeBase.h>

#include <cmath>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>

#include "semex/mapping/semantic_node.hpp"

namespace semex {

// One voxel's change in a batch (SemanticOcTree::apply_sorted_updates).
struct VoxelUpdate {
  // class_row of a miss that a voxel occupied before it ignores (MappingConfig::keep_grazed).
  static constexpr std::int32_t kMissUnlessOccupied = -2;

  std::uint64_t morton = 0;  // morton_code(key) of the voxel (semex/mapping/voxel_key.hpp)
  float log_odds = 0.0f;     // added to the voxel's occupancy log-odds, then clamped
  // Row of K class log-likelihoods to fuse; -1 = none; kMissUnlessOccupied: no classes, and
  // no change at all to a voxel the tree holds as occupied (isNodeOccupied).
  std::int32_t class_row = -1;
};

class SemanticOcTree : public octomap::OccupancyOcTreeBase<SemanticOcTreeNode> {
 public:
  static constexpr const char* kTreeType = "SemanticOcTree";
  // Default lower bound of every stored log-probability (log 1e-3, as the paper).
  static inline const float kDefaultLogFloor = std::log(1e-3f);
  // Two distributions whose log-probs differ by at most this are "equal" for pruning.
  // Why 1e-4: children that saw the same measurements in a different order (or a
  // mathematically equal product) differ by float round-off of the log-sum-exp, ~1e-6;
  // any real measurement difference is orders larger (a likelihood ratio of 1.0001 is
  // already 1e-4). Collapsing at this tolerance changes a probability by < 0.01 %.
  static constexpr float kPruneTolerance = 1e-4f;
  // The voxel sizes (m) a map file may have: the range mapping.resolution allows
  // (MappingConfig::validate), so no loaded map has a resolution no config could produce.
  static constexpr double kMinResolution = 0.01;
  static constexpr double kMaxResolution = 10.0;

  // num_classes in [2, kMaxClasses]; log_floor finite and < log(1/num_classes).
  // Throws std::invalid_argument otherwise.
  SemanticOcTree(double resolution, int num_classes, float log_floor = kDefaultLogFloor);

  // -- OctoMap's tree interface (names kept) ------------------------------------------------

  // Virtual constructor used by OctoMap's factory: same resolution, K and log floor.
  SemanticOcTree* create() const override;
  std::string getTreeType() const override { return kTreeType; }

  // All 8 children exist, none has children, and they are equal in occupancy (exactly, as
  // OctoMap) AND in class data (within kPruneTolerance). The parent then takes child 0's
  // data (OctoMap's pruneNode), which equals every child's within the tolerance.
  bool isNodeCollapsible(const SemanticOcTreeNode* node) const override;

  // Stream payload (after OctoMap's ASCII header "id/size/res/data"): a small binary header
  // (magic "SMX1", int32 K, float log_floor, uint8 has_root), then the nodes depth-first as
  // OctoMap does (node payload with K floats, then a child bitmask). K and the floor live in
  // the tree's own payload so any reader through AbstractOcTree::read gets them, with no
  // side file. readData sets failbit on a bad header, a bad value, or a short stream.
  std::istream& readData(std::istream& s) override;
  std::ostream& writeData(std::ostream& s) const override;

  // -- semantics ----------------------------------------------------------------------------

  [[nodiscard]] int num_classes() const { return num_classes_; }
  [[nodiscard]] float log_floor() const { return log_floor_; }

  // The class fusion (docs/architecture.md, Fusion) at the voxel `key` (depth 16): log P <- log P +
  // log_likelihood, normalised by log-sum-exp, each entry clamped from below at log_floor; a
  // never-observed voxel starts uniform. Only the first K entries of log_likelihood are read. A
  // pruned voxel is expanded first; inner nodes on the path are updated (and re-pruned) as
  // updateNode does. Returns false, changing nothing, when no voxel at `key` is in the map (update
  // its occupancy first) or the likelihood has no finite entry.
  [[nodiscard]] bool integrate_class_log_likelihood(const octomap::OcTreeKey& key,
                                                    const ClassArray& log_likelihood);

  // The batch writer of the fusion: applies every update in one depth-first walk, so each
  // inner node on the way is visited once (not once per voxel, as updateNode does), written
  // after its children (max-occupancy rule, class-aware pruning) in a single pass. Voxels
  // are created as needed; pruned leaves are expanded. `updates` must be sorted by morton
  // code with each voxel once (throws std::invalid_argument otherwise, changing nothing);
  // class_rows holds K floats per class_row index (log-likelihoods, as
  // integrate_class_log_likelihood takes). Equivalent to calling updateNode(key, log_odds)
  // and then integrate_class_log_likelihood for each update in turn (an update marked
  // kMissUnlessOccupied is skipped where the voxel is occupied).
  void apply_sorted_updates(std::span<const VoxelUpdate> updates,
                            std::span<const float> class_rows);

  // -- files --------------------------------------------------------------------------------

  // Binary .ot (OctoMap's AbstractOcTree::write format), written atomically.
  // Throws IoError naming `file`.
  void save(const std::filesystem::path& file) const;

  // Reads a file written by save(). Throws IoError naming `file` when it is missing,
  // unreadable, corrupt or truncated, holds another tree type, has K != expected_classes, or
  // a resolution outside [kMinResolution, kMaxResolution].
  [[nodiscard]] static std::unique_ptr<SemanticOcTree> load(const std::filesystem::path& file,
                                                            int expected_classes);

 protected:
  // OctoMap's factory registration: AbstractOcTree::read creates trees by type name from a
  // static prototype map, filled by one static object per tree type before main. The
  // project keeps no global mutable state (docs/architecture.md, Conventions); this is the one
  // exception, because OctoMap offers no other way to make AbstractOcTree::read (and tools such as
  // octovis) know this type. It is written once during static initialisation and only read
  // afterwards.
  class StaticMemberInitializer {
   public:
    StaticMemberInitializer();
    void ensure_linking() {}
  };
  static StaticMemberInitializer semantic_octree_member_init_;

 private:
  std::ostream& write_nodes(const SemanticOcTreeNode* node, std::ostream& s) const;
  // Returns false (and sets failbit) on a short stream, bad value or too-deep tree.
  bool read_nodes(SemanticOcTreeNode* node, unsigned depth, std::istream& s);
  // Returns false if the voxel is not in the map; recursion of integrate_class_log_likelihood.
  bool integrate_recurs(SemanticOcTreeNode* node, const octomap::OcTreeKey& key, unsigned depth,
                        const ClassArray& ll);
  void integrate_at_leaf(SemanticOcTreeNode& node, const ClassArray& ll) const;
  void integrate_at_leaf(SemanticOcTreeNode& node, const float* ll) const;
  void apply_recurs(SemanticOcTreeNode* node, bool just_created, unsigned depth,
                    const VoxelUpdate* begin, const VoxelUpdate* end, const float* class_rows);

  int num_classes_;
  float log_floor_;
};

}  // namespace semex
