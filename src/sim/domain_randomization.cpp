#include "semex/sim/domain_randomization.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/scene_loader.hpp"

namespace semex {
namespace {

void check_range(float lo, float hi, const char* field, float floor_value, float ceiling) {
  check_field(lo >= floor_value && hi <= ceiling && lo <= hi, field,
              "range must satisfy " + std::to_string(floor_value) +
                  " <= min <= max <= " + std::to_string(ceiling));
}

// Hue in degrees, saturation and value in [0, 1] -> RGB in [0, 1].
Eigen::Vector3f colour_from_hsv(float hue_deg, float saturation, float value) {
  const float h = std::fmod(std::fmod(hue_deg, 360.0f) + 360.0f, 360.0f) / 60.0f;
  const float chroma = value * saturation;
  const float x = chroma * (1.0f - std::abs(std::fmod(h, 2.0f) - 1.0f));
  Eigen::Vector3f rgb;
  switch (static_cast<int>(h)) {
    case 0:
      rgb = {chroma, x, 0.0f};
      break;
    case 1:
      rgb = {x, chroma, 0.0f};
      break;
    case 2:
      rgb = {0.0f, chroma, x};
      break;
    case 3:
      rgb = {0.0f, x, chroma};
      break;
    case 4:
      rgb = {x, 0.0f, chroma};
      break;
    default:
      rgb = {chroma, 0.0f, x};
      break;
  }
  return rgb + Eigen::Vector3f::Constant(value - chroma);
}

// A paint colour of any hue: saturation uniform (so greys are as likely as strong colours),
// value away from pure black and white, where textures would vanish.
Eigen::Vector3f random_paint(std::mt19937_64& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float hue = 360.0f * unit(rng);
  const float saturation = unit(rng);
  const float value = 0.1f + 0.85f * unit(rng);
  return colour_from_hsv(hue, saturation, value);
}

// The material covering the most surface among the objects of `class_id` (-1: none).
int largest_material(const Scene& scene, int class_id) {
  std::vector<double> area(scene.materials.size(), 0.0);
  const SceneGeometry& g = scene.geometry();
  for (const SceneObject& o : scene.objects) {
    if (o.class_id != class_id) continue;
    for (int t = o.first_triangle; t < o.first_triangle + o.triangle_count; ++t) {
      const Eigen::Vector3i& tri = g.triangles[static_cast<std::size_t>(t)];
      const Eigen::Vector3f& a = g.vertices[static_cast<std::size_t>(tri[0])];
      area[static_cast<std::size_t>(o.material)] +=
          0.5 * (g.vertices[static_cast<std::size_t>(tri[1])] - a)
                    .cross(g.vertices[static_cast<std::size_t>(tri[2])] - a)
                    .norm();
    }
  }
  int best = -1;
  for (std::size_t m = 0; m < area.size(); ++m)
    if (area[m] > 0.0 && (best < 0 || area[m] > area[static_cast<std::size_t>(best)]))
      best = static_cast<int>(m);
  return best;
}

}  // namespace

void DomainRandomizationConfig::validate() const {
  check_field(colour_jitter >= 0.0f && colour_jitter <= 1.0f, "colour_jitter", "must be in [0, 1]");
  check_range(texture_scale_min, texture_scale_max, "texture_scale_min", 0.05f, 20.0f);
  check_range(sun_elevation_min_deg, sun_elevation_max_deg, "sun_elevation_min_deg", 1.0f, 90.0f);
  check_range(sun_intensity_min, sun_intensity_max, "sun_intensity_min", 0.0f, 10.0f);
  check_range(ambient_scale_min, ambient_scale_max, "ambient_scale_min", 0.0f, 10.0f);
  check_field(haze_density_max >= 0.0f && haze_density_max <= 1.0f, "haze_density_max",
              "must be in [0, 1]");
  check_range(exposure_min, exposure_max, "exposure_min", 0.05f, 10.0f);
  check_field(sky_saturation_max >= 0.0f && sky_saturation_max <= 1.0f, "sky_saturation_max",
              "must be in [0, 1]");
  check_range(sky_value_min, sky_value_max, "sky_value_min", 0.0f, 1.0f);
  check_field(sun_warmth_max >= 0.0f && sun_warmth_max <= 1.0f, "sun_warmth_max",
              "must be in [0, 1]");
  check_field(colour_swap_probability >= 0.0f && colour_swap_probability <= 1.0f,
              "colour_swap_probability", "must be in [0, 1]");
  check_range(camera_height_min, camera_height_max, "camera_height_min", 0.0f, 1000.0f);
  check_range(camera_pitch_min_deg, camera_pitch_max_deg, "camera_pitch_min_deg", -89.0f, 89.0f);
  check_field(look_at_probability >= 0.0f && look_at_probability <= 1.0f, "look_at_probability",
              "must be in [0, 1]");
  check_field(close_view_probability >= 0.0f && close_view_probability <= 1.0f,
              "close_view_probability", "must be in [0, 1]");
  check_range(close_view_distance_min, close_view_distance_max, "close_view_distance_min", 0.1f,
              100.0f);
  check_field(placement_jitter_m >= 0.0f && placement_jitter_m <= 100.0f, "placement_jitter_m",
              "must be in [0, 100]");
  check_field(hull_scale >= 0.0f && hull_scale <= 0.3f, "hull_scale", "must be in [0, 0.3]");
  check_field(texture_swap_probability >= 0.0f && texture_swap_probability <= 1.0f,
              "texture_swap_probability", "must be in [0, 1]");
  check_field(clutter_count_max >= 0 && clutter_count_max <= 1000, "clutter_count_max",
              "must be in [0, 1000]");
  check_range(clutter_size_min, clutter_size_max, "clutter_size_min", 0.01f, 100.0f);
  check_field(shared_appearance_probability >= 0.0f && shared_appearance_probability <= 1.0f,
              "shared_appearance_probability", "must be in [0, 1]");
  check_field(!shared_appearance_class.empty(), "shared_appearance_class", "must name a class");
}

DomainRandomizationConfig DomainRandomizationConfig::from_config(const ConfigReader& root) {
  DomainRandomizationConfig c;
  ConfigReader r = root.child("domain_randomization");
  r.get("texture_colours", c.texture_colours)
      .get("colour_jitter", c.colour_jitter)
      .get("texture_scales", c.texture_scales)
      .get("texture_scale_min", c.texture_scale_min)
      .get("texture_scale_max", c.texture_scale_max)
      .get("lighting", c.lighting)
      .get("sun_elevation_min_deg", c.sun_elevation_min_deg)
      .get("sun_elevation_max_deg", c.sun_elevation_max_deg)
      .get("sun_intensity_min", c.sun_intensity_min)
      .get("sun_intensity_max", c.sun_intensity_max)
      .get("ambient_scale_min", c.ambient_scale_min)
      .get("ambient_scale_max", c.ambient_scale_max)
      .get("haze", c.haze)
      .get("haze_density_max", c.haze_density_max)
      .get("exposure", c.exposure)
      .get("exposure_min", c.exposure_min)
      .get("exposure_max", c.exposure_max)
      .get("sky", c.sky)
      .get("sky_saturation_max", c.sky_saturation_max)
      .get("sky_value_min", c.sky_value_min)
      .get("sky_value_max", c.sky_value_max)
      .get("sun_warmth_max", c.sun_warmth_max)
      .get("colour_swap_probability", c.colour_swap_probability)
      .get("camera_pose", c.camera_pose)
      .get("camera_height_min", c.camera_height_min)
      .get("camera_height_max", c.camera_height_max)
      .get("camera_pitch_min_deg", c.camera_pitch_min_deg)
      .get("camera_pitch_max_deg", c.camera_pitch_max_deg)
      .get("look_at_probability", c.look_at_probability)
      .get("look_at_class", c.look_at_class)
      .get("close_view_probability", c.close_view_probability)
      .get("close_view_distance_min", c.close_view_distance_min)
      .get("close_view_distance_max", c.close_view_distance_max)
      .get("placement_jitter", c.placement_jitter)
      .get("placement_jitter_m", c.placement_jitter_m)
      .get("hull_shape", c.hull_shape)
      .get("hull_scale", c.hull_scale)
      .get("texture_swap_probability", c.texture_swap_probability)
      .get("clutter", c.clutter)
      .get("clutter_count_max", c.clutter_count_max)
      .get("clutter_size_min", c.clutter_size_min)
      .get("clutter_size_max", c.clutter_size_max)
      .get("shared_appearance_probability", c.shared_appearance_probability)
      .get("shared_appearance_class", c.shared_appearance_class);
  r.finish();
  r.validate(c);
  return c;
}

Scene randomize_appearance(const Scene& base, const DomainRandomizationConfig& c,
                           std::uint64_t seed) {
  Scene scene = base;
  std::mt19937_64 rng(seed);
  auto uniform = [&rng](float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(rng);
  };
  for (Material& m : scene.materials) {
    // Draw every number whether or not its switch is on, so turning one switch off does not
    // change what the others draw for the same seed.
    const float brightness = 1.0f + uniform(-c.colour_jitter, c.colour_jitter);
    Eigen::Vector3f tint, tint2;
    for (int k = 0; k < 3; ++k) tint[k] = 1.0f + uniform(-c.colour_jitter, c.colour_jitter);
    for (int k = 0; k < 3; ++k) tint2[k] = 1.0f + uniform(-c.colour_jitter, c.colour_jitter);
    const float scale = uniform(c.texture_scale_min, c.texture_scale_max);
    if (c.texture_colours) {
      m.base_colour = (m.base_colour.cwiseProduct(tint) * brightness).cwiseMin(1.0f).cwiseMax(0.0f);
      m.secondary_colour =
          (m.secondary_colour.cwiseProduct(tint2) * brightness).cwiseMin(1.0f).cwiseMax(0.0f);
      m.band_colour = (m.band_colour.cwiseProduct(tint) * brightness).cwiseMin(1.0f).cwiseMax(0.0f);
    }
    if (c.texture_scales) m.texture_scale *= scale;
  }
  // Colour swaps draw from their own stream so that the draws above stay what they were
  // before the switch existed.
  std::mt19937_64 swap_rng(seed ^ 0x9e3779b97f4a7c15ULL);
  for (Material& m : scene.materials) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const bool swap = unit(swap_rng) < c.colour_swap_probability;
    const Eigen::Vector3f base = random_paint(swap_rng);
    const Eigen::Vector3f secondary = random_paint(swap_rng);
    const Eigen::Vector3f band = random_paint(swap_rng);
    if (swap && c.texture_colours) {
      m.base_colour = base;
      m.secondary_colour = secondary;
      m.band_colour = band;
    }
    const bool swap_texture = unit(swap_rng) < c.texture_swap_probability;
    const int kind = std::uniform_int_distribution<int>(1, 5)(swap_rng);  // paint .. metal
    if (swap_texture && c.texture_scales) m.texture = static_cast<TextureKind>(kind);
  }
  Lighting& l = scene.lighting;
  const float azimuth = uniform(0.0f, 360.0f);
  const float elevation = uniform(c.sun_elevation_min_deg, c.sun_elevation_max_deg);
  const float intensity = uniform(c.sun_intensity_min, c.sun_intensity_max);
  const float ambient = uniform(c.ambient_scale_min, c.ambient_scale_max);
  const float haze = uniform(0.0f, c.haze_density_max);
  const float exposure = uniform(c.exposure_min, c.exposure_max);
  if (c.lighting) {
    l.sun_azimuth_deg = azimuth;
    l.sun_elevation_deg = elevation;
    l.sun_intensity = intensity;
    l.ambient *= ambient;
  }
  if (c.haze) l.haze_density = haze;
  if (c.exposure) l.exposure = exposure;

  // Sky colours from their own stream, as the swaps above.
  std::mt19937_64 sky_rng(seed ^ 0x94d049bb133111ebULL);
  auto sky_uniform = [&sky_rng](float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(sky_rng);
  };
  const float hue = sky_uniform(0.0f, 360.0f);
  const float saturation = sky_uniform(0.0f, c.sky_saturation_max);
  const float value = sky_uniform(c.sky_value_min, c.sky_value_max);
  const float zenith_hue = hue + sky_uniform(-40.0f, 40.0f);
  const float zenith_saturation = std::min(1.0f, saturation + sky_uniform(0.0f, 0.4f));
  const float zenith_value = value * sky_uniform(0.6f, 1.0f);
  const float haze_gain = sky_uniform(0.9f, 1.05f);
  const float warmth = sky_uniform(0.0f, c.sun_warmth_max);
  if (c.sky) {
    l.sky_horizon = colour_from_hsv(hue, saturation, value);
    l.sky_zenith = colour_from_hsv(zenith_hue, zenith_saturation, zenith_value);
    // Distant things fade into the horizon's colour, as they do outdoors.
    l.haze_colour = (l.sky_horizon * haze_gain).cwiseMin(1.0f);
    // Warm light loses blue twice as fast as green (white at 0, deep orange at 1).
    l.sun_colour = {1.0f, 1.0f - 0.35f * warmth, 1.0f - 0.7f * warmth};
  }
  return scene;
}

int paint_alike(Scene& scene, int first_class, int second_class, float probability,
                std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const bool paint = unit(rng) < probability;
  const bool repaint_second = unit(rng) < 0.5f;
  if (!paint) return -1;
  const int first_source = largest_material(scene, first_class);
  const int second_source = largest_material(scene, second_class);
  if (first_source < 0 || second_source < 0) return -1;
  const int repainted = repaint_second ? second_class : first_class;
  const Material source =
      scene.materials[static_cast<std::size_t>(repaint_second ? first_source : second_source)];
  std::vector<bool> done(scene.materials.size(), false);
  for (const SceneObject& o : scene.objects) {
    if (o.class_id != repainted || done[static_cast<std::size_t>(o.material)]) continue;
    done[static_cast<std::size_t>(o.material)] = true;
    Material& m = scene.materials[static_cast<std::size_t>(o.material)];
    m.base_colour = source.base_colour;
    m.secondary_colour = source.secondary_colour;
    m.band_colour = source.band_colour;
    m.texture = source.texture;
    m.texture_scale = source.texture_scale;
    m.roughness = source.roughness;
  }
  return repainted;
}

SceneVariation scene_variation(const DomainRandomizationConfig& c, std::uint64_t seed) {
  SceneVariation v;
  v.seed = seed;
  v.jitter_m = c.placement_jitter ? c.placement_jitter_m : 0.0;
  if (c.clutter && c.clutter_count_max > 0) {
    std::mt19937_64 rng(seed ^ 0xc2b2ae3d27d4eb4fULL);
    v.clutter_count = std::uniform_int_distribution<int>(0, c.clutter_count_max)(rng);
  }
  v.hull_shape = c.hull_shape;
  v.hull_scale = c.hull_scale;
  v.clutter_size_min = c.clutter_size_min;
  v.clutter_size_max = c.clutter_size_max;
  return v;
}

}  // namespace semex
