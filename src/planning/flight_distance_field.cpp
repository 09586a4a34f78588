#include "semex/planning/flight_distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace semex {

void FlightDistanceField::build_blocked_prefix() {
  const Eigen::Vector3i d = grid_->dims();
  const std::size_t px = static_cast<std::size_t>(d.x()) + 1;
  const std::size_t py = static_cast<std::size_t>(d.y()) + 1;
  blocked_prefix_.assign(px * py * (static_cast<std::size_t>(d.z()) + 1), 0);
  const bool unknown_blocks = planner_->config().unknown_is_obstacle;
  const auto at = [&](std::size_t x, std::size_t y, std::size_t z) -> std::uint32_t& {
    return blocked_prefix_[(z * py + y) * px + x];
  };
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      std::size_t i = grid_->index({0, y, z});
      for (int x = 0; x < d.x(); ++x, ++i) {
        const std::size_t X = x + 1, Y = y + 1, Z = z + 1;
        at(X, Y, Z) = (grid_->blocks_flight(i, unknown_blocks) ? 1u : 0u) + at(X - 1, Y, Z) +
                      at(X, Y - 1, Z) + at(X, Y, Z - 1) - at(X - 1, Y - 1, Z) -
                      at(X - 1, Y, Z - 1) - at(X, Y - 1, Z - 1) + at(X - 1, Y - 1, Z - 1);
      }
    }
  }
}

std::uint32_t FlightDistanceField::blocked_in(const Eigen::Vector3i& lo,
                                              const Eigen::Vector3i& hi) const {
  const Eigen::Vector3i d = grid_->dims();
  const std::size_t px = static_cast<std::size_t>(d.x()) + 1;
  const std::size_t py = static_cast<std::size_t>(d.y()) + 1;
  const auto at = [&](int x, int y, int z) {
    return blocked_prefix_[(static_cast<std::size_t>(z) * py + static_cast<std::size_t>(y)) * px +
                           static_cast<std::size_t>(x)];
  };
  const int x0 = lo.x(), y0 = lo.y(), z0 = lo.z();
  const int x1 = hi.x() + 1, y1 = hi.y() + 1, z1 = hi.z() + 1;
  // Unsigned wrap-around cancels: the sum is exact modulo 2^32 and never negative.
  return at(x1, y1, z1) - at(x0, y1, z1) - at(x1, y0, z1) - at(x1, y1, z0) + at(x0, y0, z1) +
         at(x0, y1, z0) + at(x1, y0, z0) - at(x0, y0, z0);
}

bool FlightDistanceField::box_is_free_at(const Eigen::Vector3i& c) const {
  if (grid_ == nullptr || !grid_->in_grid(c)) return false;
  const Eigen::Vector3d centre = grid_->centre_of(c);
  Eigen::Vector3i lo;
  Eigen::Vector3i hi;
  return planner_->sweep_cells(*grid_, centre, centre, lo, hi) && blocked_in(lo, hi) == 0;
}

bool FlightDistanceField::free_at(const Eigen::Vector3i& c) {
  if (!grid_->in_grid(c)) return false;
  const std::size_t i = grid_->index(c);
  if (box_state_[i] == kUntested) box_state_[i] = box_is_free_at(c) ? kFree : kBlocked;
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
  build_blocked_prefix();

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
