#pragma once
// Scratch structures of the fusion (private to src/mapping): a dense window of voxel keys
// around one frame, split into 8 x 8 x 8 blocks (the octree's depth-13 nodes) whose voxels
// are numbered in Morton order, and a set of voxels on it stored as 512 bits per block.
// Blocks sorted by their Morton code, then bits in order, list voxels in the order a
// depth-first walk of the octree visits them, which is what the batch writer needs: no sort
// of voxel keys, no hashing of traversed voxels. Only blocks a frame touches are cleared.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "semex/mapping/voxel_key.hpp"

namespace semex::detail {

inline constexpr int kBlockShift = 3;
inline constexpr int kBlockVoxels = 512;
inline constexpr int kBlockWords = kBlockVoxels / 64;

// Morton index of the low 3 bits of a key coordinate inside a block, per axis.
inline constexpr std::array<std::uint32_t, 8> kInBlockX = {0, 1, 8, 9, 64, 65, 72, 73};

class FrameWindow {
 public:
  // The window covering keys [lo, hi] (inclusive) per axis.
  void reset(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) {
    for (int i = 0; i < 3; ++i) {
      block_lo_[i] = lo[i] >> kBlockShift;
      const int block_hi = hi[i] >> kBlockShift;
      blocks_[i] = block_hi - block_lo_[i] + 1;
      key_lo_[i] = lo[i];
      key_hi_[i] = hi[i];
    }
  }
  [[nodiscard]] std::size_t num_blocks() const {
    return static_cast<std::size_t>(blocks_[0]) * static_cast<std::size_t>(blocks_[1]) *
           static_cast<std::size_t>(blocks_[2]);
  }
  [[nodiscard]] std::size_t num_voxels() const { return num_blocks() * kBlockVoxels; }

  [[nodiscard]] bool contains(const octomap::OcTreeKey& k) const {
    return k[0] >= key_lo_[0] && k[0] <= key_hi_[0] && k[1] >= key_lo_[1] && k[1] <= key_hi_[1] &&
           k[2] >= key_lo_[2] && k[2] <= key_hi_[2];
  }
  // Voxel index: block index * 512 + Morton index inside the block. `k` must be contained.
  [[nodiscard]] std::uint32_t index(const octomap::OcTreeKey& k) const {
    const auto bx = static_cast<std::uint32_t>((k[0] >> kBlockShift) - block_lo_[0]);
    const auto by = static_cast<std::uint32_t>((k[1] >> kBlockShift) - block_lo_[1]);
    const auto bz = static_cast<std::uint32_t>((k[2] >> kBlockShift) - block_lo_[2]);
    const std::uint32_t block = (bz * static_cast<std::uint32_t>(blocks_[1]) + by) *
                                    static_cast<std::uint32_t>(blocks_[0]) +
                                bx;
    const std::uint32_t in_block =
        kInBlockX[k[0] & 7u] | (kInBlockX[k[1] & 7u] << 1) | (kInBlockX[k[2] & 7u] << 2);
    return block * kBlockVoxels + in_block;
  }
  // Morton code (voxel_key.hpp) of the first voxel of a block; add the in-block index.
  [[nodiscard]] std::uint64_t block_morton(std::uint32_t block) const {
    const auto nx = static_cast<std::uint32_t>(blocks_[0]);
    const auto ny = static_cast<std::uint32_t>(blocks_[1]);
    const octomap::OcTreeKey base(
        static_cast<octomap::key_type>((block_lo_[0] + static_cast<int>(block % nx))
                                       << kBlockShift),
        static_cast<octomap::key_type>((block_lo_[1] + static_cast<int>((block / nx) % ny))
                                       << kBlockShift),
        static_cast<octomap::key_type>((block_lo_[2] + static_cast<int>(block / (nx * ny)))
                                       << kBlockShift));
    return morton_code(base);
  }

 private:
  std::array<int, 3> block_lo_{};
  std::array<int, 3> blocks_{};
  std::array<int, 3> key_lo_{};
  std::array<int, 3> key_hi_{};
};

// A set of window voxels. Storage grows to the largest window seen and is kept zero between
// frames by clearing only the blocks that were touched.
class VoxelBitSet {
 public:
  // Prepares for a window of `num_blocks` blocks; the set must be empty (clear()ed).
  void resize(std::size_t num_blocks) {
    if (words_.size() < num_blocks * kBlockWords) {
      words_.resize(num_blocks * kBlockWords, 0);
      touched_flag_.resize(num_blocks, 0);
    }
  }
  void insert(std::uint32_t voxel) {
    const std::uint32_t block = voxel / kBlockVoxels;
    if (touched_flag_[block] == 0) {
      touched_flag_[block] = 1;
      touched_.push_back(block);
    }
    words_[voxel / 64] |= std::uint64_t{1} << (voxel % 64);
  }
  [[nodiscard]] bool contains(std::uint32_t voxel) const {
    return (words_[voxel / 64] >> (voxel % 64)) & 1u;
  }
  // ORs `other` into this set (same window), then empties `other`.
  void absorb(VoxelBitSet& other) {
    for (const std::uint32_t block : other.touched_) {
      if (touched_flag_[block] == 0) {
        touched_flag_[block] = 1;
        touched_.push_back(block);
      }
      for (int w = 0; w < kBlockWords; ++w) {
        const std::size_t i = static_cast<std::size_t>(block) * kBlockWords + w;
        words_[i] |= other.words_[i];
      }
    }
    other.clear();
  }
  void clear() {
    for (const std::uint32_t block : touched_) {
      std::fill_n(words_.begin() + static_cast<std::ptrdiff_t>(block) * kBlockWords, kBlockWords,
                  0);
      touched_flag_[block] = 0;
    }
    touched_.clear();
  }
  [[nodiscard]] std::vector<std::uint32_t>& touched_blocks() { return touched_; }
  [[nodiscard]] std::uint64_t word(std::uint32_t block, int w) const {
    return words_[static_cast<std::size_t>(block) * kBlockWords + w];
  }

 private:
  std::vector<std::uint64_t> words_;
  std::vector<std::uint8_t> touched_flag_;
  std::vector<std::uint32_t> touched_;
};

// Open-addressing map from window voxel index to a small integer (the endpoint slot).
class VoxelSlotMap {
 public:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;

  void clear(std::size_t expected) {
    std::size_t capacity = 1024;
    while (capacity < 2 * expected) capacity *= 2;
    if (keys_.size() != capacity) {
      keys_.assign(capacity, kEmpty);
      values_.assign(capacity, 0);
    } else {
      std::fill(keys_.begin(), keys_.end(), kEmpty);
    }
    size_ = 0;
  }
  // The slot of `voxel`, inserting `value_if_new` when absent; `inserted` tells which.
  std::uint32_t find_or_insert(std::uint32_t voxel, std::uint32_t value_if_new, bool& inserted) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    std::size_t i = slot_of(voxel);
    while (keys_[i] != kEmpty) {
      if (keys_[i] == voxel) {
        inserted = false;
        return values_[i];
      }
      i = (i + 1) & (keys_.size() - 1);
    }
    keys_[i] = voxel;
    values_[i] = value_if_new;
    ++size_;
    inserted = true;
    return value_if_new;
  }
  [[nodiscard]] std::uint32_t find(std::uint32_t voxel) const {
    std::size_t i = slot_of(voxel);
    while (keys_[i] != kEmpty) {
      if (keys_[i] == voxel) return values_[i];
      i = (i + 1) & (keys_.size() - 1);
    }
    return kEmpty;
  }

 private:
  [[nodiscard]] std::size_t slot_of(std::uint32_t voxel) const {
    // Fibonacci hashing: neighbouring indices spread over the table.
    return static_cast<std::size_t>((voxel * 0x9E3779B97F4A7C15ull) >> 32) & (keys_.size() - 1);
  }
  void grow() {
    std::vector<std::uint32_t> keys(keys_.size() * 2, kEmpty);
    std::vector<std::uint32_t> values(keys.size(), 0);
    keys.swap(keys_);
    values.swap(values_);
    size_ = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == kEmpty) continue;
      bool inserted = false;
      find_or_insert(keys[i], values[i], inserted);
    }
  }

  std::vector<std::uint32_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t size_ = 0;
};

}  // namespace semex::detail
