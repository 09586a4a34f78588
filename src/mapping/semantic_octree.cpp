#include "semex/mapping/semantic_octree.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "semex/core/atomic_file.hpp"
#include "semex/core/errors.hpp"

namespace semex {

namespace {

constexpr char kMagic[4] = {'S', 'M', 'X', '1'};

template <typename T>
void write_pod(std::ostream& s, const T& v) {
  s.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <typename T>
bool read_pod(std::istream& s, T& v) {
  return static_cast<bool>(s.read(reinterpret_cast<char*>(&v), sizeof(T)));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// SemanticOcTreeNode

void SemanticOcTreeNode::copyData(const SemanticOcTreeNode& from) {
  OcTreeNode::copyData(from);
  log_probs_ = from.log_probs_;
  observed_ = from.observed_;
}

bool SemanticOcTreeNode::operator==(const SemanticOcTreeNode& rhs) const {
  if (value != rhs.value || observed_ != rhs.observed_) return false;
  return !observed_ || log_probs_ == rhs.log_probs_;
}

bool SemanticOcTreeNode::same_data(const SemanticOcTreeNode& rhs, int num_classes,
                                   float tolerance) const {
  if (value != rhs.value || observed_ != rhs.observed_) return false;
  if (!observed_) return true;
  for (int k = 0; k < num_classes; ++k) {
    if (!(std::fabs(log_probs_[k] - rhs.log_probs_[k]) <= tolerance)) return false;
  }
  return true;
}

void SemanticOcTreeNode::updateOccupancyChildren() {
  const SemanticOcTreeNode* best = nullptr;
  if (children != nullptr) {
    for (unsigned i = 0; i < 8; ++i) {
      const auto* child = static_cast<const SemanticOcTreeNode*>(children[i]);
      if (child != nullptr && (best == nullptr || child->value > best->value)) best = child;
    }
  }
  if (best == nullptr) return;  // not an inner node: nothing to aggregate
  value = best->value;          // == getMaxChildLogOdds()
  log_probs_ = best->log_probs_;
  observed_ = best->observed_;
}

std::istream& SemanticOcTreeNode::readData(std::istream& s, int num_classes) {
  float log_odds = 0.0f;
  std::uint8_t observed = 0;
  if (!read_pod(s, log_odds) || !read_pod(s, observed)) return s;
  ClassArray log_probs{};
  if (!s.read(reinterpret_cast<char*>(log_probs.data()),
              static_cast<std::streamsize>(sizeof(float)) * num_classes)) {
    return s;
  }
  bool ok = std::isfinite(log_odds) && observed <= 1;
  for (int k = 0; k < num_classes; ++k) ok = ok && std::isfinite(log_probs[k]) && log_probs[k] <= 0;
  if (!ok) {
    s.setstate(std::ios::failbit);
    return s;
  }
  value = log_odds;
  observed_ = observed != 0;
  log_probs_ = log_probs;
  return s;
}

std::ostream& SemanticOcTreeNode::writeData(std::ostream& s, int num_classes) const {
  write_pod(s, value);
  write_pod(s, static_cast<std::uint8_t>(observed_ ? 1 : 0));
  s.write(reinterpret_cast<const char*>(log_probs_.data()),
          static_cast<std::streamsize>(sizeof(float)) * num_classes);
  return s;
}

void SemanticOcTreeNode::set_uniform(int num_classes) {
  log_probs_.fill(0.0f);
  const float uniform = -std::log(static_cast<float>(num_classes));
  std::fill_n(log_probs_.begin(), num_classes, uniform);
  observed_ = true;
}

ClassArray SemanticOcTreeNode::probabilities(int num_classes) const {
  ClassArray p{};
  if (!observed_) {
    std::fill_n(p.begin(), num_classes, 1.0f / static_cast<float>(num_classes));
    return p;
  }
  const float max_l = *std::max_element(log_probs_.begin(), log_probs_.begin() + num_classes);
  float sum = 0.0f;
  for (int k = 0; k < num_classes; ++k) {
    p[k] = std::exp(log_probs_[k] - max_l);
    sum += p[k];
  }
  for (int k = 0; k < num_classes; ++k) p[k] /= sum;
  return p;
}

int SemanticOcTreeNode::most_likely(int num_classes) const {
  if (!observed_) return 0;
  return static_cast<int>(std::max_element(log_probs_.begin(), log_probs_.begin() + num_classes) -
                          log_probs_.begin());
}

// ---------------------------------------------------------------------------------------------
// SemanticOcTree

SemanticOcTree::StaticMemberInitializer SemanticOcTree::semantic_octree_member_init_;

SemanticOcTree::StaticMemberInitializer::StaticMemberInitializer() {
  // OctoMap's classIDMapping takes ownership of the prototype (as for ColorOcTree). Its K is
  // a placeholder: readData replaces it with the K stored in the stream.
  auto* tree = new SemanticOcTree(0.1, kMaxClasses);
  tree->clearKeyRays();
  AbstractOcTree::registerTreeType(tree);
}

SemanticOcTree::SemanticOcTree(double resolution, int num_classes, float log_floor)
    : OccupancyOcTreeBase<SemanticOcTreeNode>(resolution),
      num_classes_(num_classes),
      log_floor_(log_floor) {
  if (num_classes < 2 || num_classes > kMaxClasses) {
    throw std::invalid_argument("SemanticOcTree: num_classes must be in [2, 8], got " +
                                std::to_string(num_classes));
  }
  if (!std::isfinite(log_floor) || !(log_floor < -std::log(static_cast<float>(num_classes)))) {
    throw std::invalid_argument("SemanticOcTree: log_floor must be finite and below log(1/K)");
  }
  semantic_octree_member_init_.ensure_linking();
}

SemanticOcTree* SemanticOcTree::create() const {
  return new SemanticOcTree(resolution, num_classes_, log_floor_);
}

bool SemanticOcTree::isNodeCollapsible(const SemanticOcTreeNode* node) const {
  if (!nodeChildExists(node, 0)) return false;
  const SemanticOcTreeNode* first = getNodeChild(node, 0);
  if (nodeHasChildren(first)) return false;
  for (unsigned i = 1; i < 8; ++i) {
    if (!nodeChildExists(node, i)) return false;
    const SemanticOcTreeNode* child = getNodeChild(node, i);
    if (nodeHasChildren(child) || !child->same_data(*first, num_classes_, kPruneTolerance)) {
      return false;
    }
  }
  return true;
}

std::ostream& SemanticOcTree::writeData(std::ostream& s) const {
  s.write(kMagic, sizeof(kMagic));
  write_pod(s, static_cast<std::int32_t>(num_classes_));
  write_pod(s, log_floor_);
  write_pod(s, static_cast<std::uint8_t>(root != nullptr ? 1 : 0));
  if (root != nullptr) write_nodes(root, s);
  return s;
}

std::ostream& SemanticOcTree::write_nodes(const SemanticOcTreeNode* node, std::ostream& s) const {
  node->writeData(s, num_classes_);
  std::uint8_t mask = 0;
  for (unsigned i = 0; i < 8; ++i) {
    if (nodeChildExists(node, i)) mask |= static_cast<std::uint8_t>(1u << i);
  }
  write_pod(s, mask);
  for (unsigned i = 0; i < 8; ++i) {
    if ((mask >> i) & 1u) write_nodes(getNodeChild(node, i), s);
  }
  return s;
}

std::istream& SemanticOcTree::readData(std::istream& s) {
  if (root != nullptr) {  // as OctoMap: reading needs an empty tree
    s.setstate(std::ios::failbit);
    return s;
  }
  char magic[4] = {};
  std::int32_t k = 0;
  float log_floor = 0.0f;
  std::uint8_t has_root = 0;
  if (!s.read(magic, sizeof(magic)) || !read_pod(s, k) || !read_pod(s, log_floor) ||
      !read_pod(s, has_root)) {
    return s;
  }
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0 || k < 2 || k > kMaxClasses ||
      !std::isfinite(log_floor) || !(log_floor < -std::log(static_cast<float>(k))) ||
      has_root > 1) {
    s.setstate(std::ios::failbit);
    return s;
  }
  num_classes_ = k;
  log_floor_ = log_floor;
  tree_size = 0;
  size_changed = true;
  if (has_root == 1) {
    root = new SemanticOcTreeNode();
    tree_size = 1;
    read_nodes(root, 0, s);
  }
  return s;
}

bool SemanticOcTree::read_nodes(SemanticOcTreeNode* node, unsigned depth, std::istream& s) {
  if (!node->readData(s, num_classes_)) return false;
  std::uint8_t mask = 0;
  if (!read_pod(s, mask)) return false;
  if (mask != 0 && depth >= tree_depth) {  // a voxel at depth 16 cannot have children
    s.setstate(std::ios::failbit);
    return false;
  }
  for (unsigned i = 0; i < 8; ++i) {
    if ((mask >> i) & 1u) {
      if (!read_nodes(createNodeChild(node, i), depth + 1, s)) return false;
    }
  }
  return true;
}

void SemanticOcTree::integrate_at_leaf(SemanticOcTreeNode& node, const ClassArray& ll) const {
  integrate_at_leaf(node, ll.data());
}

void SemanticOcTree::integrate_at_leaf(SemanticOcTreeNode& node, const float* ll) const {
  const int num = num_classes_;
  ClassArray l = node.log_probs_;
  if (!node.observed_) std::fill_n(l.begin(), num, -std::log(static_cast<float>(num)));
  float max_l = -std::numeric_limits<float>::infinity();
  for (int k = 0; k < num; ++k) {
    l[k] += ll[k];
    if (l[k] > max_l) max_l = l[k];
  }
  float sum = 0.0f;
  for (int k = 0; k < num; ++k) sum += std::exp(l[k] - max_l);
  const float log_norm = max_l + std::log(sum);  // log-sum-exp
  for (int k = 0; k < num; ++k) node.log_probs_[k] = std::max(l[k] - log_norm, log_floor_);
  node.observed_ = true;
}

bool SemanticOcTree::integrate_class_log_likelihood(const octomap::OcTreeKey& key,
                                                    const ClassArray& log_likelihood) {
  bool any_finite = false;
  for (int k = 0; k < num_classes_; ++k) {
    if (std::isnan(log_likelihood[k]) ||
        log_likelihood[k] == std::numeric_limits<float>::infinity()) {
      return false;
    }
    any_finite = any_finite || std::isfinite(log_likelihood[k]);
  }
  if (!any_finite || root == nullptr) return false;
  return integrate_recurs(root, key, 0, log_likelihood);
}

bool SemanticOcTree::integrate_recurs(SemanticOcTreeNode* node, const octomap::OcTreeKey& key,
                                      unsigned depth, const ClassArray& ll) {
  if (depth == tree_depth) {
    integrate_at_leaf(*node, ll);
    return true;
  }
  const unsigned idx = octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - depth));
  if (!nodeChildExists(node, idx)) {
    if (nodeHasChildren(node)) return false;  // a sibling is known, this voxel is not
    expandNode(node);                         // a pruned leaf covering the voxel
  }
  if (!integrate_recurs(getNodeChild(node, idx), key, depth + 1, ll)) return false;
  if (!pruneNode(node)) node->updateOccupancyChildren();
  return true;
}

void SemanticOcTree::apply_sorted_updates(std::span<const VoxelUpdate> updates,
                                          std::span<const float> class_rows) {
  if (updates.empty()) return;
  const std::size_t rows = class_rows.size() / static_cast<std::size_t>(num_classes_);
  for (std::size_t i = 0; i < updates.size(); ++i) {
    if (i > 0 && !(updates[i - 1].morton < updates[i].morton)) {
      throw std::invalid_argument("apply_sorted_updates: updates not sorted by morton code");
    }
    if (updates[i].class_row >= 0 && static_cast<std::size_t>(updates[i].class_row) >= rows) {
      throw std::invalid_argument("apply_sorted_updates: class_row beyond class_rows");
    }
  }
  bool created = false;
  if (root == nullptr) {
    root = new SemanticOcTreeNode();
    ++tree_size;
    created = true;
  }
  apply_recurs(root, created, 0, updates.data(), updates.data() + updates.size(),
               class_rows.data());
}

void SemanticOcTree::apply_recurs(SemanticOcTreeNode* node, bool just_created, unsigned depth,
                                  const VoxelUpdate* begin, const VoxelUpdate* end,
                                  const float* class_rows) {
  if (depth == tree_depth) {  // one voxel: `begin` is its only update (keys are unique)
    if (begin->class_row == VoxelUpdate::kMissUnlessOccupied && !just_created &&
        isNodeOccupied(node)) {
      return;
    }
    updateNodeLogOdds(node, begin->log_odds);
    if (begin->class_row >= 0) {
      integrate_at_leaf(*node,
                        class_rows + static_cast<std::ptrdiff_t>(begin->class_row) * num_classes_);
    }
    return;
  }
  // Sorted morton codes group the voxels of each child together, children in index order.
  const unsigned shift = 3 * (tree_depth - 1 - depth);
  for (const VoxelUpdate* it = begin; it != end;) {
    const auto pos = static_cast<unsigned>((it->morton >> shift) & 7u);
    const VoxelUpdate* group_end = it + 1;
    while (group_end != end && ((group_end->morton >> shift) & 7u) == pos) ++group_end;
    bool created = false;
    if (!nodeChildExists(node, pos)) {
      if (!nodeHasChildren(node) && !just_created) {
        expandNode(node);  // a pruned leaf: its children inherit its data, as updateNode does
      } else {
        createNodeChild(node, pos);
        created = true;
      }
    }
    apply_recurs(getNodeChild(node, pos), created, depth + 1, it, group_end, class_rows);
    it = group_end;
  }
  if (!pruneNode(node)) node->updateOccupancyChildren();
}

void SemanticOcTree::save(const std::filesystem::path& file) const {
  std::ostringstream out(std::ios::binary);
  if (!write(out)) throw IoError(file, "cannot serialise the semantic octree");
  write_file_atomically(file, out.view());
}

std::unique_ptr<SemanticOcTree> SemanticOcTree::load(const std::filesystem::path& file,
                                                     int expected_classes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, "cannot open the semantic octree file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(file, "cannot read the semantic octree file");

  std::istringstream s(bytes, std::ios::binary);
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(s));
  if (!abstract) throw IoError(file, "not an OctoMap .ot file, or an unknown tree type");
  if (abstract->getTreeType() != kTreeType) {
    throw IoError(file, "holds a " + abstract->getTreeType() + ", expected a " + kTreeType);
  }
  std::unique_ptr<SemanticOcTree> tree(static_cast<SemanticOcTree*>(abstract.release()));
  // OctoMap takes the header's "res" as written; 1e300 or 1e-300 would load as a map whose
  // keys cover nothing sensible.
  const double resolution = tree->getResolution();
  if (!(std::isfinite(resolution) && resolution >= kMinResolution &&
        resolution <= kMaxResolution)) {
    std::ostringstream message;  // not to_string: 1e-300 would print as 0.000000
    message << "resolution " << resolution << " m is outside [" << kMinResolution << ", "
            << kMaxResolution << "] m";
    throw IoError(file, message.str());
  }
  // AbstractOcTree::read skips readData for a tree whose header says size 0; our payload
  // (with K) still follows the header then, so read it here.
  if (tree->size() == 0 && s) tree->readData(s);
  if (!s) throw IoError(file, "corrupt or truncated semantic octree data");
  if (s.peek() != std::char_traits<char>::eof()) {
    throw IoError(file, "unexpected bytes after the semantic octree data");
  }
  if (tree->num_classes() != expected_classes) {
    throw IoError(file, "has " + std::to_string(tree->num_classes()) + " classes, expected " +
                            std::to_string(expected_classes));
  }
  return tree;
}

}  // namespace semex
