#include "semex/sim/domain_randomization.hpp"

#include <gtest/gtest.h>

#include "pipeline/app/app_config.hpp"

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

}  // namespace
}  // namespace semex
