#include "semex/metrics/fusion_versus_frames.hpp"

#include <algorithm>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "semex/core/errors.hpp"
#include "semex/core/json_number.hpp"
#include "semex/mapping/voxel_key.hpp"
#include "surface_metrics_detail.hpp"

namespace semex {

FrameVoteTally::FrameVoteTally(int num_classes) : num_classes_(num_classes) {
  if (num_classes < 1) {
    throw Error("FrameVoteTally: num_classes must be >= 1, got " + std::to_string(num_classes));
  }
}

void FrameVoteTally::add_frame(std::span<const VoxelUpdate> updates,
                               std::span<const float> class_rows) {
  const auto k = static_cast<std::size_t>(num_classes_);
  const std::size_t rows = class_rows.size() / k;
  for (const VoxelUpdate& u : updates) {
    if (u.class_row < 0) continue;
    const auto row = static_cast<std::size_t>(u.class_row);
    if (row >= rows) {
      throw Error("FrameVoteTally: class row " + std::to_string(row) + " of " +
                  std::to_string(rows));
    }
    const float* r = class_rows.data() + row * k;
    const auto winner = static_cast<std::size_t>(std::distance(r, std::max_element(r, r + k)));
    const auto [it, inserted] =
        slot_.try_emplace(u.morton, static_cast<std::uint32_t>(counts_.size() / k));
    if (inserted) counts_.resize(counts_.size() + k, 0);
    ++counts_[static_cast<std::size_t>(it->second) * k + winner];
  }
  ++frames_;
}

std::span<const std::uint32_t> FrameVoteTally::votes(std::uint64_t morton) const {
  const auto it = slot_.find(morton);
  if (it == slot_.end()) return {};
  const auto k = static_cast<std::size_t>(num_classes_);
  return {counts_.data() + static_cast<std::size_t>(it->second) * k, k};
}

FusionVersusFrames compare_fusion_with_frames(const FrameVoteTally& tally,
                                              const SemanticOcTree& tree,
                                              const GroundTruthSurface& gt,
                                              double occupied_threshold) {
  detail::check_surface_inputs(tree, gt, occupied_threshold);
  const int k = tree.num_classes();
  if (tally.num_classes() != k) {
    throw Error("metrics: the frame tally has " + std::to_string(tally.num_classes()) +
                " classes, the map " + std::to_string(k));
  }
  FusionVersusFrames r;
  double single_sum = 0.0;
  std::uint64_t right_votes = 0, majority_right = 0, fused_right = 0;
  for (const SurfaceVoxel& v : gt.voxels) {
    octomap::OcTreeKey key;
    if (!detail::surface_voxel_key(v.index, key)) continue;
    const SemanticOcTreeNode* node = tree.search(key);
    if (node == nullptr || !(node->getOccupancy() > occupied_threshold)) continue;
    const std::span<const std::uint32_t> votes = tally.votes(morton_code(key));
    if (votes.empty()) continue;
    std::uint64_t total = 0;
    for (const std::uint32_t n : votes) total += n;
    const auto truth = static_cast<std::size_t>(v.class_id);
    const auto majority = static_cast<std::size_t>(
        std::distance(votes.begin(), std::max_element(votes.begin(), votes.end())));
    ++r.voxels;
    r.frame_votes += total;
    right_votes += votes[truth];
    single_sum += static_cast<double>(votes[truth]) / static_cast<double>(total);
    if (majority == truth) ++majority_right;
    if (node->most_likely(k) == v.class_id) ++fused_right;
  }
  r.single_frame_accuracy = r.voxels > 0 ? single_sum / static_cast<double>(r.voxels)
                                         : std::numeric_limits<double>::quiet_NaN();
  r.vote_accuracy = detail::ratio(right_votes, r.frame_votes);
  r.majority_vote_accuracy = detail::ratio(majority_right, r.voxels);
  r.fused_accuracy = detail::ratio(fused_right, r.voxels);
  return r;
}

nlohmann::json FusionVersusFrames::to_json() const {
  return nlohmann::json{
      {"voxels", voxels},
      {"frame_votes", frame_votes},
      {"single_frame_accuracy", number_or_null<nlohmann::json>(single_frame_accuracy)},
      {"vote_accuracy", number_or_null<nlohmann::json>(vote_accuracy)},
      {"majority_vote_accuracy", number_or_null<nlohmann::json>(majority_vote_accuracy)},
      {"fused_accuracy", number_or_null<nlohmann::json>(fused_accuracy)}};
}

}  // namespace semex
