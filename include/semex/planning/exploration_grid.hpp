#pragma once
// The planner's view of the map: a dense grid over the workspace, one cell per map voxel,
// holding what the planner asks millions of times per plan (is it known, does it block
// sight, does it block flight, what is its gain), so the RRT's collision checks and view
// gains walk flat arrays instead of descending the octree for every voxel.
//
// It mirrors the semantic octree: rebuild() reads the whole tree, refresh() only the voxels
// one fusion wrote (MapFuser::last_applied_updates), which costs about a microsecond per
// voxel; the mapping stage calls it after each frame. Cells cover the voxels of the tree's
// key grid whose centres lie inside [min, max]; the default shipyard at 0.4 m holds 363 x
// 75 x 20 cells (24 bytes a cell with 5 classes: 13 MB).
//
// Thread safety: a plain value; writers (rebuild, refresh, mark_flown) must not overlap
// readers. The pipeline updates it under the map's lock.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "semex/mapping/semantic_octree.hpp"
#include "semex/planning/information_gain.hpp"

namespace semex {

class ExplorationGrid {
 public:
  // Throws std::invalid_argument for a box that is empty, not finite, outside the tree's
  // key range, or of more than 2^28 cells; for a resolution <= 0; or for an
  // occupied_threshold outside (0, 1).
  ExplorationGrid(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double resolution,
                  double occupied_threshold, VoxelGainModel model, int surface_radius);

  // Forgets everything (flown cells too) and reads every leaf of `tree` inside the grid.
  // Throws std::invalid_argument if the tree's resolution or class count differs.
  void rebuild(const SemanticOcTree& tree);
  // Re-reads the voxels in `updates` (Morton codes; those outside the grid are ignored).
  void refresh(const SemanticOcTree& tree, std::span<const VoxelUpdate> updates);
  // The vehicle's body (an axis-aligned box) has been here: its cells are free space for
  // flight, though the camera never sees them (closer than its minimum range). The mission
  // marks the collision box (the body at every yaw, a little more than the body), so the
  // box the planner checks at the vehicle's own pose is always flyable. A cell
  // the map knows as occupied (p >= occupied_threshold) still blocks flight.
  void mark_flown(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents);

  // -- geometry -----------------------------------------------------------------------------
  [[nodiscard]] const Eigen::Vector3i& dims() const { return dims_; }
  [[nodiscard]] std::size_t cell_count() const { return flags_.size(); }
  [[nodiscard]] double resolution() const { return resolution_; }
  // Lower corner of cell (0, 0, 0), on the tree's voxel boundaries.
  [[nodiscard]] const Eigen::Vector3d& origin() const { return origin_; }
  // False (cell untouched) for a point outside the grid or not finite.
  [[nodiscard]] bool cell_of(const Eigen::Vector3d& p, Eigen::Vector3i& cell) const;
  [[nodiscard]] Eigen::Vector3d centre_of(const Eigen::Vector3i& cell) const {
    return origin_ + (cell.cast<double>().array() + 0.5).matrix() * resolution_;
  }
  // The cells the box [lo, hi] (metres) overlaps, clipped to the grid; false when it
  // overlaps none. With whole_box, also false unless the box lies entirely on the grid.
  [[nodiscard]] bool overlapping_cells(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                       Eigen::Vector3i& c0, Eigen::Vector3i& c1,
                                       bool whole_box = false) const;
  [[nodiscard]] bool in_grid(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  // The cell of an index (the inverse of index()).
  [[nodiscard]] Eigen::Vector3i cell_at(std::size_t i) const {
    const auto nx = static_cast<std::size_t>(dims_.x());
    const auto ny = static_cast<std::size_t>(dims_.y());
    return {static_cast<int>(i % nx), static_cast<int>((i / nx) % ny),
            static_cast<int>(i / (nx * ny))};
  }
  [[nodiscard]] std::size_t index(const Eigen::Vector3i& c) const {
    return static_cast<std::size_t>(c.x()) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(c.y()) +
                static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(c.z()));
  }

  // -- cell state (index from index()) -------------------------------------------------------
  [[nodiscard]] bool known(std::size_t i) const { return (flags_[i] & kKnown) != 0; }
  // Occupied at the map's threshold: stops lines of sight.
  [[nodiscard]] bool blocks_sight(std::size_t i) const { return (flags_[i] & kOccupied) != 0; }
  // Flight: occupied at the map's threshold; more likely occupied than free (p > 0.5)
  // where the vehicle has not been; or unknown and never flown through when
  // unknown_is_obstacle. (A cell the body was in holds no solid obstacle: a p in (0.5,
  // P_occ) there is depth noise, and blocking it would trap the vehicle where it hovers.)
  [[nodiscard]] bool blocks_flight(std::size_t i, bool unknown_is_obstacle) const {
    const std::uint8_t f = flags_[i];
    if (f & kKnown) return (f & kOccupied) || ((f & kLikelyOccupied) && !(f & kFlown));
    return unknown_is_obstacle && !(f & kFlown);
  }
  // Information gain of the cell (unknown-voxel units).
  [[nodiscard]] float gain(std::size_t i) const { return gain_[i]; }
  [[nodiscard]] float log_odds(std::size_t i) const { return log_odds_[i]; }

  [[nodiscard]] std::size_t known_count() const { return known_count_; }
  [[nodiscard]] const VoxelGainModel& model() const { return model_; }

  // -- surfaces and frontier ----------------------------------------------------------------
  // The most likely class of a cell that is occupied and classified (a mapped surface), or
  // kNoSurface.
  static constexpr std::uint8_t kNoSurface = 0xff;
  [[nodiscard]] std::uint8_t surface_class(std::size_t i) const { return surface_class_[i]; }
  // The frontier: unknown cells with a known-free face neighbour (p < 0.5), the boundary
  // the camera can push into. Kept up to date by rebuild() and refresh(), in no particular
  // order (sort it where an order matters).
  [[nodiscard]] bool is_frontier(std::size_t i) const { return (flags_[i] & kFrontier) != 0; }
  [[nodiscard]] const std::vector<std::uint32_t>& frontier() const { return frontier_; }
  // The mapped surface a cell continues: of the surfaces within surface_radius cells (a cube
  // of 2r + 1 a side), the one whose class weighs most (class relevance K * w_c);
  // kNoSurface when none.
  [[nodiscard]] std::uint8_t adjacent_surface_class(const Eigen::Vector3i& cell) const;
  // K * w_c of adjacent_surface_class(cell); for a cell near no surface, 1 (indifferent) or,
  // when the model says so, the lowest class relevance.
  [[nodiscard]] double adjacent_surface_relevance(const Eigen::Vector3i& cell) const;

 private:
  static constexpr std::uint8_t kKnown = 1;
  static constexpr std::uint8_t kOccupied = 2;        // p >= occupied_threshold
  static constexpr std::uint8_t kLikelyOccupied = 4;  // p > 0.5
  static constexpr std::uint8_t kFlown = 8;
  static constexpr std::uint8_t kClassified = 16;  // classes observed
  static constexpr std::uint8_t kFrontier = 64;

  void reset();
  // Sets cell i from a node (nullptr: unknown), updating the surfaces and frontier around it.
  void set_cell(std::size_t i, const Eigen::Vector3i& cell, const SemanticOcTreeNode* node);
  // The gain of unknown cell i under semantic_frontier, from the surfaces around it.
  void update_unknown_frontier_gain(std::size_t i, const Eigen::Vector3i& cell);
  // Re-decides whether cell i is on the frontier, and adds it to or removes it from the list.
  void update_frontier(std::size_t i, const Eigen::Vector3i& cell);
  [[nodiscard]] bool known_free(std::size_t i) const {
    return (flags_[i] & (kKnown | kLikelyOccupied)) == kKnown;
  }

  Eigen::Vector3i dims_;
  Eigen::Vector3d origin_;
  double resolution_;
  float occupied_log_odds_;
  VoxelGainModel model_;
  int surface_radius_;
  int num_classes_;
  octomap::OcTreeKey key_min_;
  ClassArray uniform_{};  // the class distribution of a never-classified voxel
  std::size_t known_count_ = 0;
  std::vector<std::uint8_t> flags_;
  std::vector<float> log_odds_;
  std::vector<float> gain_;
  std::vector<double> class_relevance_;      // K * w_c per class
  std::vector<std::uint8_t> surface_class_;  // kNoSurface unless a classified surface
  // Per cell and class: the surfaces of that class within surface_radius (K per cell).
  std::vector<std::uint16_t> surface_count_;
  double open_relevance_ = 1.0;              // relevance of a cell near no surface
  std::vector<std::uint32_t> frontier_;      // the frontier cells' indices
  std::vector<std::int32_t> frontier_slot_;  // each cell's place in frontier_, -1 if none
};

}  // namespace semex
