#include "semex/projection/voxel_downsample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

namespace semex {
namespace {

using VoxelKey = std::array<std::int64_t, 3>;

// A zero in one return would make the geometric mean of its class zero however strongly
// the other returns vote for it, and a group whose returns disagree completely would have
// no mean at all; flooring keeps the combination defined without touching non-zero values.
constexpr double kProbabilityFloor = 1e-9;

VoxelKey key_of(const Eigen::Vector3f& p, double voxel) {
  return {static_cast<std::int64_t>(std::floor(p.x() / voxel)),
          static_cast<std::int64_t>(std::floor(p.y() / voxel)),
          static_cast<std::int64_t>(std::floor(p.z() / voxel))};
}

}  // namespace

std::size_t downsample_voxels(SemanticCloud& cloud, double voxel) {
  const std::size_t n = cloud.points.size();
  if (!(voxel > 0.0) || n == 0) return 0;
  const auto k = static_cast<std::size_t>(cloud.num_classes);

  std::vector<VoxelKey> keys(n);
  for (std::size_t i = 0; i < n; ++i) keys[i] = key_of(cloud.points[i], voxel);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Stable, so the members of a group keep their input order and the float sums below
  // are the same on every run.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });

  SemanticCloud out;
  out.points.reserve(n);
  out.ranges.reserve(n);
  out.returns.reserve(n);
  out.probs.reserve(n * k);
  // Downsampling a cloud already downsampled keeps the counts of returns.
  const auto returns_of = [&](std::size_t i) -> std::uint32_t {
    return cloud.returns.empty() ? 1u : cloud.returns[i];
  };
  std::vector<double> log_sum(k);
  std::size_t merged = 0;
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin + 1;
    while (end < n && keys[order[end]] == keys[order[begin]]) ++end;
    const std::size_t count = end - begin;
    if (count == 1) {
      const std::size_t i = order[begin];
      out.points.push_back(cloud.points[i]);
      out.ranges.push_back(cloud.ranges[i]);
      out.returns.push_back(returns_of(i));
      const auto p = cloud.probs_of(i);
      out.probs.insert(out.probs.end(), p.begin(), p.end());
    } else {
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      float nearest = std::numeric_limits<float>::infinity();
      std::uint64_t group_returns = 0;
      std::fill(log_sum.begin(), log_sum.end(), 0.0);
      for (std::size_t j = begin; j < end; ++j) {
        const std::size_t i = order[j];
        const double w = returns_of(i);
        centroid += w * cloud.points[i].cast<double>();
        nearest = std::min(nearest, cloud.ranges[i]);
        group_returns += returns_of(i);
        const auto p = cloud.probs_of(i);
        for (std::size_t c = 0; c < k; ++c) {
          log_sum[c] += w * std::log(std::max(static_cast<double>(p[c]), kProbabilityFloor));
        }
      }
      centroid /= static_cast<double>(group_returns);
      out.points.push_back(centroid.cast<float>());
      // The nearest return's range, not the centroid's: the fusion takes a voxel's p_hit at
      // its nearest return (the largest; docs/architecture.md, Fusion), and the centroid is
      // farther than it.
      out.ranges.push_back(nearest);
      out.returns.push_back(static_cast<std::uint32_t>(
          std::min<std::uint64_t>(group_returns, std::numeric_limits<std::uint32_t>::max())));
      // Geometric mean = exp(mean log); subtracting the max first avoids underflow.
      const double max_log = k == 0 ? 0.0 : *std::max_element(log_sum.begin(), log_sum.end());
      double total = 0.0;
      for (std::size_t c = 0; c < k; ++c) {
        log_sum[c] = std::exp((log_sum[c] - max_log) / static_cast<double>(group_returns));
        total += log_sum[c];
      }
      for (std::size_t c = 0; c < k; ++c) {
        out.probs.push_back(static_cast<float>(log_sum[c] / total));
      }
      merged += count - 1;
    }
    begin = end;
  }
  cloud.points = std::move(out.points);
  cloud.ranges = std::move(out.ranges);
  cloud.returns = std::move(out.returns);
  cloud.probs = std::move(out.probs);
  return merged;
}

}  // namespace semex
