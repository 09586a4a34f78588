#include "semex/planning/flight_distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace semex {

bool FlightDistanceField::free_at(const Eigen::Vector3i& c) {
  if (!grid_->in_grid(c)) return false;
  const std::size_t i = grid_->index(c);
  if (box_state_[i] == kUntested) {
    box_state_[i] = planner_->box_is_free(*grid_, grid_->centre_of(c)) ? kFree : kBlocked;
  }
  return box_state_[i] == kFree;
}

void FlightDistanceField::compute(const ExplorationGrid& grid, const NbvPlanner& planner,
                                  const Eigen::Vector3d& start) {
  grid_ = &grid;
  planner_ = &planner;
  start_ = start;
  const std::size_t n = grid.cell_count();
  distance_.assign(n, kUnreachable);
  parent_.assign(n, -1);
  box_state_.assign(n, kUntested);
  settled_ = 0;

  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  // The start joins the centres around its own cell by exactly checked straight edges.
  Eigen::Vector3i sc;
  if (!grid.cell_of(start, sc)) return;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i c = sc + Eigen::Vector3i(dx, dy, dz);
        if (!free_at(c)) continue;
        const Eigen::Vector3d centre = grid.centre_of(c);
        if (!planner.edge_is_free(grid, start, centre)) continue;
        const std::size_t i = grid.index(c);
        const auto d = static_cast<float>((centre - start).norm());
        if (d < distance_[i]) {
          distance_[i] = d;
          open.emplace(d, static_cast<std::uint32_t>(i));
        }
      }
    }
  }

  const double res = grid.resolution();
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > distance_[i]) continue;  // a stale entry
    ++settled_;
    const Eigen::Vector3i c = grid.cell_at(i);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Eigen::Vector3i m(dx, dy, dz);
          const Eigen::Vector3i to = c + m;
          if (!free_at(to)) continue;
          // A diagonal move needs the boxes at every corner of the cube it spans.
          bool clear = true;
          for (int corner = 1; corner < 7 && clear; ++corner) {
            const Eigen::Vector3i offset((corner & 1) ? m.x() : 0, (corner & 2) ? m.y() : 0,
                                         (corner & 4) ? m.z() : 0);
            if (offset == m || offset.isZero()) continue;
            clear = free_at(c + offset);
          }
          if (!clear) continue;
          const std::size_t j = grid.index(to);
          const auto nd =
              static_cast<float>(d + res * std::sqrt(static_cast<double>(m.squaredNorm())));
          if (nd < distance_[j]) {
            distance_[j] = nd;
            parent_[j] = static_cast<std::int32_t>(i);
            open.emplace(nd, static_cast<std::uint32_t>(j));
          }
        }
      }
    }
  }
}

std::vector<Eigen::Vector3d> FlightDistanceField::path_to(std::size_t cell) const {
  std::vector<Eigen::Vector3d> path;
  if (grid_ == nullptr || distance(cell) == kUnreachable) return path;
  for (std::int64_t i = static_cast<std::int64_t>(cell); i >= 0;
       i = parent_[static_cast<std::size_t>(i)]) {
    path.push_back(grid_->centre_of(grid_->cell_at(static_cast<std::size_t>(i))));
  }
  path.push_back(start_);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Eigen::Vector3d> shortcut_path(const ExplorationGrid& grid, const NbvPlanner& planner,
                                           const std::vector<Eigen::Vector3d>& path,
                                           std::size_t lookahead) {
  if (path.size() <= 2) return path;
  std::vector<Eigen::Vector3d> out{path.front()};
  std::size_t at = 0;
  while (at + 1 < path.size()) {
    // The farthest vertex within the lookahead that a straight free edge reaches; the next
    // vertex always qualifies (the graph's own edge).
    std::size_t next = at + 1;
    const std::size_t last = std::min(path.size() - 1, at + lookahead);
    for (std::size_t k = last; k > at + 1; --k) {
      if (planner.edge_is_free(grid, path[at], path[k])) {
        next = k;
        break;
      }
    }
    out.push_back(path[next]);
    at = next;
  }
  return out;
}

}  // namespace semex
