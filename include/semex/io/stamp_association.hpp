#pragma once
// Matching the stamps of two sensor streams, as TUM's associate.py does: every pair closer
// than the tolerance is a candidate; candidates are taken closest first, each stamp at most
// once. So two rgb frames never share one depth image.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace semex {

// The association tolerance is inclusive up to this slack, so stamps printed with 6
// decimals that differ by exactly the tolerance still match despite binary rounding.
inline constexpr double kStampSlack = 1e-9;

// For each stamp of `master`, the index of its partner in `other`, or nullopt. Both lists
// must be sorted ascending.
[[nodiscard]] std::vector<std::optional<std::size_t>> associate_stamps(
    std::span<const double> master, std::span<const double> other, double max_difference);

}  // namespace semex
