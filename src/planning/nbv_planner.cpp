#include "semex/planning/nbv_planner.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "semex/core/collision_box.hpp"
#include "semex/core/errors.hpp"
#include "semex/core/ns_since.hpp"

// nanoflann 1.4 leaves KDTreeBaseClass::root_bbox unset until the first build, which GCC 12
// reports (from inside the header) when the dynamic index is instantiated; it is written
// before any read. Clang has no such warning (and would warn of the unknown option).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace semex {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kPlanned:
      return "planned";
    case PlanStatus::kDone:
      return "done";
    case PlanStatus::kStuck:
      return "stuck";
  }
  return "stuck";
}

namespace {

using Clock = std::chrono::steady_clock;

// nanoflann's view of the tree's node positions.
struct NodeCloud {
  const std::vector<PlannerNode>* nodes;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return nodes->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*nodes)[i].position[static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};

using NodeIndex =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, NodeCloud>,
                                               NodeCloud, 3, std::size_t>;

// Samples per node grown at most: when nearly every sample collides (a cramped or unknown
// neighbourhood), growth gives up after this many samples per allowed node.
constexpr std::size_t kSamplesPerNode = 20;

}  // namespace

NbvPlanner::NbvPlanner(PlannerConfig config, ViewFrustum frustum, Eigen::Vector3d body_half_extents,
                       std::uint64_t seed)
    : config_(std::move(config)), frustum_(frustum), rng_(seed) {
  config_.validate();
  if (!body_half_extents.allFinite() || (body_half_extents.array() < 0.0).any()) {
    throw InvalidField("body_half_extents", "must be finite and >= 0");
  }
  check_half_ = collision_half_extents(body_half_extents, config_.safety_margin);
}

bool NbvPlanner::box_is_free(const ExplorationGrid& grid, const Eigen::Vector3d& centre) const {
  return sweep_is_free(grid, centre, centre);
}

bool NbvPlanner::sweep_cells(const ExplorationGrid& grid, const Eigen::Vector3d& p,
                             const Eigen::Vector3d& q, Eigen::Vector3i& lo,
                             Eigen::Vector3i& hi) const {
  for (const Eigen::Vector3d* centre : {&p, &q}) {
    if (!centre->allFinite() || (centre->array() < config_.bounds_min.array()).any() ||
        (centre->array() > config_.bounds_max.array()).any()) {
      return false;
    }
  }
  // The cells of the box spanning the vehicle's box at both ends, which holds the swept
  // volume (and, on a diagonal, corners the sweep never reaches). The box must lie on the
  // grid: beyond it nothing is known.
  return grid.overlapping_cells(p.cwiseMin(q) - check_half_, p.cwiseMax(q) + check_half_, lo, hi,
                                /*whole_box=*/true);
}

bool NbvPlanner::sweep_is_free(const ExplorationGrid& grid, const Eigen::Vector3d& p,
                               const Eigen::Vector3d& q) const {
  // The bounds hold the vehicle's centre; its box must lie on the grid (checked below).
  Eigen::Vector3i c0;
  Eigen::Vector3i c1;
  if (!sweep_cells(grid, p, q, c0, c1)) return false;
  // A blocking candidate is hit when the centre's segment p -> q crosses the cell grown by
  // the box's half sizes (slab test): exact, so the corners do not block. At p == q it is
  // every candidate, as for one box.
  const Eigen::Vector3d d = q - p;
  const double res = grid.resolution();
  const auto swept_into = [&](int x, int y, int z) {
    const Eigen::Vector3d cell_lo = grid.origin() + res * Eigen::Vector3d(x, y, z) - check_half_;
    double t0 = 0.0;
    double t1 = 1.0;
    for (int a = 0; a < 3; ++a) {
      const double lo = cell_lo[a];
      const double hi = cell_lo[a] + res + 2.0 * check_half_[a];
      if (d[a] == 0.0) {
        if (p[a] < lo || p[a] > hi) return false;
        continue;
      }
      const double ta = (lo - p[a]) / d[a];
      const double tb = (hi - p[a]) / d[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
      if (t0 > t1) return false;
    }
    return true;
  };
  const bool unknown_blocks = config_.unknown_is_obstacle;
  for (int z = c0.z(); z <= c1.z(); ++z) {
    for (int y = c0.y(); y <= c1.y(); ++y) {
      std::size_t i = grid.index({c0.x(), y, z});
      for (int x = c0.x(); x <= c1.x(); ++x, ++i) {
        if (grid.blocks_flight(i, unknown_blocks) && swept_into(x, y, z)) return false;
      }
    }
  }
  return true;
}

bool NbvPlanner::edge_is_free(const ExplorationGrid& grid, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) const {
  // Steps of at most half the smaller of a cell and the box's thinnest side, each checked
  // for the volume the box sweeps (sweep_is_free), so a step's candidate cells stay few.
  // Boxes at the step ends alone leave gaps at their corners on a diagonal (2.6 % of random
  // edges into an occupied cell passed that way, by up to 4.8 cm).
  const double spacing = 0.5 * std::min(grid.resolution(), 2.0 * check_half_.minCoeff());
  const double length = (b - a).norm();
  if (!std::isfinite(length)) return false;
  const int steps = std::max(1, static_cast<int>(std::ceil(length / std::max(spacing, 1e-3))));
  Eigen::Vector3d from = a;
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Vector3d to = i == steps ? b : a + (b - a) * (static_cast<double>(i) / steps);
    if (!sweep_is_free(grid, from, to)) return false;
    from = to;
  }
  return true;
}

Eigen::Vector3d NbvPlanner::sample(const Eigen::Vector3d& root) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Three draws in a fixed order (z, y, x: the order GCC evaluated the constructor's
  // arguments in, so the trees of every documented run stay as they were). Inside one call
  // the order is unspecified, and Clang's differed: one seed, two trees.
  const auto draw = [&] {
    const double z = unit(rng_);
    const double y = unit(rng_);
    const double x = unit(rng_);
    return Eigen::Array3d(x, y, z);
  };
  if (config_.sample_radius <= 0.0) {
    return config_.bounds_min.array() + (config_.bounds_max - config_.bounds_min).array() * draw();
  }
  // Uniform in the ball (rejection from its cube), kept inside the bounds by clamping.
  Eigen::Vector3d d;
  do {
    d = draw().matrix() * 2.0 - Eigen::Vector3d::Ones();
  } while (d.squaredNorm() > 1.0);
  return (root + d * config_.sample_radius)
      .cwiseMax(config_.bounds_min)
      .cwiseMin(config_.bounds_max);
}

double NbvPlanner::random_yaw() {
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  return yaw(rng_);
}

PlanResult NbvPlanner::plan(const ExplorationGrid& grid, const Eigen::Vector3d& position,
                            double yaw) {
  const auto t0 = Clock::now();
  PlanResult result;
  std::vector<PlannerNode>& nodes = result.tree;
  nodes.reserve(static_cast<std::size_t>(config_.max_nodes) + kept_branch_.size() + 1);
  nodes.push_back({position, yaw, -1, 0.0, 0.0, 0.0});

  NodeCloud cloud{&nodes};
  NodeIndex index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10),
                  static_cast<std::size_t>(config_.max_nodes) + kept_branch_.size() + 2);

  // best_sector: grown nodes get their yaw when their gain is evaluated; the seeded ones
  // (indices 1 .. seeded) keep the yaw of the last plan.
  const bool best_sector = config_.yaw_mode == YawMode::kBestSector;
  auto add_node = [&](const Eigen::Vector3d& p, double node_yaw_value, int parent) {
    const double cost = nodes[static_cast<std::size_t>(parent)].cost +
                        (p - nodes[static_cast<std::size_t>(parent)].position).norm();
    nodes.push_back({p, node_yaw_value, parent, cost, 0.0, 0.0});
    index.addPoints(nodes.size() - 1, nodes.size() - 1);
  };

  // 1. The kept branch, re-checked against the new map.
  for (const Waypoint& w : kept_branch_) {
    const int parent = static_cast<int>(nodes.size()) - 1;
    // The vehicle may have stopped short of the last plan's first node (a flight that timed
    // out): an edge longer than the extension range is not an RRT edge any more.
    if ((w.position - nodes.back().position).norm() > config_.extension_range + 1e-9 ||
        !edge_is_free(grid, nodes.back().position, w.position)) {
      break;
    }
    add_node(w.position, w.yaw, parent);
    ++result.seeded;
  }
  kept_branch_.clear();

  // 2. Growth in rounds, gains evaluated in parallel after each round.
  std::size_t evaluated = 1;  // the root's view is what the vehicle sees already: gain 0
  const std::size_t max_nodes = static_cast<std::size_t>(config_.max_nodes) + result.seeded + 1;
  const std::size_t max_samples = kSamplesPerNode * static_cast<std::size_t>(config_.max_nodes);
  std::int64_t gain_ns = 0;
  auto evaluate_new = [&] {
    const auto tg = Clock::now();
    const std::size_t first = evaluated;
    tbb::parallel_for(first, nodes.size(), [&](std::size_t i) {
      PlannerNode& n = nodes[i];
      if (best_sector && i > result.seeded)
        n.yaw = best_view_yaw(grid, frustum_, n.position, config_.yaw_sectors);
      n.view_gain = view_gain(grid, frustum_, n.position, n.yaw).gain;
    });
    evaluated = nodes.size();
    gain_ns += ns_since(tg);
  };
  auto max_view_gain = [&] {
    double m = 0.0;
    for (std::size_t i = 1; i < nodes.size(); ++i) m = std::max(m, nodes[i].view_gain);
    return m;
  };

  evaluate_new();
  std::size_t round_target = std::min(max_nodes, nodes.size() + config_.initial_nodes);
  while (true) {
    while (nodes.size() < round_target && result.samples < max_samples) {
      ++result.samples;
      const Eigen::Vector3d s = sample(position);
      std::size_t nearest = 0;
      double dist2 = 0.0;
      nanoflann::KNNResultSet<double, std::size_t> knn(1);
      knn.init(&nearest, &dist2);
      index.findNeighbors(knn, s.data(), nanoflann::SearchParams());
      const Eigen::Vector3d& from = nodes[nearest].position;
      Eigen::Vector3d to = s;
      const double d = std::sqrt(dist2);
      if (d > config_.extension_range) to = from + (s - from) * (config_.extension_range / d);
      if (d < 1e-6 || !edge_is_free(grid, from, to)) continue;
      add_node(to, best_sector ? 0.0 : random_yaw(), static_cast<int>(nearest));
    }
    evaluate_new();
    const bool enough = max_view_gain() > config_.gain_threshold;
    if (enough || nodes.size() >= max_nodes || result.samples >= max_samples) break;
    round_target = std::min(max_nodes, nodes.size() + config_.initial_nodes);
  }

  // 3. Discounted branch gains (parents precede children) and the best node.
  std::size_t best = 0;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    PlannerNode& n = nodes[i];
    n.gain = nodes[static_cast<std::size_t>(n.parent)].gain +
             n.view_gain * std::exp(-config_.degressive_lambda * n.cost);
    if (n.gain > nodes[best].gain) best = i;
  }
  result.nodes = nodes.size();
  result.max_view_gain = max_view_gain();
  result.gain_ns = gain_ns;
  // "Done" needs a full-grown tree: when the samples ran out first (nearly every sample
  // collided: a cramped spot), low gains say nothing about the rest of the map.
  const bool full_grown = nodes.size() >= max_nodes;
  if (nodes.size() == 1 || (best == 0 && !full_grown)) {
    result.status = PlanStatus::kStuck;
  } else if (best == 0 || (result.max_view_gain <= config_.gain_threshold && full_grown)) {
    result.status = PlanStatus::kDone;
  } else {
    result.status = PlanStatus::kPlanned;
    std::vector<std::size_t> chain;
    for (std::size_t i = best; i != 0; i = static_cast<std::size_t>(nodes[i].parent)) {
      chain.push_back(i);
    }
    std::reverse(chain.begin(), chain.end());
    for (std::size_t i : chain) result.branch.push_back({nodes[i].position, nodes[i].yaw});
    if (config_.yaw_mode == YawMode::kBestNext) {
      Waypoint& first = result.branch.front();
      first.yaw = best_view_yaw(grid, frustum_, first.position, config_.yaw_sectors);
      nodes[chain.front()].yaw = first.yaw;
      nodes[chain.front()].view_gain = view_gain(grid, frustum_, first.position, first.yaw).gain;
    }
    result.next = result.branch.front();
    result.next_view_gain = nodes[chain.front()].view_gain;
    result.best_gain = nodes[best].gain;
    kept_branch_.assign(result.branch.begin() + 1, result.branch.end());
  }
  result.total_ns = ns_since(t0);
  return result;
}

}  // namespace semex
