#pragma once
// Names of the pipeline stages as configs, reports and traces spell them.
// (A candidate for include/semex/core/frame.hpp, beside the Stage enum.)

#include <array>
#include <string_view>

#include "semex/core/frame.hpp"

namespace semex::profiling {

inline constexpr std::array<std::string_view, kStageCount> kStageNames = {
    "capture", "segmentation", "projection", "fusion", "planning"};

[[nodiscard]] constexpr std::string_view stage_name(Stage stage) {
  return kStageNames[static_cast<std::size_t>(stage)];
}

}  // namespace semex::profiling
