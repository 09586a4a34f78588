#include "semex/core/sample_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "semex/core/errors.hpp"

namespace semex {

double percentile_of_sorted(std::span<const double> sorted, double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw Error("percentile: p must be in [0, 1], got " + std::to_string(p));
  }
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted[lo];
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

double percentile_of(std::vector<double> values, double p) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  std::sort(values.begin(), values.end());
  return percentile_of_sorted(values, p);
}

double median_of(std::vector<double> values) { return percentile_of(std::move(values), 0.5); }

}  // namespace semex
