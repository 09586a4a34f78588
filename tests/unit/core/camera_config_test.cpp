// CameraConfig: intrinsics from the field of view, the mounting T_B_C, reading the `camera`
// map and rejecting out-of-range values with camera.yaml and the key path.

#include "semex/core/camera_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex {
namespace {

using test::TempDir;
using test::throws_config_error;

constexpr double kEps = 1e-12;

CameraConfig load(const std::string& yaml) {
  return CameraConfig::from_config(ConfigDocument::from_string(yaml, "camera.yaml").reader());
}

TEST(CameraConfigTest, DefaultsAreValid) { EXPECT_NO_THROW(CameraConfig{}.validate()); }

TEST(CameraConfigTest, IntrinsicsFollowFromTheHorizontalFieldOfView) {
  CameraConfig c;
  c.width = 640;
  c.height = 480;
  c.hfov_deg = 60.0;
  c.min_range = 0.5;
  c.max_range = 7.0;
  const PinholeCamera k = c.intrinsics();
  const double fx = 320.0 / std::tan(30.0 * M_PI / 180.0);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_NEAR(k.fx, fx, 1e-9);
  EXPECT_NEAR(k.fy, fx, 1e-9);  // square pixels
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  EXPECT_DOUBLE_EQ(k.min_range, 0.5);
  EXPECT_DOUBLE_EQ(k.max_range, 7.0);
  EXPECT_NEAR(k.hfov_deg(), 60.0, 1e-9);
}

TEST(CameraConfigTest, NinetyDegreesGivesFocalLengthOfHalfTheWidth) {
  const PinholeCamera k = CameraConfig{}.intrinsics();  // 512 x 288, 90 deg
  EXPECT_NEAR(k.fx, 256.0, 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 255.5);
  EXPECT_DOUBLE_EQ(k.cy, 143.5);
}

TEST(CameraConfigTest, OpticalAxisMapsToBodyForward) {
  const Eigen::Isometry3d T = CameraConfig{}.T_B_C();
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), kEps));
}

TEST(CameraConfigTest, OpticalXMapsToBodyMinusY) {
  const Eigen::Isometry3d T = CameraConfig{}.T_B_C();
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), kEps));
}

TEST(CameraConfigTest, OpticalYMapsToBodyMinusZ) {
  const Eigen::Isometry3d T = CameraConfig{}.T_B_C();
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), kEps));
}

TEST(CameraConfigTest, TranslationIsTheMountTranslation) {
  CameraConfig c;
  c.mount_translation = {0.2, -0.1, 0.05};
  const Eigen::Isometry3d T = c.T_B_C();
  EXPECT_EQ(T.translation(), c.mount_translation);
  // The optical centre lies at the mount position in the body frame.
  EXPECT_TRUE((T * Eigen::Vector3d::Zero()).isApprox(c.mount_translation, kEps));
}

TEST(CameraConfigTest, PositivePitchTiltsTheOpticalAxisDown) {
  CameraConfig c;
  c.mount_rpy_deg = {0.0, 10.0, 0.0};
  const Eigen::Vector3d axis = c.T_B_C().linear() * Eigen::Vector3d::UnitZ();
  const double s = std::sin(10.0 * M_PI / 180.0);
  EXPECT_LT(axis.z(), 0.0);
  EXPECT_NEAR(axis.z(), -s, 1e-12);
  EXPECT_NEAR(axis.x(), std::cos(10.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(axis.y(), 0.0, 1e-12);
}

TEST(CameraConfigTest, PositiveYawTurnsTheOpticalAxisLeft) {
  CameraConfig c;
  c.mount_rpy_deg = {0.0, 0.0, 30.0};
  const Eigen::Vector3d axis = c.T_B_C().linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.y(), 0.5, 1e-12);  // body y points left
  EXPECT_NEAR(axis.z(), 0.0, 1e-12);
}

TEST(CameraConfigTest, MountRotationIsARotation) {
  CameraConfig c;
  c.mount_rpy_deg = {5.0, -20.0, 170.0};
  const Eigen::Matrix3d R = c.T_B_C().linear();
  EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(CameraConfigTest, FromConfigReadsEveryKey) {
  const CameraConfig c = load(
      "camera:\n"
      "  width: 320\n"
      "  height: 240\n"
      "  hfov_deg: 70.0\n"
      "  min_range: 0.2\n"
      "  max_range: 8.0\n"
      "  rate_hz: 15.0\n"
      "  depth_noise_lambda_a: 0.01\n"
      "  mount: {translation: [0.3, 0.1, -0.2], rpy_deg: [1.0, 12.0, -3.0]}\n");
  EXPECT_EQ(c.width, 320);
  EXPECT_EQ(c.height, 240);
  EXPECT_DOUBLE_EQ(c.hfov_deg, 70.0);
  EXPECT_DOUBLE_EQ(c.min_range, 0.2);
  EXPECT_DOUBLE_EQ(c.max_range, 8.0);
  EXPECT_DOUBLE_EQ(c.rate_hz, 15.0);
  EXPECT_DOUBLE_EQ(c.depth_noise_lambda_a, 0.01);
  EXPECT_EQ(c.mount_translation, Eigen::Vector3d(0.3, 0.1, -0.2));
  EXPECT_EQ(c.mount_rpy_deg, Eigen::Vector3d(1.0, 12.0, -3.0));
}

TEST(CameraConfigTest, MissingCameraSectionGivesTheDefaults) {
  const CameraConfig c = load("other: {}\n");
  const CameraConfig d;
  EXPECT_EQ(c.width, d.width);
  EXPECT_EQ(c.hfov_deg, d.hfov_deg);
  EXPECT_EQ(c.mount_translation, d.mount_translation);
}

TEST(CameraConfigTest, HfovOutOfRangeNamesCameraYamlAndKeyPath) {
  TempDir dir;
  dir.write("camera.yaml", "camera:\n  width: 512\n  hfov_deg: 200\n");
  const auto root = dir.write("default.yaml", "include: [camera.yaml]\n");
  EXPECT_TRUE(throws_config_error(
      [&] { (void)CameraConfig::from_config(ConfigDocument::load(root).reader()); },
      {"camera.yaml: camera.hfov_deg: must be in (1, 179) degrees"}));
}

TEST(CameraConfigTest, EveryOutOfRangeValueNamesItsKeyPath) {
  struct Case {
    const char* yaml;
    const char* key_path;
  };
  const Case cases[] = {
      {"camera: {width: 4}", "camera.width"},
      {"camera: {width: 9000}", "camera.width"},
      {"camera: {height: 7}", "camera.height"},
      {"camera: {hfov_deg: 1.0}", "camera.hfov_deg"},
      {"camera: {hfov_deg: 179.0}", "camera.hfov_deg"},
      {"camera: {min_range: -0.1}", "camera.min_range"},
      {"camera: {min_range: 2.0, max_range: 2.0}", "camera.max_range"},
      {"camera: {rate_hz: 0}", "camera.rate_hz"},
      // A period past the camera clock's nanoseconds (it overflowed and ran flat out).
      {"camera: {rate_hz: 1.0e-12}", "camera.rate_hz"},
      {"camera: {rate_hz: 0.001}", "camera.rate_hz"},
      {"camera: {rate_hz: 1001}", "camera.rate_hz"},
      {"camera: {depth_noise_lambda_a: -0.001}", "camera.depth_noise_lambda_a"},
      {"camera: {depth_noise_lambda_a: 1.0}", "camera.depth_noise_lambda_a"},
      {"camera: {mount: {translation: [0, .nan, 0]}}", "camera.mount.translation"},
      {"camera: {mount: {rpy_deg: [0, 181, 0]}}", "camera.mount.rpy_deg"},
      {"camera: {mount: {rpy_deg: [-190, 0, 0]}}", "camera.mount.rpy_deg"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_TRUE(throws_config_error([&] { (void)load(c.yaml); },
                                    {std::string("camera.yaml: ") + c.key_path + ": "}));
  }
}

TEST(CameraConfigTest, BoundaryValuesInsideTheRangesAreAccepted) {
  EXPECT_NO_THROW((void)load(
      "camera: {width: 8, height: 8192, hfov_deg: 178.5, min_range: 0.0, max_range: 0.01,"
      " rate_hz: 1000, depth_noise_lambda_a: 0.0, mount: {rpy_deg: [180, -180, 0]}}"));
}

TEST(CameraConfigTest, UnknownCameraKeyNamesKeyPath) {
  EXPECT_TRUE(throws_config_error([] { (void)load("camera: {width: 64, fov: 90}\n"); },
                                  {"camera.yaml: camera.fov: unknown key"}));
}

TEST(CameraConfigTest, UnknownMountKeyNamesFullKeyPath) {
  EXPECT_TRUE(throws_config_error([] { (void)load("camera: {mount: {foo: 1}}\n"); },
                                  {"camera.yaml: camera.mount.foo: unknown key"}));
}

TEST(CameraConfigTest, WrongTypesNameKeyPath) {
  EXPECT_TRUE(throws_config_error([] { (void)load("camera: {hfov_deg: ninety}\n"); },
                                  {"camera.yaml: camera.hfov_deg: expected a number"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("camera: {width: [512]}\n"); },
                                  {"camera.yaml: camera.width: expected an integer"}));
  EXPECT_TRUE(throws_config_error([] { (void)load("camera: {mount: [0, 0, 0]}\n"); },
                                  {"camera.yaml: camera.mount: expected a map of keys"}));
  EXPECT_TRUE(
      throws_config_error([] { (void)load("camera: {mount: {rpy_deg: [0, 10]}}\n"); },
                          {"camera.yaml: camera.mount.rpy_deg: expected a list of 3 numbers"}));
}

}  // namespace
}  // namespace semex
