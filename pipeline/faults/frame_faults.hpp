#pragma once
// The frame faults themselves: each spoils one frame in place with draws from `rng`, and
// returns what it did in words (for the debug log). See fault_kind.hpp for the classes.

#include <random>
#include <string>

#include "semex/core/frame.hpp"

namespace semex::pipeline {

// One rectangle of depth set to `value` (NaN, 0 or +inf): side `fraction` of each image
// side (at least one pixel), at a uniformly drawn position inside the image.
std::string add_depth_patch(Frame& frame, float value, double fraction, std::mt19937_64& rng);
// Every depth pixel invalid: NaN, 0 or +inf, drawn per pixel.
std::string invalidate_depth(Frame& frame, std::mt19937_64& rng);
// Colour, depth and labels resized to another size (half or 3/2 of each side, drawn).
std::string resize_images(Frame& frame, std::mt19937_64& rng);
// T_W_C made non-finite (a NaN translation or rotation entry) or non-rigid (the rotation
// scaled by 1.05), drawn.
std::string spoil_pose(Frame& frame, std::mt19937_64& rng);
// T_W_C translated by `distance_m` in a drawn horizontal direction: a teleport.
std::string teleport(Frame& frame, double distance_m, std::mt19937_64& rng);
// Every class probability plane scaled by one drawn factor in [0.5, 0.8] or [1.25, 2], so
// the planes sum to that factor at every pixel instead of 1.
std::string scale_probabilities(Frame& frame, std::mt19937_64& rng);

// A deep copy of the frame's content (id, stamp, pose, images; not the stage stamps).
[[nodiscard]] Frame copy_frame(const Frame& frame);

}  // namespace semex::pipeline
