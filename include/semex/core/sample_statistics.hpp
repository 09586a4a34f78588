#pragma once
// Medians and percentiles of samples: one rule for every report, benchmark and histogram.
//
// Percentile rule: linear interpolation between the closest ranks (Hyndman & Fan type 7, the
// default of NumPy and R). For n ascending samples x[0..n-1] and p in [0, 1]:
//   h = (n - 1) * p,  lo = floor(h),  p-th percentile = x[lo] + (h - lo) * (x[lo + 1] - x[lo])
// so p = 0 is the minimum, p = 1 the maximum, and the median (p = 0.5) of an even count is
// the mean of the two middle values.
//
// No samples, no percentile: the result is NaN, never 0, so a report can tell "nothing was
// measured" from "it took no time" (JSON writers write null, text tables "n/a" or "-").
// A p outside [0, 1] is a caller's bug and throws semex::Error.

#include <span>
#include <vector>

namespace semex {

// The p-th percentile of `sorted`, which must be ascending and finite; NaN when empty.
[[nodiscard]] double percentile_of_sorted(std::span<const double> sorted, double p);

// The p-th percentile of the finite values (NaN and infinities, which reports use for a
// measure that is undefined, are not samples); NaN when there are none.
[[nodiscard]] double percentile_of(std::vector<double> values, double p);

// percentile_of(values, 0.5).
[[nodiscard]] double median_of(std::vector<double> values);

}  // namespace semex
