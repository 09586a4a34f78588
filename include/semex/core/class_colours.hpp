#pragma once
// Display colours of the semantic classes, as used by the map exports and map pictures.
// RGB (not OpenCV's BGR) because the exported files (ColorOcTree, PLY) store RGB; the
// pictures convert to BGR when they paint a cv::Mat.

#include <cstdint>
#include <vector>

#include "semex/core/class_set.hpp"

namespace semex {

struct RgbColour {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const RgbColour&, const RgbColour&) = default;
};

// Index = class id.
using ClassColours = std::vector<RgbColour>;

// A class id the palette does not cover is drawn magenta, as ClassSet::colourise does, so a
// palette that is too short shows up in the picture instead of failing mid-export.
inline constexpr RgbColour kMissingClassColour{255, 0, 255};

[[nodiscard]] inline RgbColour colour_of(const ClassColours& colours, int class_id) {
  if (class_id < 0 || class_id >= static_cast<int>(colours.size())) return kMissingClassColour;
  return colours[static_cast<std::size_t>(class_id)];
}

// The palette of a class set (ClassSet keeps BGR; this swaps to RGB).
[[nodiscard]] inline ClassColours class_colours(const ClassSet& classes) {
  ClassColours out;
  out.reserve(classes.all().size());
  for (const SemanticClass& c : classes.all()) {
    out.push_back({c.colour_bgr[2], c.colour_bgr[1], c.colour_bgr[0]});
  }
  return out;
}

}  // namespace semex
