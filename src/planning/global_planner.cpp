#include "semex/planning/global_planner.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "semex/core/ns_since.hpp"
#include "semex/planning/view_gain.hpp"

namespace semex {

std::vector<FrontierCluster> cluster_frontier(const ExplorationGrid& grid, double cluster_size) {
  const int per_edge = std::max(1, static_cast<int>(std::lround(cluster_size / grid.resolution())));
  // In index order, so each bin's sums are added in one order whatever the frontier's.
  std::vector<std::uint32_t> cells = grid.frontier();
  std::sort(cells.begin(), cells.end());
  struct Sum {
    Eigen::Vector3d centre_sum = Eigen::Vector3d::Zero();
    std::size_t cells = 0;
    double gain = 0.0;
  };
  std::map<std::array<int, 3>, Sum> bins;
  for (std::uint32_t i : cells) {
    const Eigen::Vector3i c = grid.cell_at(i);
    Sum& s = bins[{c.x() / per_edge, c.y() / per_edge, c.z() / per_edge}];
    s.centre_sum += grid.centre_of(c);
    ++s.cells;
    s.gain += grid.gain(i);
  }
  std::vector<FrontierCluster> out;
  out.reserve(bins.size());
  for (const auto& [bin, s] : bins) {
    out.push_back({bin, s.centre_sum / static_cast<double>(s.cells), s.cells, s.gain});
  }
  return out;
}

void GlobalPlanner::count_use(const Eigen::Vector3d& goal) {
  for (auto& [p, n] : uses_) {
    if ((p - goal).norm() < 1e-6) {
      ++n;
      return;
    }
  }
  uses_.emplace_back(goal, 1);
}

bool GlobalPlanner::set_aside(const Eigen::Vector3d& p) const {
  const int limit = local_.config().global.max_failures;
  return std::any_of(uses_.begin(), uses_.end(), [&](const auto& u) {
    return u.second >= limit && (u.first - p).norm() <= 1.0;
  });
}

std::vector<GlobalPlanner::Candidate> GlobalPlanner::candidates_of(
    const ExplorationGrid& grid, const FrontierCluster& cluster) const {
  const PlannerConfig& pc = local_.config();
  const GlobalPlannerConfig& g = pc.global;
  std::vector<Candidate> out;
  for (double standoff : g.standoffs) {
    for (int k = 0; k < g.azimuths; ++k) {
      const double bearing = 2.0 * std::numbers::pi * k / g.azimuths;
      for (double dz : g.height_offsets) {
        Eigen::Vector3d q = cluster.centroid + Eigen::Vector3d(standoff * std::cos(bearing),
                                                               standoff * std::sin(bearing), dz);
        q.z() = std::clamp(q.z(), pc.bounds_min.z(), pc.bounds_max.z());
        Eigen::Vector3i c;
        if (!grid.cell_of(q, c)) continue;
        const std::size_t i = grid.index(c);
        const float d = field_.distance(i);
        if (d == FlightDistanceField::kUnreachable) continue;
        const Eigen::Vector3d centre = grid.centre_of(c);
        if (set_aside(centre)) continue;
        if (std::any_of(out.begin(), out.end(), [&](const Candidate& o) { return o.cell == i; })) {
          continue;
        }
        const Eigen::Vector3d look = cluster.centroid - centre;
        out.push_back({centre, std::atan2(look.y(), look.x()), i, d, 0.0});
      }
    }
  }
  return out;
}

GlobalPlan GlobalPlanner::plan(const ExplorationGrid& grid, const Eigen::Vector3d& position) {
  const auto t0 = std::chrono::steady_clock::now();
  const PlannerConfig& pc = local_.config();
  const GlobalPlannerConfig& g = pc.global;
  GlobalPlan result;
  const std::vector<FrontierCluster> clusters = cluster_frontier(grid, g.cluster_size);
  result.clusters = clusters.size();
  if (clusters.empty()) {
    result.total_ns = ns_since(t0);
    return result;
  }
  const auto t_field = std::chrono::steady_clock::now();
  field_.compute(grid, local_, position);
  result.distance_ns = ns_since(t_field);
  result.settled = field_.settled();

  // Rank the clusters by their gain discounted to their nearest reachable viewpoint.
  struct Ranked {
    std::size_t cluster;
    double score;
    std::vector<Candidate> candidates;
  };
  std::vector<Ranked> ranked;
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    std::vector<Candidate> cands = candidates_of(grid, clusters[c]);
    if (cands.empty()) continue;
    const auto dud = duds_.find(clusters[c].bin);
    if (dud != duds_.end() && dud->second.candidates == cands.size() &&
        std::fabs(dud->second.gain - clusters[c].gain) <= 1e-6 * std::max(1.0, clusters[c].gain)) {
      continue;
    }
    float nearest = FlightDistanceField::kUnreachable;
    for (const Candidate& k : cands) nearest = std::min(nearest, k.distance);
    ranked.push_back(
        {c, clusters[c].gain * std::exp(-g.distance_lambda * nearest), std::move(cands)});
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Ranked& a, const Ranked& b) { return a.score > b.score; });

  const ViewFrustum& frustum = local_.frustum();
  const Candidate* best = nullptr;
  double best_utility = 0.0;
  const auto round = static_cast<std::size_t>(g.clusters_per_round);
  for (std::size_t first = 0; first < ranked.size() && best == nullptr; first += round) {
    const std::size_t last = std::min(ranked.size(), first + round);
    std::vector<Candidate*> batch;
    for (std::size_t r = first; r < last; ++r) {
      for (Candidate& k : ranked[r].candidates) batch.push_back(&k);
    }
    result.candidates += batch.size();
    const auto t_gain = std::chrono::steady_clock::now();
    tbb::parallel_for(std::size_t{0}, batch.size(), [&](std::size_t i) {
      batch[i]->view_gain = view_gain(grid, frustum, batch[i]->position, batch[i]->yaw).gain;
    });
    result.gain_ns += ns_since(t_gain);
    result.evaluated += batch.size();
    for (std::size_t r = first; r < last; ++r) {
      bool any = false;
      for (const Candidate& k : ranked[r].candidates) {
        if (k.view_gain <= pc.gain_threshold) continue;
        any = true;
        const double utility = k.view_gain * std::exp(-g.distance_lambda * k.distance);
        if (utility > best_utility) {
          best_utility = utility;
          best = &k;
        }
      }
      const FrontierCluster& cl = clusters[ranked[r].cluster];
      if (!any) duds_[cl.bin] = {cl.gain, ranked[r].candidates.size()};
    }
  }
  if (best != nullptr) {
    const std::vector<Eigen::Vector3d> path =
        shortcut_path(grid, local_, field_.path_to(best->cell));
    result.found = true;
    result.goal = {best->position, best->yaw};
    result.view_gain = best->view_gain;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector3d leg = path[i] - path[i - 1];
      result.path_length += leg.norm();
      const bool last = i + 1 == path.size();
      result.path.push_back({path[i], last ? best->yaw : std::atan2(leg.y(), leg.x())});
    }
    if (result.path.empty()) result.path.push_back(result.goal);  // already at the goal
  }
  result.total_ns = ns_since(t0);
  return result;
}

}  // namespace semex
