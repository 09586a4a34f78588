#include "semex/sim/domain_randomization.hpp"

#include <gtest/gtest.h>

#include "pipeline/app_config.hpp"
#include "test_scenes.hpp"

namespace semex {
namespace {

TEST(DomainRandomization, IsSeededAndChangesOnlyAppearance) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  const Scene a = randomize_appearance(config.scene, config.randomization, 7);
  const Scene b = randomize_appearance(config.scene, config.randomization, 7);
  const Scene c = randomize_appearance(config.scene, config.randomization, 8);
  EXPECT_EQ(a.lighting.sun_azimuth_deg, b.lighting.sun_azimuth_deg);
  EXPECT_NE(a.lighting.sun_azimuth_deg, c.lighting.sun_azimuth_deg);
  EXPECT_TRUE(a.materials[0].base_colour.isApprox(b.materials[0].base_colour));
  EXPECT_FALSE(a.materials[0].base_colour.isApprox(c.materials[0].base_colour));
  EXPECT_EQ(&a.geometry(), &config.scene.geometry());  // geometry shared, not rebuilt
  EXPECT_GE(a.lighting.sun_elevation_deg, config.randomization.sun_elevation_min_deg);
  EXPECT_LE(a.lighting.sun_elevation_deg, config.randomization.sun_elevation_max_deg);
  EXPECT_LE(a.lighting.haze_density, config.randomization.haze_density_max);
}

TEST(DomainRandomization, SwitchesOffLeaveThatAspectAlone) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  DomainRandomizationConfig off = config.randomization;
  off.lighting = false;
  off.texture_colours = false;
  const Scene a = randomize_appearance(config.scene, off, 3);
  EXPECT_EQ(a.lighting.sun_azimuth_deg, config.scene.lighting.sun_azimuth_deg);
  EXPECT_TRUE(a.materials[2].base_colour.isApprox(config.scene.materials[2].base_colour));
  // Haze still randomised; the same seed draws the same haze as with every switch on.
  const Scene all_on = randomize_appearance(config.scene, config.randomization, 3);
  EXPECT_EQ(a.lighting.haze_density, all_on.lighting.haze_density);
}

// HSV value and saturation of an RGB colour in [0, 1].
float value_of(const Eigen::Vector3f& c) { return c.maxCoeff(); }
float saturation_of(const Eigen::Vector3f& c) {
  return c.maxCoeff() > 0.0f ? (c.maxCoeff() - c.minCoeff()) / c.maxCoeff() : 0.0f;
}

TEST(DomainRandomization, SkyColoursStayInTheirHsvRangesAndHazeMatchesTheHorizon) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  DomainRandomizationConfig c = config.randomization;
  c.sky_saturation_max = 0.3f;
  c.sky_value_min = 0.5f;
  c.sky_value_max = 0.8f;
  c.sun_warmth_max = 0.5f;
  bool hues_differ = false;
  Eigen::Vector3f first_horizon = Eigen::Vector3f::Zero();
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Lighting l = randomize_appearance(config.scene, c, seed).lighting;
    EXPECT_LE(saturation_of(l.sky_horizon), 0.3f + 1e-5f) << seed;
    EXPECT_GE(value_of(l.sky_horizon), 0.5f - 1e-5f) << seed;
    EXPECT_LE(value_of(l.sky_horizon), 0.8f + 1e-5f) << seed;
    // The zenith is no brighter than the horizon; haze is the horizon's colour, scaled.
    EXPECT_LE(value_of(l.sky_zenith), value_of(l.sky_horizon) + 1e-5f) << seed;
    EXPECT_NEAR(saturation_of(l.haze_colour), saturation_of(l.sky_horizon), 1e-4f) << seed;
    // The sun: red full, blue falling twice as fast as green, at most warmth 0.5.
    EXPECT_FLOAT_EQ(l.sun_colour.x(), 1.0f);
    EXPECT_NEAR(1.0f - l.sun_colour.z(), 2.0f * (1.0f - l.sun_colour.y()), 1e-5f);
    EXPECT_GE(l.sun_colour.z(), 1.0f - 0.7f * 0.5f - 1e-5f);
    if (seed == 0) first_horizon = l.sky_horizon;
    hues_differ |= !l.sky_horizon.isApprox(first_horizon, 1e-3f);
  }
  EXPECT_TRUE(hues_differ);
}

TEST(DomainRandomization, GreySkyAtZeroSaturationAndSkyOffKeepsTheScenes) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  DomainRandomizationConfig grey = config.randomization;
  grey.sky_saturation_max = 0.0f;
  grey.sky_value_min = grey.sky_value_max = 0.6f;
  const Lighting g = randomize_appearance(config.scene, grey, 5).lighting;
  EXPECT_TRUE(g.sky_horizon.isApprox(Eigen::Vector3f::Constant(0.6f), 1e-5f));

  DomainRandomizationConfig off = config.randomization;
  off.sky = false;
  const Lighting base = config.scene.lighting;
  const Lighting l = randomize_appearance(config.scene, off, 5).lighting;
  EXPECT_TRUE(l.sky_horizon.isApprox(base.sky_horizon));
  EXPECT_TRUE(l.sky_zenith.isApprox(base.sky_zenith));
  EXPECT_TRUE(l.haze_colour.isApprox(base.haze_colour));
  EXPECT_TRUE(l.sun_colour.isApprox(base.sun_colour));
  // The sky's own stream: the other draws are what they are with the sky on.
  const Lighting on = randomize_appearance(config.scene, config.randomization, 5).lighting;
  EXPECT_EQ(l.sun_azimuth_deg, on.sun_azimuth_deg);
  EXPECT_EQ(l.haze_density, on.haze_density);
}

TEST(DomainRandomization, ColourSwapsCoverGreysAndStrongColours) {
  const auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml", {});
  DomainRandomizationConfig c = config.randomization;
  c.colour_swap_probability = 1.0f;
  int greys = 0, strong = 0, total = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    for (const Material& m : randomize_appearance(config.scene, c, seed).materials) {
      const float s = saturation_of(m.base_colour);
      greys += s < 0.15f;
      strong += s > 0.7f;
      ++total;
      EXPECT_GE(value_of(m.base_colour), 0.1f - 1e-5f);
      EXPECT_LE(value_of(m.base_colour), 0.95f + 1e-5f);
      EXPECT_FALSE(m.band_colour.isApprox(0.5f * (m.base_colour + m.secondary_colour), 1e-3f));
    }
  }
  // Saturation is uniform: about 15 % below 0.15 and 30 % above 0.7.
  EXPECT_GT(greys, total / 12);
  EXPECT_GT(strong, total / 6);
}

// A vessel of two materials (a large hull, 1, and a small house, 2), two walls (a long one,
// 3, and a short one, 4) and a floor in material 0: painting alike copies the other class's
// largest material into every material of the repainted class and leaves the floor alone.
Scene two_class_scene() {
  using test::plain_material;
  Scene s = test::empty_scene();
  Material hull = plain_material({0.6f, 0.1f, 0.1f});
  hull.texture = TextureKind::kRust;
  hull.texture_scale = 0.8f;
  hull.band_below_z = 0.5f;
  hull.band_colour = {0.1f, 0.1f, 0.1f};
  Material stone = plain_material({0.8f, 0.75f, 0.6f});
  stone.texture = TextureKind::kBrick;
  stone.texture_scale = 1.3f;
  s.materials = {plain_material(), hull, plain_material({0.9f, 0.9f, 0.9f}), stone,
                 plain_material({0.3f, 0.3f, 0.35f})};
  test::add_floor(s);
  test::add_box(s, "hull", test::kVessel, {0.0, 0.0, 1.5}, {6.0, 2.0, 1.5}, 0.0, 1);
  test::add_box(s, "house", test::kVessel, {-3.0, 0.0, 3.5}, {1.0, 1.0, 0.5}, 0.0, 2);
  test::add_box(s, "long wall", test::kHarborWall, {0.0, 8.0, 2.0}, {10.0, 0.5, 2.0}, 0.0, 3);
  test::add_box(s, "short wall", test::kHarborWall, {0.0, -8.0, 1.0}, {2.0, 0.5, 1.0}, 0.0, 4);
  s.build();
  return s;
}

bool same_paint(const Material& a, const Material& b) {
  return a.base_colour == b.base_colour && a.secondary_colour == b.secondary_colour &&
         a.band_colour == b.band_colour && a.texture == b.texture &&
         a.texture_scale == b.texture_scale && a.roughness == b.roughness;
}

TEST(DomainRandomization, PaintAlikeGivesOneClassTheOthersLargestMaterial) {
  const Scene base = two_class_scene();
  int walls_repainted = 0, vessel_repainted = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Scene s = base;
    const int repainted = paint_alike(s, test::kVessel, test::kHarborWall, 1.0f, seed);
    EXPECT_TRUE(same_paint(s.materials[0], base.materials[0])) << seed;  // the floor's
    if (repainted == test::kHarborWall) {
      ++walls_repainted;
      // Both walls now wear the hull's paint; the vessel keeps its own.
      EXPECT_TRUE(same_paint(s.materials[3], base.materials[1])) << seed;
      EXPECT_TRUE(same_paint(s.materials[4], base.materials[1])) << seed;
      EXPECT_TRUE(same_paint(s.materials[1], base.materials[1])) << seed;
      EXPECT_TRUE(same_paint(s.materials[2], base.materials[2])) << seed;
    } else {
      ASSERT_EQ(repainted, test::kVessel) << seed;
      ++vessel_repainted;
      // Hull and house wear the long wall's stone (the larger wall material), walls keep theirs.
      EXPECT_TRUE(same_paint(s.materials[1], base.materials[3])) << seed;
      EXPECT_TRUE(same_paint(s.materials[2], base.materials[3])) << seed;
      EXPECT_TRUE(same_paint(s.materials[4], base.materials[4])) << seed;
    }
    // Where the band starts is the hull's shape, not its paint: it stays.
    EXPECT_EQ(s.materials[1].band_below_z, 0.5f) << seed;
    // The same seed paints the same way.
    Scene again = base;
    EXPECT_EQ(paint_alike(again, test::kVessel, test::kHarborWall, 1.0f, seed), repainted);
  }
  EXPECT_GT(walls_repainted, 10);  // each way about half the time (binomial 40, 1/2)
  EXPECT_GT(vessel_repainted, 10);
}

TEST(DomainRandomization, PaintAlikeAtZeroOrWithoutTheClassChangesNothing) {
  const Scene base = two_class_scene();
  int painted = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    Scene s = base;
    EXPECT_EQ(paint_alike(s, test::kVessel, test::kHarborWall, 0.0f, seed), -1);
    for (std::size_t m = 0; m < base.materials.size(); ++m)
      EXPECT_TRUE(same_paint(s.materials[m], base.materials[m]));
    Scene absent = base;  // no object of class unknown in the scene
    EXPECT_EQ(paint_alike(absent, test::kVessel, test::kUnknown, 1.0f, seed), -1);
    Scene quarter = base;
    painted += paint_alike(quarter, test::kVessel, test::kHarborWall, 0.25f, seed) >= 0;
  }
  EXPECT_GT(painted, 30);  // binomial(200, 1/4): mean 50, sd 6.1
  EXPECT_LT(painted, 70);
}

}  // namespace
}  // namespace semex
