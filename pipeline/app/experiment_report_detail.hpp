#pragma once
// What the three parts of the experiment report (reading the runs, aggregating them,
// rendering the tables) share, beside the public API of experiment_report.hpp.

#include <cmath>
#include <limits>

namespace semex::app::experiment_detail {

// A missing or undefined figure (JSON null, an empty CSV field, a mean of no runs).
inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

[[nodiscard]] inline bool is_finite(double v) { return std::isfinite(v); }

}  // namespace semex::app::experiment_detail
