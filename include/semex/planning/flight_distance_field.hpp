#pragma once
// Shortest flights through the mapped free space: Dijkstra over the centres of the grid's
// cells, from the vehicle's position, for the global re-positioning step.
//
// A cell centre is a node when the vehicle's collision box centred there is free
// (NbvPlanner::box_is_free: inside the bounds, on the grid, no cell that blocks flight).
// Nodes connect to their 26 neighbours. A move is free when the boxes centred at every
// corner of the cube of cells it spans are free: along each axis a step between
// neighbouring centres sweeps exactly the cells its two end boxes overlap (the swept
// interval is contiguous and starts and ends in theirs), so over the three axes the sweep
// overlaps only cells of the corner boxes (conservative: the corners are not cut). The
// vehicle's own position joins the graph through straight,
// exactly checked edges (NbvPlanner::edge_is_free) to the centres around it.
//
// Deterministic: ties in the queue break on the cell index. Box tests are made lazily and
// cached for one compute(); each is one lookup in a summed-volume table of the cells that
// block flight, built once per compute(), and answers exactly as NbvPlanner::box_is_free
// does for a box centred on a cell (the cells the box overlaps, none blocking).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/nbv_planner.hpp"

namespace semex {

class FlightDistanceField {
 public:
  static constexpr float kUnreachable = std::numeric_limits<float>::infinity();

  // Flight distances (m, along the graph's edges) from `start` to every reachable cell
  // centre. Reuses its buffers between calls.
  void compute(const ExplorationGrid& grid, const NbvPlanner& planner,
               const Eigen::Vector3d& start);

  // kUnreachable for a cell the last compute() did not reach (or an index off its grid).
  [[nodiscard]] float distance(std::size_t cell) const {
    return cell < distance_.size() ? distance_[cell] : kUnreachable;
  }
  // The graph's path start -> the cell's centre (start first); empty when unreachable.
  [[nodiscard]] std::vector<Eigen::Vector3d> path_to(std::size_t cell) const;
  [[nodiscard]] std::size_t settled() const { return settled_; }
  // Whether the vehicle's box centred on cell c is free on the grid of the last compute()
  // (NbvPlanner::box_is_free at the cell's centre); false off the grid or before compute().
  [[nodiscard]] bool box_is_free_at(const Eigen::Vector3i& c) const;

 private:
  enum : std::int8_t { kUntested = 0, kFree = 1, kBlocked = 2 };
  [[nodiscard]] bool free_at(const Eigen::Vector3i& c);

  const ExplorationGrid* grid_ = nullptr;
  const NbvPlanner* planner_ = nullptr;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  std::vector<float> distance_;
  std::vector<std::int32_t> parent_;  // -1: reached straight from the start
  std::vector<std::int8_t> box_state_;
  // Blocking cells in [0, x) x [0, y) x [0, z), (dims + 1) per axis.
  std::vector<std::uint32_t> blocked_prefix_;
  std::size_t settled_ = 0;

  void build_blocked_prefix();
  [[nodiscard]] std::uint32_t blocked_in(const Eigen::Vector3i& lo,
                                         const Eigen::Vector3i& hi) const;
};

// The polyline `path` with every vertex dropped that a straight, free edge can skip
// (greedy, looking at most `lookahead` vertices ahead): fewer, longer legs, each checked
// with NbvPlanner::edge_is_free.
[[nodiscard]] std::vector<Eigen::Vector3d> shortcut_path(const ExplorationGrid& grid,
                                                         const NbvPlanner& planner,
                                                         const std::vector<Eigen::Vector3d>& path,
                                                         std::size_t lookahead = 40);

}  // namespace semex
