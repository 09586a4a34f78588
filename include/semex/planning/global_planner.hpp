#pragma once
// Global re-positioning: the way out when the local tree around the vehicle finds no view
// worth flying to. The frontier (ExplorationGrid::frontier) is grouped into cubes of
// global.cluster_size; each cluster offers candidate viewpoints around its centroid (the
// standoffs, bearings and heights of GlobalPlannerConfig, on cell centres, looking at it);
// the flight distance to each comes from one Dijkstra over the mapped free space
// (FlightDistanceField). Clusters are ranked by their summed gain discounted by the
// distance to their nearest viewpoint; a round scores the viewpoints of the next
// clusters_per_round of them by view gain * exp(-distance_lambda * distance), and the best
// whose view gain exceeds planner.gain_threshold is the goal. No such viewpoint in any
// cluster: nothing reachable is left to see, and exploration is complete.
//
// Clusters whose every viewpoint fell short are remembered with their gain and viewpoint
// count and skipped until either changes, so the frontier that no pose can see (above the
// bounds, inside solids) is scored once, not at every global plan. Goals reached or
// abandoned global.max_failures times are set aside with everything within a metre.
//
// Thread safety: one planner per thread; plan() parallelises the view gains (oneTBB) and
// is deterministic.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "semex/core/waypoint.hpp"
#include "semex/planning/exploration_grid.hpp"
#include "semex/planning/flight_distance_field.hpp"
#include "semex/planning/nbv_planner.hpp"

namespace semex {

struct FrontierCluster {
  std::array<int, 3> bin{};  // floor(cell / cells per cluster edge) per axis
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mean of its cells' centres
  std::size_t cells = 0;
  double gain = 0.0;  // sum of its cells' gains (the class relevance is in them)
};

// The frontier in cubes of `cluster_size` metres, ordered by bin. Deterministic whatever
// the order of grid.frontier().
[[nodiscard]] std::vector<FrontierCluster> cluster_frontier(const ExplorationGrid& grid,
                                                            double cluster_size);

struct GlobalPlan {
  bool found = false;
  Waypoint goal;
  // The flight to the goal: the legs of the shortcut Dijkstra path, vehicle excluded, the
  // goal last; each intermediate waypoint faces along its leg.
  std::vector<Waypoint> path;
  double view_gain = 0.0;      // of the goal
  double path_length = 0.0;    // m, of `path`
  std::size_t clusters = 0;    // frontier clusters
  std::size_t candidates = 0;  // reachable viewpoints of the clusters scored
  std::size_t evaluated = 0;   // view gains computed
  std::size_t settled = 0;     // cells the Dijkstra settled
  std::int64_t total_ns = 0;
  std::int64_t distance_ns = 0;  // of total_ns, the flight distances (Dijkstra)
  std::int64_t gain_ns = 0;      // of total_ns, the candidates' view gains
};

class GlobalPlanner {
 public:
  // `local` supplies the configuration, the frustum and the collision checks; it must
  // outlive this planner.
  explicit GlobalPlanner(const NbvPlanner& local) : local_(local) {}

  [[nodiscard]] GlobalPlan plan(const ExplorationGrid& grid, const Eigen::Vector3d& position);
  // The goal was reached, or its flight was abandoned: counts towards setting it aside.
  void count_use(const Eigen::Vector3d& goal);
  [[nodiscard]] bool set_aside(const Eigen::Vector3d& p) const;

 private:
  struct Candidate {
    Eigen::Vector3d position;
    double yaw = 0.0;
    std::size_t cell = 0;
    float distance = 0.0f;
    double view_gain = 0.0;
  };
  struct Dud {
    double gain = 0.0;
    std::size_t candidates = 0;
  };
  [[nodiscard]] std::vector<Candidate> candidates_of(const ExplorationGrid& grid,
                                                     const FrontierCluster& cluster) const;

  const NbvPlanner& local_;
  FlightDistanceField field_;
  std::vector<std::pair<Eigen::Vector3d, int>> uses_;
  std::map<std::array<int, 3>, Dud> duds_;
};

}  // namespace semex
