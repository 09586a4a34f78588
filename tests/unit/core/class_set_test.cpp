// ClassSet: the semantic classes of config/classes.yaml. Ids must be 0..K-1 in order, names
// unique, colours RGB in [0, 255]; errors name classes.yaml and the key path.

#include "semex/core/class_set.hpp"

#include <gtest/gtest.h>

#include <string>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex {
namespace {

using test::throws_config_error;

ClassSet load_classes(const std::string& yaml) {
  return ClassSet::from_config(ConfigDocument::from_string(yaml, "classes.yaml").reader());
}

TEST(ClassSetTest, FromConfigReadsIdsNamesAndColours) {
  const ClassSet set = load_classes(
      "classes:\n"
      "  - {id: 0, name: sky, colour: [135, 206, 235]}\n"
      "  - {id: 1, name: floor, colour: [128, 128, 128]}\n"
      "  - {id: 2, name: vessel, colour: [220, 40, 40]}\n");
  ASSERT_EQ(set.size(), 3);
  EXPECT_EQ(set.at(0).name, "sky");
  EXPECT_EQ(set.at(2).name, "vessel");
  EXPECT_EQ(set.at(2).id, 2);
  // RGB in YAML, BGR in memory.
  EXPECT_EQ(set.at(0).colour_bgr, cv::Vec3b(235, 206, 135));
  EXPECT_EQ(set.at(2).colour_bgr, cv::Vec3b(40, 40, 220));
}

TEST(ClassSetTest, MissingColourIsGrey) {
  const ClassSet set = load_classes("classes: [{id: 0, name: a}, {id: 1, name: b}]\n");
  EXPECT_EQ(set.at(1).colour_bgr, cv::Vec3b(128, 128, 128));
}

TEST(ClassSetTest, IdsOutOfOrderAreRejected) {
  EXPECT_TRUE(throws_config_error(
      [] {
        (void)load_classes("classes: [{id: 0, name: a}, {id: 2, name: b}, {id: 1, name: c}]\n");
      },
      {"classes.yaml: classes: ", "ids must be 0, 1, 2, ... in order", "entry 1 has id 2"}));
}

TEST(ClassSetTest, IdsNotStartingAtZeroAreRejected) {
  EXPECT_TRUE(throws_config_error(
      [] { (void)load_classes("classes: [{id: 1, name: a}, {id: 2, name: b}]\n"); },
      {"classes.yaml: classes: ", "entry 0 has id 1"}));
}

TEST(ClassSetTest, DuplicateNamesAreRejected) {
  EXPECT_TRUE(throws_config_error(
      [] {
        (void)load_classes(
            "classes: [{id: 0, name: sky}, {id: 1, name: vessel}, {id: 2, name: sky}]\n");
      },
      {"classes.yaml: classes: ", "duplicate class name 'sky'"}));
}

TEST(ClassSetTest, EmptyNameIsRejected) {
  EXPECT_TRUE(throws_config_error(
      [] { (void)load_classes("classes: [{id: 0, name: a}, {id: 1, name: ''}]\n"); },
      {"classes.yaml: classes: ", "needs a name"}));
}

TEST(ClassSetTest, ColourComponentAbove255NamesItemKeyPath) {
  EXPECT_TRUE(throws_config_error(
      [] {
        (void)load_classes("classes: [{id: 0, name: a}, {id: 1, name: b, colour: [10, 256, 0]}]\n");
      },
      {"classes.yaml: classes.1.colour: ", "[0, 255]"}));
}

TEST(ClassSetTest, NegativeColourComponentNamesItemKeyPath) {
  EXPECT_TRUE(throws_config_error(
      [] {
        (void)load_classes("classes: [{id: 0, name: a, colour: [-1, 0, 0]}, {id: 1, name: b}]\n");
      },
      {"classes.yaml: classes.0.colour: ", "[0, 255]"}));
}

TEST(ClassSetTest, ColourWithTwoComponentsNamesItemKeyPath) {
  EXPECT_TRUE(throws_config_error(
      [] { (void)load_classes("classes: [{id: 0, name: a, colour: [1, 2]}, {id: 1, name: b}]\n"); },
      {"classes.yaml: classes.0.colour: ", "[r, g, b]"}));
}

TEST(ClassSetTest, FractionalColourComponentNamesItsIndex) {
  EXPECT_TRUE(throws_config_error(
      [] {
        (void)load_classes("classes: [{id: 0, name: a, colour: [1, 2.5, 3]}, {id: 1, name: b}]\n");
      },
      {"classes.yaml: classes.0.colour.1: expected an integer"}));
}

TEST(ClassSetTest, MissingIdNamesItemKeyPath) {
  EXPECT_TRUE(
      throws_config_error([] { (void)load_classes("classes: [{name: a}, {id: 1, name: b}]\n"); },
                          {"classes.yaml: classes.0.id: required key is missing"}));
}

TEST(ClassSetTest, MissingNameNamesItemKeyPath) {
  EXPECT_TRUE(
      throws_config_error([] { (void)load_classes("classes: [{id: 0, name: a}, {id: 1}]\n"); },
                          {"classes.yaml: classes.1.name: required key is missing"}));
}

TEST(ClassSetTest, UnknownKeyInAClassNamesItemKeyPath) {
  EXPECT_TRUE(throws_config_error(
      [] {
        (void)load_classes("classes: [{id: 0, name: a}, {id: 1, name: b, color: [1, 2, 3]}]\n");
      },
      {"classes.yaml: classes.1.color: unknown key"}));
}

TEST(ClassSetTest, TooFewClassesAreRejected) {
  EXPECT_TRUE(throws_config_error([] { (void)load_classes("classes: [{id: 0, name: sky}]\n"); },
                                  {"classes.yaml: classes: ", "between 2 and 16", "got 1"}));
}

TEST(ClassSetTest, TooManyClassesAreRejected) {
  std::string yaml = "classes:\n";
  for (int i = 0; i < 17; ++i) {
    yaml += "  - {id: " + std::to_string(i) + ", name: c" + std::to_string(i) + "}\n";
  }
  EXPECT_TRUE(throws_config_error([&] { (void)load_classes(yaml); },
                                  {"classes.yaml: classes: ", "between 2 and 16", "got 17"}));
}

TEST(ClassSetTest, ClassesThatAreNotAListNameTheKey) {
  EXPECT_TRUE(throws_config_error([] { (void)load_classes("classes: {sky: 0}\n"); },
                                  {"classes.yaml: classes: expected a list"}));
}

TEST(ClassSetTest, ConstructorRejectsBadIdsWithInvalidField) {
  try {
    const ClassSet set({{0, "a", {}}, {2, "b", {}}});
    FAIL() << "no exception";
  } catch (const InvalidField& e) {
    EXPECT_EQ(e.field(), "classes");
  }
}

TEST(ClassSetTest, FindReturnsTheIdOfAName) {
  const ClassSet set = ClassSet::shipyard_default();
  EXPECT_EQ(set.find("sky"), 0);
  EXPECT_EQ(set.find("vessel"), 2);
  EXPECT_EQ(set.find("unknown"), 4);
  EXPECT_FALSE(set.find("spaceship").has_value());
}

TEST(ClassSetTest, ColouriseMapsIdsToClassColours) {
  const ClassSet set = load_classes(
      "classes:\n"
      "  - {id: 0, name: a, colour: [255, 0, 0]}\n"
      "  - {id: 1, name: b, colour: [0, 255, 0]}\n"
      "  - {id: 2, name: c, colour: [1, 2, 3]}\n");
  cv::Mat labels(2, 3, CV_8UC1);
  labels.at<uchar>(0, 0) = 0;
  labels.at<uchar>(0, 1) = 1;
  labels.at<uchar>(0, 2) = 2;
  labels.at<uchar>(1, 0) = 2;
  labels.at<uchar>(1, 1) = 1;
  labels.at<uchar>(1, 2) = 0;
  const cv::Mat colours = set.colourise(labels);
  ASSERT_EQ(colours.type(), CV_8UC3);
  ASSERT_EQ(colours.size(), labels.size());
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      EXPECT_EQ(colours.at<cv::Vec3b>(v, u), set.at(labels.at<uchar>(v, u)).colour_bgr)
          << "pixel " << u << "," << v;
    }
  }
  EXPECT_EQ(colours.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));  // red, BGR
  EXPECT_EQ(colours.at<cv::Vec3b>(0, 2), cv::Vec3b(3, 2, 1));
}

TEST(ClassSetTest, ColouriseMarksIdsOutsideTheSetMagenta) {
  const ClassSet set = ClassSet::shipyard_default();
  cv::Mat labels(1, 3, CV_8UC1);
  labels.at<uchar>(0, 0) = 4;
  labels.at<uchar>(0, 1) = 5;
  labels.at<uchar>(0, 2) = 255;
  const cv::Mat colours = set.colourise(labels);
  EXPECT_EQ(colours.at<cv::Vec3b>(0, 0), set.at(4).colour_bgr);
  EXPECT_EQ(colours.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 255));
  EXPECT_EQ(colours.at<cv::Vec3b>(0, 2), cv::Vec3b(255, 0, 255));
}

TEST(ClassSetTest, ShipyardDefaultMatchesClassesYaml) {
  const ClassSet yaml = ClassSet::from_config(
      ConfigDocument::load(std::filesystem::path(SEMEX_SOURCE_DIR) / "config" / "classes.yaml")
          .reader());
  const ClassSet builtin = ClassSet::shipyard_default();
  ASSERT_EQ(yaml.size(), builtin.size());
  for (int i = 0; i < yaml.size(); ++i) {
    EXPECT_EQ(yaml.at(i).name, builtin.at(i).name);
    EXPECT_EQ(yaml.at(i).colour_bgr, builtin.at(i).colour_bgr) << yaml.at(i).name;
  }
}

}  // namespace
}  // namespace semex
