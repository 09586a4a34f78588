#include "semex/planning/exploration_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "semex/mapping/map_statistics.hpp"
#include "semex/mapping/sensor_model.hpp"
#include "semex/mapping/voxel_key.hpp"

namespace semex {

namespace {

constexpr std::size_t kMaxCells = std::size_t{1} << 28;

}  // namespace

ExplorationGrid::ExplorationGrid(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                 double resolution, double occupied_threshold, VoxelGainModel model,
                                 int surface_radius)
    : resolution_(resolution),
      occupied_log_odds_(semex::log_odds(occupied_threshold)),
      model_(std::move(model)),
      surface_radius_(surface_radius),
      num_classes_(model_.num_classes()) {
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw std::invalid_argument("ExplorationGrid: resolution must be > 0");
  }
  if (!(occupied_threshold > 0.0 && occupied_threshold < 1.0)) {
    throw std::invalid_argument("ExplorationGrid: occupied_threshold must be in (0, 1)");
  }
  if (surface_radius < 0 || surface_radius > 8) {
    throw std::invalid_argument("ExplorationGrid: surface_radius must be in [0, 8]");
  }
  if (!min.allFinite() || !max.allFinite() || !(max.array() > min.array()).all()) {
    throw std::invalid_argument("ExplorationGrid: the box must be finite and not empty");
  }
  // Cells: the voxels of the tree's key grid (centre (key - 32768 + 0.5) * resolution)
  // whose centres lie in [min, max].
  std::size_t cells = 1;
  for (int a = 0; a < 3; ++a) {
    const double first = std::ceil(min[a] / resolution - 0.5);
    const double last = std::floor(max[a] / resolution - 0.5);
    if (!(first >= -kKeyOffset && last < kKeyOffset)) {
      throw std::invalid_argument("ExplorationGrid: the box lies outside the map's key range");
    }
    if (last < first) throw std::invalid_argument("ExplorationGrid: box smaller than a voxel");
    key_min_[a] = static_cast<octomap::key_type>(static_cast<int>(first) + kKeyOffset);
    dims_[a] = static_cast<int>(last - first) + 1;
    origin_[a] = first * resolution;
    cells *= static_cast<std::size_t>(dims_[a]);
  }
  if (cells > kMaxCells) {
    throw std::invalid_argument("ExplorationGrid: " + std::to_string(cells) +
                                " cells is more than the 2^28 allowed");
  }
  std::fill_n(uniform_.begin(), num_classes_, 1.0f / static_cast<float>(num_classes_));
  flags_.resize(cells);
  log_odds_.resize(cells);
  gain_.resize(cells);
  for (double w : model_.weights()) class_relevance_.push_back(num_classes_ * w);
  surface_class_.resize(cells);
  surface_count_.resize(cells * static_cast<std::size_t>(num_classes_));
  frontier_slot_.resize(cells);
  open_relevance_ = 1.0;
  if (model_.kind() == GainKind::kSemanticFrontier) {
    open_relevance_ = *std::min_element(class_relevance_.begin(), class_relevance_.end());
  }
  reset();
}

void ExplorationGrid::reset() {
  std::fill(flags_.begin(), flags_.end(), std::uint8_t{0});
  std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
  // An unknown cell near no surface: indifferent (1), or semantic_frontier's open relevance.
  const double open = model_.kind() == GainKind::kSemanticFrontier ? open_relevance_ : 1.0;
  std::fill(gain_.begin(), gain_.end(), static_cast<float>(model_.unknown_voxel_gain(open)));
  std::fill(surface_class_.begin(), surface_class_.end(), kNoSurface);
  std::fill(surface_count_.begin(), surface_count_.end(), std::uint16_t{0});
  std::fill(frontier_slot_.begin(), frontier_slot_.end(), -1);
  frontier_.clear();
  known_count_ = 0;
}

std::uint8_t ExplorationGrid::adjacent_surface_class(const Eigen::Vector3i& cell) const {
  const std::uint16_t* counts =
      &surface_count_[index(cell) * static_cast<std::size_t>(num_classes_)];
  std::uint8_t best = kNoSurface;
  for (int k = 0; k < num_classes_; ++k) {
    // Lower class ids win ties (the strict >).
    if (counts[k] > 0 && (best == kNoSurface || class_relevance_[k] > class_relevance_[best])) {
      best = static_cast<std::uint8_t>(k);
    }
  }
  return best;
}

double ExplorationGrid::adjacent_surface_relevance(const Eigen::Vector3i& cell) const {
  const std::uint8_t c = adjacent_surface_class(cell);
  return c == kNoSurface ? open_relevance_ : class_relevance_[c];
}

void ExplorationGrid::update_unknown_frontier_gain(std::size_t i, const Eigen::Vector3i& cell) {
  gain_[i] = static_cast<float>(model_.unknown_voxel_gain(adjacent_surface_relevance(cell)));
}

void ExplorationGrid::update_frontier(std::size_t i, const Eigen::Vector3i& cell) {
  bool frontier = false;
  if (!(flags_[i] & kKnown)) {
    for (int a = 0; a < 3 && !frontier; ++a) {
      for (int s = -1; s <= 1 && !frontier; s += 2) {
        Eigen::Vector3i n = cell;
        n[a] += s;
        frontier = in_grid(n) && known_free(index(n));
      }
    }
  }
  if (frontier == ((flags_[i] & kFrontier) != 0)) return;
  if (frontier) {
    flags_[i] |= kFrontier;
    frontier_slot_[i] = static_cast<std::int32_t>(frontier_.size());
    frontier_.push_back(static_cast<std::uint32_t>(i));
  } else {
    flags_[i] &= static_cast<std::uint8_t>(~kFrontier);
    const auto slot = static_cast<std::size_t>(frontier_slot_[i]);
    const std::uint32_t moved = frontier_.back();
    frontier_[slot] = moved;
    frontier_slot_[moved] = static_cast<std::int32_t>(slot);
    frontier_.pop_back();
    frontier_slot_[i] = -1;
  }
}

bool ExplorationGrid::cell_of(const Eigen::Vector3d& p, Eigen::Vector3i& cell) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    const double s = (p[a] - origin_[a]) / resolution_;
    if (!(s >= 0.0 && s < static_cast<double>(dims_[a]))) return false;
    c[a] = static_cast<int>(s);
  }
  cell = c;
  return true;
}

void ExplorationGrid::set_cell(std::size_t i, const Eigen::Vector3i& cell,
                               const SemanticOcTreeNode* node) {
  const std::uint8_t old_flags = flags_[i];
  std::uint8_t f = old_flags & (kFlown | kFrontier);
  ClassArray probs{};
  if (node != nullptr) {
    const float lo = node->getLogOdds();
    log_odds_[i] = lo;
    f |= kKnown;
    if (lo >= occupied_log_odds_) f |= kOccupied;
    if (lo > 0.0f) f |= kLikelyOccupied;
    if (node->observed()) f |= kClassified;
    probs = node->probabilities(num_classes_);
  } else {
    log_odds_[i] = 0.0f;
  }
  flags_[i] = f;
  if ((old_flags & kKnown) != (f & kKnown)) {
    known_count_ = (f & kKnown) ? known_count_ + 1 : known_count_ - 1;
  }

  // A classified surface: its most likely class, which the unknown cells around it take as
  // their relevance under semantic_frontier.
  std::uint8_t surface = kNoSurface;
  if ((f & kOccupied) && (f & kClassified)) {
    surface = static_cast<std::uint8_t>(
        std::max_element(probs.begin(), probs.begin() + num_classes_) - probs.begin());
  }
  const bool frontier_gain = model_.kind() == GainKind::kSemanticFrontier;
  if (surface != surface_class_[i]) {
    const std::uint8_t before = surface_class_[i];
    surface_class_[i] = surface;
    const int r = surface_radius_;
    const Eigen::Vector3i lo = (cell.array() - r).max(0);
    const Eigen::Vector3i hi = (cell.array() + r).min(dims_.array() - 1);
    const auto k = static_cast<std::size_t>(num_classes_);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i n(x, y, z);
          const std::size_t j = index(n);
          if (before != kNoSurface) --surface_count_[j * k + before];
          if (surface != kNoSurface) ++surface_count_[j * k + surface];
          if (frontier_gain && !(flags_[j] & kKnown)) update_unknown_frontier_gain(j, n);
        }
      }
    }
  }
  if ((old_flags ^ f) & (kKnown | kLikelyOccupied)) {
    update_frontier(i, cell);
    for (int a = 0; a < 3; ++a) {
      for (int s = -1; s <= 1; s += 2) {
        Eigen::Vector3i n = cell;
        n[a] += s;
        if (in_grid(n)) update_frontier(index(n), n);
      }
    }
  }

  if (f & kKnown) {
    const ClassArray& classes = (f & kClassified) ? probs : uniform_;
    gain_[i] = static_cast<float>(model_.known_voxel_gain(
        probability_of_log_odds(log_odds_[i]),
        std::span<const float>(classes.data(), static_cast<std::size_t>(num_classes_))));
  } else if (frontier_gain) {
    update_unknown_frontier_gain(i, cell);  // the relevance of the surface it continues
  } else {
    gain_[i] = static_cast<float>(model_.unknown_voxel_gain(1.0));
  }
}

void ExplorationGrid::rebuild(const SemanticOcTree& tree) {
  if (std::fabs(tree.getResolution() - resolution_) > 1e-9 || tree.num_classes() != num_classes_) {
    throw std::invalid_argument(
        "ExplorationGrid::rebuild: the tree's resolution or class count differs from the grid's");
  }
  reset();
  const Eigen::Vector3d top = origin_ + dims_.cast<double>() * resolution_;
  const octomap::point3d bmin(static_cast<float>(origin_.x() + 0.5 * resolution_),
                              static_cast<float>(origin_.y() + 0.5 * resolution_),
                              static_cast<float>(origin_.z() + 0.5 * resolution_));
  const octomap::point3d bmax(static_cast<float>(top.x() - 0.5 * resolution_),
                              static_cast<float>(top.y() - 0.5 * resolution_),
                              static_cast<float>(top.z() - 0.5 * resolution_));
  for (auto it = tree.begin_leafs_bbx(bmin, bmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    // A pruned leaf spans 2^(16 - depth) keys per axis from its lowest key.
    const int span = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));
    const octomap::OcTreeKey k = it.getIndexKey();
    Eigen::Vector3i lo;
    Eigen::Vector3i hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, static_cast<int>(k[a]) - static_cast<int>(key_min_[a]));
      hi[a] = std::min(dims_[a] - 1, static_cast<int>(k[a]) + span - 1 - key_min_[a]);
    }
    const SemanticOcTreeNode* node = &(*it);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          set_cell(index(c), c, node);
        }
      }
    }
  }
}

void ExplorationGrid::refresh(const SemanticOcTree& tree, std::span<const VoxelUpdate> updates) {
  for (const VoxelUpdate& u : updates) {
    const octomap::OcTreeKey key = key_of_morton(u.morton);
    const Eigen::Vector3i c(static_cast<int>(key[0]) - key_min_[0],
                            static_cast<int>(key[1]) - key_min_[1],
                            static_cast<int>(key[2]) - key_min_[2]);
    if (!in_grid(c)) continue;
    set_cell(index(c), c, tree.search(key));
  }
}

bool ExplorationGrid::overlapping_cells(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                        Eigen::Vector3i& c0, Eigen::Vector3i& c1,
                                        bool whole_box) const {
  if (!lo.allFinite() || !hi.allFinite()) return false;
  for (int a = 0; a < 3; ++a) {
    const double s0 = std::floor((lo[a] - origin_[a]) / resolution_);
    const double s1 = std::floor((hi[a] - origin_[a]) / resolution_);
    if (s1 < 0.0 || s0 >= dims_[a]) return false;
    if (whole_box && (s0 < 0.0 || s1 >= dims_[a])) return false;
    c0[a] = static_cast<int>(std::max(s0, 0.0));
    c1[a] = static_cast<int>(std::min(s1, static_cast<double>(dims_[a] - 1)));
  }
  return true;
}

void ExplorationGrid::mark_flown(const Eigen::Vector3d& centre,
                                 const Eigen::Vector3d& half_extents) {
  Eigen::Vector3i lo;
  Eigen::Vector3i hi;
  if (!overlapping_cells(centre - half_extents, centre + half_extents, lo, hi)) return;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) flags_[index({x, y, z})] |= kFlown;
    }
  }
}

}  // namespace semex
