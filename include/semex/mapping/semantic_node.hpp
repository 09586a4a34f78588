#pragma once
// One voxel of the semantic octree: OctoMap's occupancy log-odds plus a class distribution
// stored as log-probabilities (docs/architecture.md, Fusion). After OctoMap's ColorOcTreeNode
// pattern; the tree (SemanticOcTree) owns the class count K and the log floor, the node stores only
// data.

#include <octomap/OcTreeNode.h>

#include <array>
#include <cstdint>
#include <iosfwd>

namespace semex {

class SemanticOcTree;

// The map supports up to kMaxClasses classes; a tree uses the first K <= kMaxClasses slots.
inline constexpr int kMaxClasses = 8;

using ClassArray = std::array<float, kMaxClasses>;

// Memory per node (x86-64, checked by SemanticNodeTest.SizeOfNodeIsDocumented):
//   8 B children pointer + 4 B occupancy log-odds (OctoMap's OcTreeNode)
// + 32 B class log-probabilities (8 floats) + 1 B observed flag, padded to 8: 48 B,
// against 16 B for OctoMap's plain OcTreeNode. An inner node also owns its 8-pointer
// children array (64 B).
class SemanticOcTreeNode : public octomap::OcTreeNode {
 public:
  friend class SemanticOcTree;  // reads and writes children in its own (de)serialisation

  SemanticOcTreeNode() = default;
  SemanticOcTreeNode(const SemanticOcTreeNode& rhs)
      : OcTreeNode(rhs), log_probs_(rhs.log_probs_), observed_(rhs.observed_) {}
  SemanticOcTreeNode& operator=(const SemanticOcTreeNode&) = delete;

  // -- OctoMap's node interface (names kept) -----------------------------------------------

  // Copies occupancy and class data (not the children), as OctoMap's pruning and expansion
  // expect.
  void copyData(const SemanticOcTreeNode& from);

  // Exact equality of occupancy and class data. Unused slots (>= K) always hold 0, so all
  // kMaxClasses slots are compared; two never-observed nodes are equal whatever they hold.
  bool operator==(const SemanticOcTreeNode& rhs) const;

  // Inner-node update, called by OctoMap's updateNode / updateInnerOccupancy on inner nodes:
  // occupancy = max of the children's log-odds (OctoMap's conservative convention), class
  // data = that of the child with the highest occupancy. Rationale: the inner node answers
  // "is something here, and what?" at a coarser level; the most occupied child is the one
  // that makes the region occupied, so its class describes what occupies it (an average
  // would mix the class of free-space children into it).
  void updateOccupancyChildren();

  // Payload I/O for a tree with `num_classes` classes: log-odds (float), observed (uint8),
  // then num_classes floats. The one-argument forms exist only because OctoMap's generic
  // OcTreeBaseImpl::readData/writeData instantiate them; SemanticOcTree overrides those and
  // always calls the two-argument forms. The one-argument forms use all kMaxClasses slots.
  std::istream& readData(std::istream& s, int num_classes);
  std::ostream& writeData(std::ostream& s, int num_classes) const;
  std::istream& readData(std::istream& s) { return readData(s, kMaxClasses); }
  std::ostream& writeData(std::ostream& s) const { return writeData(s, kMaxClasses); }

  // -- class data ---------------------------------------------------------------------------

  // Sets the first num_classes log-probabilities to log(1/num_classes), the rest to 0, and
  // marks the node observed.
  void set_uniform(int num_classes);

  // Normalised class probabilities (softmax of the log-probs over the first num_classes
  // slots; the rest 0). Uniform for a never-observed node.
  [[nodiscard]] ClassArray probabilities(int num_classes) const;

  // Index of the most likely class (lowest index on ties); 0 for a never-observed node.
  [[nodiscard]] int most_likely(int num_classes) const;

  // Raw stored log-probabilities (clamped from below by the tree's log floor).
  [[nodiscard]] const ClassArray& log_probabilities() const { return log_probs_; }
  [[nodiscard]] bool observed() const { return observed_; }

  // True when occupancy is identical and, for the first num_classes slots, the class
  // log-probabilities differ by at most `tolerance` (the observed flags must match).
  [[nodiscard]] bool same_data(const SemanticOcTreeNode& rhs, int num_classes,
                               float tolerance) const;

 private:
  ClassArray log_probs_{};  // log P(class k); slots >= K stay 0
  bool observed_ = false;   // false: never observed, the distribution is uniform
};

}  // namespace semex
