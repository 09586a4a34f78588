#pragma once
// Domain randomisation for dataset rendering (config key `domain_randomization`). The
// appearance switches (colours, textures, light, haze, exposure) act in randomize_appearance
// and never move geometry; the geometry switches (placement jitter, clutter) act when the
// scene is loaded (scene_variation()), and the camera switches (height, pitch) where the
// dataset samples its poses. Labels and depth are rendered from the result, so they stay
// true. Seeded: the same (scene, config, seed) always gives the same variant.

#include <cstdint>
#include <string>

#include "semex/sim/scene.hpp"

namespace semex {

class ConfigReader;

struct DomainRandomizationConfig {
  bool texture_colours = true;  // per material: brightness, tint and secondary colour jitter
  float colour_jitter = 0.15f;  // relative, per channel
  bool texture_scales = true;   // per material: texture_scale times a factor in the range
  float texture_scale_min = 0.6f;
  float texture_scale_max = 1.6f;
  bool lighting = true;  // sun azimuth anywhere, elevation in range, intensity and ambient
  float sun_elevation_min_deg = 20.0f;
  float sun_elevation_max_deg = 80.0f;
  float sun_intensity_min = 0.6f;
  float sun_intensity_max = 1.3f;
  float ambient_scale_min = 0.7f;
  float ambient_scale_max = 1.3f;
  bool haze = true;
  float haze_density_max = 0.02f;  // uniform in [0, max]
  bool exposure = true;
  float exposure_min = 0.7f;
  float exposure_max = 1.4f;
  // Sky, haze and sun colours: a horizon of any hue up to sky_saturation_max with a value in
  // range, a zenith near it (darker, more saturated), haze the horizon's colour, and a sun
  // from white to warm (sun_warmth_max 1 = deep orange). Without it the network learns
  // "sky = the training dock's blue" and calls a hazy evening sky anything else.
  bool sky = true;
  float sky_saturation_max = 0.5f;
  float sky_value_min = 0.45f;
  float sky_value_max = 0.95f;
  float sun_warmth_max = 0.6f;
  // Per material, with this probability (and texture_colours on): random base, secondary
  // and band colours (any hue, saturation and value, greys included), so that the network
  // learns classes from shape and context rather than from one paint scheme.
  float colour_swap_probability = 0.6f;
  // Camera: height above the dock floor and pitch (positive = down) of dataset poses.
  bool camera_pose = true;
  float camera_height_min = 0.6f;
  float camera_height_max = 7.5f;
  float camera_pitch_min_deg = -15.0f;
  float camera_pitch_max_deg = 35.0f;
  // With this probability a pose looks at a random point of an object of class
  // `look_at_class` (the class the mission cares about) instead of a random yaw.
  float look_at_probability = 0.5f;
  std::string look_at_class = "vessel";
  // With this probability (and a `look_at_class` in the scene) a pose is a close view: the
  // camera is moved along its line of sight to a random point of such an object until it is
  // close_view_distance_min..max from the surface it hits there, and looks straight at it.
  // Random poses over the workspace are mostly far from the hull; a survey flight's frames
  // are mostly close to it (a flat stretch of hull with little context). 0 keeps the poses
  // (and every earlier render) exactly as they were.
  float close_view_probability = 0.0f;
  float close_view_distance_min = 2.0f;
  float close_view_distance_max = 6.0f;
  // Objects marked `movable: true` in the scene shift horizontally by up to this much.
  bool placement_jitter = true;
  float placement_jitter_m = 1.5f;
  // Hull shapes (length, beam, depth by up to +-hull_scale; bow, bilge, sheer anew).
  bool hull_shape = true;
  float hull_scale = 0.15f;
  // Per material, with this probability (and texture_scales on): another texture kind.
  float texture_swap_probability = 0.4f;
  // With this probability per image, the vessel and the class `shared_appearance_class`
  // (the harbour walls) are painted alike: either every material of that class's objects
  // takes the colours and texture of the vessel's largest material (its hull), or the hull's
  // takes those of the class's largest material, each way half the time. The network's
  // largest errors are walls taken for vessel and the reverse where their paint is alike
  // (a grey hull against cream stone, a dark red hull against brick); these images leave it
  // only shape and context to tell them apart. 0 keeps every earlier render as it was.
  float shared_appearance_probability = 0.0f;
  std::string shared_appearance_class = "harbor_wall";
  // Extra boxes and cylinders of class `unknown` on the floor, in scene materials.
  bool clutter = true;
  int clutter_count_max = 12;
  float clutter_size_min = 0.3f;
  float clutter_size_max = 2.5f;

  void validate() const;
  [[nodiscard]] static DomainRandomizationConfig from_config(const ConfigReader& root);
};

struct SceneVariation;

// Paints `first_class` and `second_class` alike in `scene` (see shared_appearance_probability)
// with `probability`, drawing from `seed` alone. Returns the class whose materials were
// repainted, or -1 when nothing was (the draw said no, or a class has no object). Only
// colours, texture kind and scale and roughness change: geometry, labels and where a band
// starts stay.
int paint_alike(Scene& scene, int first_class, int second_class, float probability,
                std::uint64_t seed);

// A copy of `base` (sharing its geometry) with randomised materials and lighting.
[[nodiscard]] Scene randomize_appearance(const Scene& base, const DomainRandomizationConfig& config,
                                         std::uint64_t seed);

// The geometry part of the randomisation for load_scene(): jitter and clutter drawn from
// `seed` where their switches are on.
[[nodiscard]] SceneVariation scene_variation(const DomainRandomizationConfig& config,
                                             std::uint64_t seed);

}  // namespace semex
