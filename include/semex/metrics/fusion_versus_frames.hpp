#pragma once
// Does fusing the frames classify the map better than any one frame would? The fair
// comparison puts both on the same voxels: for each ground-truth surface voxel the map holds
// occupied, the class each frame's own update gave it (the argmax of the class row the
// fuser applied for that frame: the geometric mean of that frame's returns in the voxel) is
// set beside the class the fused map gives it. Per-pixel accuracy is not that comparison: it
// weighs every pixel, far ones and ones that share a voxel included, and counts pixels the
// map never fuses.

#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <unordered_map>
#include <vector>

#include "semex/mapping/map_statistics.hpp"
#include "semex/mapping/semantic_octree.hpp"
#include "semex/sim/ground_truth.hpp"

namespace semex {

// Per voxel (Morton code), how many frames' class updates each class won. Fed from the
// fusion stage (StagedPipeline's FusionListener with MapFuser::last_applied_class_rows);
// not thread safe: one writer, read after the run.
class FrameVoteTally {
 public:
  // Throws semex::Error unless num_classes >= 1.
  explicit FrameVoteTally(int num_classes);

  // One applied frame: every update with a class row (class_row >= 0) casts one vote, for
  // the row's most likely class (ties: the lower class id), into its voxel. `class_rows`
  // holds K log-likelihoods per row. Throws semex::Error for a row outside class_rows.
  void add_frame(std::span<const VoxelUpdate> updates, std::span<const float> class_rows);

  // The voxel's K vote counts; empty when no frame gave it a class.
  [[nodiscard]] std::span<const std::uint32_t> votes(std::uint64_t morton) const;
  [[nodiscard]] int num_classes() const { return num_classes_; }
  [[nodiscard]] std::size_t voxels() const { return slot_.size(); }
  [[nodiscard]] std::uint64_t frames() const { return frames_; }

 private:
  int num_classes_;
  std::unordered_map<std::uint64_t, std::uint32_t> slot_;  // Morton code -> voxel slot
  std::vector<std::uint32_t> counts_;                      // K per slot
  std::uint64_t frames_ = 0;
};

struct FusionVersusFrames {
  // GT surface voxels the map holds occupied (P > occupied_threshold) and that at least one
  // frame gave a class: the voxels compared.
  std::uint64_t voxels = 0;
  std::uint64_t frame_votes = 0;  // class updates of those voxels, all frames
  // Mean over the voxels of the fraction of their frames whose class was the true one: the
  // accuracy of the map of one frame, weighted per voxel as the fused accuracy is.
  double single_frame_accuracy = std::numeric_limits<double>::quiet_NaN();
  // The same over all votes pooled (voxels seen by many frames weigh more).
  double vote_accuracy = std::numeric_limits<double>::quiet_NaN();
  // The voxels whose most frequent frame class (ties: the lower class id) is the true one:
  // a majority vote, the simple alternative to the Bayes product.
  double majority_vote_accuracy = std::numeric_limits<double>::quiet_NaN();
  // The voxels whose fused most likely class is the true one.
  double fused_accuracy = std::numeric_limits<double>::quiet_NaN();

  // Keys: voxels, frame_votes, single_frame_accuracy, vote_accuracy, majority_vote_accuracy,
  // fused_accuracy (NaN -> null).
  [[nodiscard]] nlohmann::json to_json() const;
};

// Throws semex::Error as compute_surface_coverage does (resolution, class ids, threshold)
// and when the tally's K is not the tree's.
[[nodiscard]] FusionVersusFrames compare_fusion_with_frames(
    const FrameVoteTally& tally, const SemanticOcTree& tree, const GroundTruthSurface& gt,
    double occupied_threshold = kDefaultOccupiedThreshold);

}  // namespace semex
