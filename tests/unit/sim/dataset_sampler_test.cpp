#include "semex/sim/dataset_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "pipeline/app_config.hpp"
#include "semex/core/errors.hpp"

namespace semex {
namespace {

DatasetSampler small_sampler(DatasetSplit split, std::uint64_t seed) {
  auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml",
                                     {"camera.width=64", "camera.height=36"});
  return DatasetSampler(config.document, config.classes, config.camera, config.randomization, true,
                        split, seed);
}

TEST(DatasetSampler, SameSeedAndIndexRenderTheSameSample) {
  const DatasetSampler a = small_sampler(DatasetSplit::kTrain, 4);
  const DatasetSampler b = small_sampler(DatasetSplit::kTrain, 4);
  const DatasetSample s1 = a.render(2), s2 = b.render(2);
  EXPECT_EQ(s1.seed, s2.seed);
  EXPECT_EQ(s1.pose.position, s2.pose.position);
  EXPECT_EQ(cv::countNonZero(s1.labels != s2.labels), 0);
  cv::Mat diff;
  cv::absdiff(s1.bgr, s2.bgr, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
}

TEST(DatasetSampler, SplitsAndIndicesNeverShareASeed) {
  const DatasetSampler train = small_sampler(DatasetSplit::kTrain, 0);
  const DatasetSampler val = small_sampler(DatasetSplit::kVal, 0);
  const DatasetSampler other = small_sampler(DatasetSplit::kTrain, 1);
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 200; ++i) {
    seeds.insert(train.sample_seed(i));
    seeds.insert(val.sample_seed(i));
    seeds.insert(other.sample_seed(i));
  }
  EXPECT_EQ(seeds.size(), 600u);
}

TEST(DatasetSampler, PosesStayInTheConfiguredHeightAndPitchAndOutOfSolids) {
  auto config = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml",
                                     {"camera.width=32", "camera.height=18"});
  const DatasetSampler sampler(config.document, config.classes, config.camera, config.randomization,
                               true, DatasetSplit::kTrain, 9);
  const auto& r = config.randomization;
  for (int i = 0; i < 12; ++i) {
    const DatasetSample s = sampler.render(i);
    EXPECT_GE(s.pose.position.z(), r.camera_height_min - 1e-9);
    EXPECT_LE(s.pose.position.z(), r.camera_height_max + 1e-9);
    EXPECT_GE(s.pose.pitch * 180.0 / M_PI, r.camera_pitch_min_deg - 1e-6);
    EXPECT_LE(s.pose.pitch * 180.0 / M_PI, r.camera_pitch_max_deg + 1e-6);
    EXPECT_FALSE(config.scene.inside_solid(s.pose.position.cast<float>())) << i;
    EXPECT_EQ(s.bgr.size(), cv::Size(32, 18));
    EXPECT_EQ(s.labels.type(), CV_8UC1);
  }
}

TEST(DatasetSampler, CloseViewsLookStraightAtTheVesselFromTheConfiguredDistance) {
  auto config = app::load_app_config(
      SEMEX_SOURCE_DIR "/config/default.yaml",
      {"camera.width=64", "camera.height=36", "domain_randomization.close_view_probability=1",
       "domain_randomization.close_view_distance_min=2.5",
       "domain_randomization.close_view_distance_max=4"});
  // Not randomised, so that the scene rendered is the configured one, which we cast into.
  const DatasetSampler sampler(config.document, config.classes, config.camera, config.randomization,
                               false, DatasetSplit::kTest, 3);
  const int vessel = *config.classes.find("vessel");
  const auto& r = config.randomization;
  for (int i = 0; i < 10; ++i) {
    const DatasetSample s = sampler.render(i);
    const Eigen::Vector3d axis(std::cos(s.pose.pitch) * std::cos(s.pose.yaw),
                               std::cos(s.pose.pitch) * std::sin(s.pose.yaw),
                               -std::sin(s.pose.pitch));
    const auto hit = config.scene.geometry().bvh.raycast(s.pose.position.cast<float>(),
                                                         axis.cast<float>(), 0.0f, 100.0f);
    ASSERT_TRUE(hit.has_value()) << i;
    EXPECT_EQ(config.scene.objects[config.scene.object_of_triangle(hit->triangle)].class_id, vessel)
        << i;
    EXPECT_GE(hit->t, 2.5f - 1e-3f) << i;
    EXPECT_LE(hit->t, 4.0f + 1e-3f) << i;
    EXPECT_GE(s.pose.position.z(), r.camera_height_min - 1e-9);
    EXPECT_LE(s.pose.position.z(), r.camera_height_max + 1e-9);
    EXPECT_GE(s.pose.pitch * 180.0 / M_PI, r.camera_pitch_min_deg - 1e-6);
    EXPECT_LE(s.pose.pitch * 180.0 / M_PI, r.camera_pitch_max_deg + 1e-6);
    // The image's centre is the surface looked at, so it is labelled vessel.
    EXPECT_EQ(s.labels.at<std::uint8_t>(18, 32), vessel) << i;
  }
}

TEST(DatasetSampler, RejectsACloseViewRangeOutOfOrder) {
  EXPECT_THROW((void)app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml",
                                          {"domain_randomization.close_view_distance_min=5",
                                           "domain_randomization.close_view_distance_max=3"}),
               Error);
  EXPECT_THROW((void)app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml",
                                          {"domain_randomization.close_view_probability=1.5"}),
               Error);
}

TEST(DatasetSampler, PaintingAlikeChangesAppearanceOnlyAndNeedsKnownClasses) {
  const auto plain = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml",
                                          {"camera.width=64", "camera.height=36"});
  const auto alike = app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml",
                                          {"camera.width=64", "camera.height=36",
                                           "domain_randomization.shared_appearance_probability=1"});
  const DatasetSampler a(plain.document, plain.classes, plain.camera, plain.randomization, true,
                         DatasetSplit::kTrain, 5);
  const DatasetSampler b(alike.document, alike.classes, alike.camera, alike.randomization, true,
                         DatasetSplit::kTrain, 5);
  int images_differ = 0;
  for (int i = 0; i < 4; ++i) {
    const DatasetSample s1 = a.render(i), s2 = b.render(i);
    // Same pose and labels: only paint changed.
    EXPECT_EQ(s1.pose.position, s2.pose.position) << i;
    EXPECT_EQ(cv::countNonZero(s1.labels != s2.labels), 0) << i;
    cv::Mat diff;
    cv::absdiff(s1.bgr, s2.bgr, diff);
    images_differ += cv::countNonZero(diff.reshape(1)) > 0;
  }
  EXPECT_GT(images_differ, 0);
  auto bad = alike.randomization;
  bad.shared_appearance_class = "quay";
  EXPECT_THROW(DatasetSampler(alike.document, alike.classes, alike.camera, bad, true,
                              DatasetSplit::kTrain, 5),
               ConfigError);
  EXPECT_THROW(
      (void)app::load_app_config(SEMEX_SOURCE_DIR "/config/default.yaml",
                                 {"domain_randomization.shared_appearance_probability=-0.1"}),
      Error);
}

TEST(DatasetSampler, ParsesSplitNames) {
  EXPECT_EQ(parse_dataset_split("test"), DatasetSplit::kTest);
  EXPECT_EQ(to_string(DatasetSplit::kVal), "val");
  EXPECT_THROW((void)parse_dataset_split("training"), Error);
}

}  // namespace
}  // namespace semex
