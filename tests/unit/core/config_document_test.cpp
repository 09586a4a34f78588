// ConfigDocument: loading a root file with its includes (deep merge, nested and relative
// includes, missing files, cycles, syntax errors), --set overrides, the origin of every key
// in error messages, and the full default configuration.

#include "semex/core/config/config_document.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/app_config.hpp"
#include "semex/core/camera_config.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex {
namespace {

using test::config_error_message;
using test::contains;
using test::TempDir;
using test::throws_config_error;

const std::filesystem::path kDefaultConfig =
    std::filesystem::path(SEMEX_SOURCE_DIR) / "config" / "default.yaml";

// A small but complete configuration (classes, camera, a one-box scene) split over files as
// config/ is: root.yaml includes classes.yaml, camera.yaml and scene.yaml.
class ConfigFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("classes.yaml",
               "classes:\n"
               "  - {id: 0, name: sky, colour: [135, 206, 235]}\n"
               "  - {id: 1, name: floor, colour: [128, 128, 128]}\n"
               "  - {id: 2, name: vessel, colour: [220, 40, 40]}\n");
    dir_.write("camera.yaml",
               "camera:\n"
               "  width: 64\n"
               "  height: 48\n"
               "  hfov_deg: 90.0\n"
               "  mount:\n"
               "    translation: [0.1, 0.0, 0.0]\n"
               "    rpy_deg: [0.0, 0.0, 0.0]\n");
    dir_.write(
        "scene.yaml",
        "scene:\n"
        "  name: tiny\n"
        "  workspace: {min: [0, 0, 0], max: [10, 10, 5]}\n"
        "  objects:\n"
        "    - {name: ground, type: box, class: floor, min: [-1, -1, -1], max: [11, 11, 0]}\n"
        "    - {name: block, type: box, class: vessel, min: [4, 4, 0], max: [6, 6, 2]}\n");
    root_ = dir_.write("root.yaml", "include: [classes.yaml, camera.yaml, scene.yaml]\n");
  }

  [[nodiscard]] app::AppConfig load(const std::vector<std::string>& assignments = {}) const {
    return app::load_app_config(root_, assignments);
  }

  TempDir dir_;
  std::filesystem::path root_;
};

// --- includes ---------------------------------------------------------------------------

TEST(ConfigDocumentTest, LoadsKeysOfASingleFile) {
  TempDir dir;
  const auto file = dir.write("one.yaml", "camera: {width: 320, hfov_deg: 70.5}\n");
  const ConfigDocument doc = ConfigDocument::load(file);
  ConfigReader camera = doc.reader().child("camera");
  int width = 0;
  double hfov = 0.0;
  camera.get("width", width).get("hfov_deg", hfov);
  EXPECT_EQ(width, 320);
  EXPECT_DOUBLE_EQ(hfov, 70.5);
  EXPECT_EQ(camera.origin_of("width"), "one.yaml");
}

TEST(ConfigDocumentTest, LaterIncludeOverridesEarlierInclude) {
  TempDir dir;
  dir.write("a.yaml", "camera: {width: 100, height: 50}\n");
  dir.write("b.yaml", "camera: {width: 200}\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml, b.yaml]\n");
  const ConfigReader camera = ConfigDocument::load(root).reader().child("camera");
  int width = 0, height = 0;
  ConfigReader(camera).get("width", width).get("height", height);
  EXPECT_EQ(width, 200);
  EXPECT_EQ(height, 50);  // deep merge: b.yaml's camera map does not drop a.yaml's height
  EXPECT_EQ(camera.origin_of("width"), "b.yaml");
  EXPECT_EQ(camera.origin_of("height"), "a.yaml");
}

TEST(ConfigDocumentTest, IncludingFileOverridesItsIncludes) {
  TempDir dir;
  dir.write("a.yaml", "camera: {width: 100, height: 50, hfov_deg: 60}\n");
  dir.write("b.yaml", "camera: {width: 200, height: 70}\n");
  // The own keys come before the include list in the text, yet still win.
  const auto root = dir.write("root.yaml", "camera: {height: 90}\ninclude: [a.yaml, b.yaml]\n");
  ConfigReader camera = ConfigDocument::load(root).reader().child("camera");
  int width = 0, height = 0;
  double hfov = 0.0;
  camera.get("width", width).get("height", height).get("hfov_deg", hfov);
  EXPECT_EQ(width, 200);
  EXPECT_EQ(height, 90);
  EXPECT_DOUBLE_EQ(hfov, 60.0);
  EXPECT_EQ(camera.origin_of("width"), "b.yaml");
  EXPECT_EQ(camera.origin_of("height"), "root.yaml");
  EXPECT_EQ(camera.origin_of("hfov_deg"), "a.yaml");
}

TEST(ConfigDocumentTest, DeepMergeMergesNestedMapsKeyByKey) {
  TempDir dir;
  dir.write("a.yaml", "camera: {mount: {translation: [1, 2, 3], rpy_deg: [0, 5, 0]}}\n");
  const auto root =
      dir.write("root.yaml", "include: [a.yaml]\ncamera: {mount: {rpy_deg: [0, 10, 0]}}\n");
  const CameraConfig c = CameraConfig::from_config(ConfigDocument::load(root).reader());
  EXPECT_EQ(c.mount_translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(c.mount_rpy_deg, Eigen::Vector3d(0, 10, 0));
}

TEST(ConfigDocumentTest, ListsAreReplacedNotMerged) {
  TempDir dir;
  dir.write("a.yaml", "camera: {mount: {translation: [1, 2, 3]}}\nvalues: [1, 2, 3, 4]\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml]\nvalues: [9]\n");
  std::vector<int> values;
  ConfigReader r = ConfigDocument::load(root).reader();
  r.get("values", values);
  EXPECT_EQ(values, std::vector<int>{9});
}

TEST(ConfigDocumentTest, NestedIncludesResolveRelativeToTheIncludingFile) {
  TempDir dir;
  dir.write("common.yaml", "camera: {width: 10, height: 20, hfov_deg: 30}\n");
  dir.write("sub/inner/deep.yaml", "camera: {height: 21}\n");
  // sub/a.yaml names its includes relative to sub/, not to the root file.
  dir.write("sub/a.yaml", "include: [../common.yaml, inner/deep.yaml]\ncamera: {hfov_deg: 31}\n");
  const auto root = dir.write("root.yaml", "include: [sub/a.yaml]\n");
  ConfigReader camera = ConfigDocument::load(root).reader().child("camera");
  int width = 0, height = 0;
  double hfov = 0.0;
  camera.get("width", width).get("height", height).get("hfov_deg", hfov);
  EXPECT_EQ(width, 10);
  EXPECT_EQ(height, 21);
  EXPECT_DOUBLE_EQ(hfov, 31.0);
  EXPECT_TRUE(contains(camera.origin_of("width"), "common.yaml")) << camera.origin_of("width");
  EXPECT_EQ(camera.origin_of("height"), "sub/inner/deep.yaml");
  EXPECT_EQ(camera.origin_of("hfov_deg"), "sub/a.yaml");
}

TEST(ConfigDocumentTest, ErrorInNestedIncludeNamesThatFileAndKeyPath) {
  TempDir dir;
  dir.write("sub/inner/deep.yaml", "camera: {hfov_deg: 200}\n");
  dir.write("sub/a.yaml", "include: [inner/deep.yaml]\n");
  const auto root = dir.write("root.yaml", "include: [sub/a.yaml]\n");
  const ConfigDocument doc = ConfigDocument::load(root);
  EXPECT_TRUE(throws_config_error([&] { (void)CameraConfig::from_config(doc.reader()); },
                                  {"sub/inner/deep.yaml: camera.hfov_deg: "}));
}

TEST(ConfigDocumentTest, MissingIncludeNamesIncludingFileIndexAndMissingFile) {
  TempDir dir;
  dir.write("a.yaml", "camera: {width: 100}\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml, missing.yaml]\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"root.yaml: include.1: ", "not found", "missing.yaml"}));
}

TEST(ConfigDocumentTest, MissingNestedIncludeNamesTheNestedIncludingFile) {
  TempDir dir;
  dir.write("sub/a.yaml", "include: [gone.yaml]\n");
  const auto root = dir.write("root.yaml", "include: [sub/a.yaml]\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"sub/a.yaml: include.0: ", "gone.yaml"}));
}

TEST(ConfigDocumentTest, MissingRootFileIsNamed) {
  TempDir dir;
  const auto root = dir.path() / "nowhere.yaml";
  EXPECT_TRUE(
      throws_config_error([&] { (void)ConfigDocument::load(root); }, {root.string(), "not found"}));
}

TEST(ConfigDocumentTest, ADirectoryAsRootOrIncludeIsNamed) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "sub");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(dir.path() / "sub"); },
                                  {"sub: is a directory, not a config file"}));
  const auto root = dir.write("root.yaml", "include: [sub]\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"sub: is a directory, not a config file"}));
}

TEST(ConfigDocumentTest, IncludeCycleIsNamed) {
  TempDir dir;
  dir.write("a.yaml", "include: [b.yaml]\n");
  dir.write("b.yaml", "include: [a.yaml]\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml]\n");
  EXPECT_TRUE(
      throws_config_error([&] { (void)ConfigDocument::load(root); }, {"a.yaml", "include cycle"}));
}

TEST(ConfigDocumentTest, FileIncludingItselfIsACycle) {
  TempDir dir;
  const auto root = dir.write("root.yaml", "include: [./root.yaml]\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"root.yaml", "include cycle"}));
}

TEST(ConfigDocumentTest, SameFileIncludedTwiceWithoutCycleIsAllowed) {
  TempDir dir;
  dir.write("common.yaml", "camera: {width: 10}\n");
  dir.write("a.yaml", "include: [common.yaml]\n");
  dir.write("b.yaml", "include: [common.yaml]\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml, b.yaml]\n");
  int width = 0;
  ConfigReader camera = ConfigDocument::load(root).reader().child("camera");
  camera.get("width", width);
  EXPECT_EQ(width, 10);
}

TEST(ConfigDocumentTest, IncludeThatIsNotAListNamesFileAndKey) {
  TempDir dir;
  dir.write("a.yaml", "camera: {width: 10}\n");
  const auto root = dir.write("root.yaml", "include: a.yaml\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"root.yaml: include: ", "list"}));
}

TEST(ConfigDocumentTest, IncludeEntryThatIsNotAFileNameNamesItsIndex) {
  TempDir dir;
  dir.write("a.yaml", "camera: {width: 10}\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml, {file: b.yaml}]\n");
  EXPECT_TRUE(
      throws_config_error([&] { (void)ConfigDocument::load(root); }, {"root.yaml: include.1: "}));
}

TEST(ConfigDocumentTest, IncludeKeyIsNotReportedAsUnknown) {
  TempDir dir;
  dir.write("a.yaml", "camera: {width: 10}\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml]\n");
  const ConfigReader r = ConfigDocument::load(root).reader();
  r.skip("camera");
  EXPECT_NO_THROW(r.finish());
}

TEST(ConfigDocumentTest, SyntaxErrorNamesFileAndLine) {
  TempDir dir;
  // Line 3 is indented by one space: the map of line 1 cannot continue there.
  const auto root = dir.write("broken.yaml", "camera:\n  width: 512\n height: 288\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"broken.yaml:3: ", "YAML syntax error"}));
}

TEST(ConfigDocumentTest, SyntaxErrorInIncludedFileNamesThatFileAndLine) {
  TempDir dir;
  dir.write("camera.yaml", "camera:\n  width: 512\n  height: : 288\n");
  const auto root = dir.write("root.yaml", "include: [camera.yaml]\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"camera.yaml:3: ", "YAML syntax error"}));
}

TEST(ConfigDocumentTest, TopLevelListIsRejected) {
  TempDir dir;
  const auto root = dir.write("list.yaml", "- camera\n- vehicle\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"list.yaml: ", "top level must be a map"}));
}

TEST(ConfigDocumentTest, TopLevelScalarInIncludedFileIsRejected) {
  TempDir dir;
  dir.write("scalar.yaml", "just some text\n");
  const auto root = dir.write("root.yaml", "include: [scalar.yaml]\n");
  EXPECT_TRUE(throws_config_error([&] { (void)ConfigDocument::load(root); },
                                  {"scalar.yaml: ", "top level must be a map"}));
}

TEST(ConfigDocumentTest, EmptyFileIsAnEmptyMap) {
  TempDir dir;
  dir.write("empty.yaml", "# nothing but a comment\n");
  const auto root = dir.write("root.yaml", "include: [empty.yaml]\n");
  const ConfigReader r = ConfigDocument::load(root).reader();
  EXPECT_TRUE(r.keys().empty());
  EXPECT_NO_THROW(r.finish());
}

TEST(ConfigDocumentTest, FromStringSyntaxErrorNamesOriginAndLine) {
  EXPECT_TRUE(throws_config_error(
      [] { (void)ConfigDocument::from_string("a: 1\nb: {c: 2\nd: 3\n", "inline.yaml"); },
      {"inline.yaml:3: ", "YAML syntax error"}));
}

TEST(ConfigDocumentTest, FromStringTopLevelListIsRejected) {
  EXPECT_TRUE(throws_config_error([] { (void)ConfigDocument::from_string("[1, 2]", "inline"); },
                                  {"inline: ", "top level must be a map"}));
}

TEST(ConfigDocumentTest, BaseDirectoryIsTheRootFilesDirectory) {
  TempDir dir;
  dir.write("sub/a.yaml", "camera: {width: 10}\n");
  const auto root = dir.write("root.yaml", "include: [sub/a.yaml]\n");
  const ConfigDocument doc = ConfigDocument::load(root);
  EXPECT_TRUE(std::filesystem::equivalent(doc.base_directory(), dir.path()));
}

TEST(ConfigDocumentTest, DumpHoldsTheMergedDocumentWithoutIncludes) {
  TempDir dir;
  dir.write("a.yaml", "camera: {width: 100, height: 50}\n");
  const auto root = dir.write("root.yaml", "include: [a.yaml]\ncamera: {width: 200}\n");
  ConfigDocument doc = ConfigDocument::load(root);
  doc.set("camera.hfov_deg=80");
  const YAML::Node dumped = YAML::Load(doc.dump());
  EXPECT_FALSE(dumped["include"]);
  EXPECT_EQ(dumped["camera"]["width"].as<int>(), 200);
  EXPECT_EQ(dumped["camera"]["height"].as<int>(), 50);
  EXPECT_EQ(dumped["camera"]["hfov_deg"].as<double>(), 80.0);
}

TEST(ConfigDocumentTest, DuplicateKeyInAFileIsRejected) {
  TempDir dir;
  const auto root = dir.write("dup.yaml", "camera: {width: 100, width: 200}\n");
  EXPECT_TRUE(throws_config_error(
      [&] { (void)CameraConfig::from_config(ConfigDocument::load(root).reader()); },
      {"dup.yaml", "camera.width"}));
}

TEST(ConfigDocumentTest, RelativeRootPathStillNamesFilesInErrors) {
  TempDir dir;
  dir.write("conf/camera.yaml", "camera: {hfov_deg: 200}\n");
  dir.write("conf/root.yaml", "include: [camera.yaml]\n");
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  std::string message;
  try {
    const ConfigDocument doc = ConfigDocument::load("conf/root.yaml");
    message = config_error_message([&] { (void)CameraConfig::from_config(doc.reader()); });
  } catch (...) {
    std::filesystem::current_path(cwd);
    throw;
  }
  std::filesystem::current_path(cwd);
  EXPECT_TRUE(contains(message, "camera.yaml: camera.hfov_deg: ")) << message;
}

// --- --set ------------------------------------------------------------------------------

TEST(ConfigSetTest, SetOverridesAScalar) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  doc.set("camera.width=128");
  int width = 0;
  ConfigReader camera = doc.reader().child("camera");
  camera.get("width", width);
  EXPECT_EQ(width, 128);
}

TEST(ConfigSetTest, SetOverridesANestedKeyAndKeepsItsSiblings) {
  ConfigDocument doc = ConfigDocument::from_string(
      "camera: {mount: {translation: [1, 2, 3], rpy_deg: [0, 0, 0]}}\n", "camera.yaml");
  doc.set("camera.mount.rpy_deg.1=10");
  const CameraConfig c = CameraConfig::from_config(doc.reader());
  EXPECT_EQ(c.mount_rpy_deg, Eigen::Vector3d(0, 10, 0));
  EXPECT_EQ(c.mount_translation, Eigen::Vector3d(1, 2, 3));
}

TEST(ConfigSetTest, SetCreatesAMissingNestedKey) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  doc.set("camera.mount.translation=[0, 0, 1]");
  const CameraConfig c = CameraConfig::from_config(doc.reader());
  EXPECT_EQ(c.mount_translation, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.width, 64);
}

TEST(ConfigSetTest, SetParsesAYamlListValue) {
  ConfigDocument doc = ConfigDocument::from_string("values: [7]\n", "test.yaml");
  doc.set("values=[1,2,3]");
  std::vector<int> values;
  ConfigReader r = doc.reader();
  r.get("values", values);
  EXPECT_EQ(values, (std::vector<int>{1, 2, 3}));
}

TEST(ConfigSetTest, SetValueMayContainAnEqualsSign) {
  ConfigDocument doc = ConfigDocument::from_string("scene: {name: a}\n", "scene.yaml");
  doc.set("scene.name=x=y");
  std::string name;
  ConfigReader scene = doc.reader().child("scene");
  scene.get("name", name);
  EXPECT_EQ(name, "x=y");
}

TEST(ConfigSetTest, LaterAssignmentWins) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  doc.set_all({"camera.width=100", "camera.width=200"});
  int width = 0;
  ConfigReader camera = doc.reader().child("camera");
  camera.get("width", width);
  EXPECT_EQ(width, 200);
}

TEST(ConfigSetTest, SetMakesTheAssignmentTheOriginInLaterErrors) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {hfov_deg: 90}\n", "camera.yaml");
  doc.set("camera.hfov_deg=500");
  EXPECT_TRUE(throws_config_error([&] { (void)CameraConfig::from_config(doc.reader()); },
                                  {"--set camera.hfov_deg: camera.hfov_deg: "}));
}

TEST(ConfigSetTest, SetListValueMakesTheAssignmentTheOriginOfItsItems) {
  ConfigDocument doc = ConfigDocument::from_string("values: [1, 2]\n", "test.yaml");
  doc.set("values=[1, x, 3]");
  std::vector<int> values;
  ConfigReader r = doc.reader();
  EXPECT_TRUE(throws_config_error([&] { r.get("values", values); },
                                  {"--set values: values.1: ", "integer"}));
}

TEST(ConfigSetTest, WrongTypeFromSetNamesTheAssignment) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  doc.set("camera.width=wide");
  EXPECT_TRUE(throws_config_error([&] { (void)CameraConfig::from_config(doc.reader()); },
                                  {"--set camera.width: camera.width: ", "integer"}));
}

TEST(ConfigSetTest, UnchangedKeysKeepTheirFileAsOrigin) {
  ConfigDocument doc =
      ConfigDocument::from_string("camera: {width: 64, hfov_deg: 500}\n", "camera.yaml");
  doc.set("camera.width=128");
  EXPECT_TRUE(throws_config_error([&] { (void)CameraConfig::from_config(doc.reader()); },
                                  {"camera.yaml: camera.hfov_deg: "}));
}

TEST(ConfigSetTest, SetWithoutEqualsSignIsRejected) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  EXPECT_TRUE(throws_config_error([&] { doc.set("camera.width"); },
                                  {"--set camera.width: ", "key.path=value"}));
}

TEST(ConfigSetTest, SetWithEmptyKeyIsRejected) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  EXPECT_TRUE(throws_config_error([&] { doc.set("=5"); }, {"--set =5: "}));
}

TEST(ConfigSetTest, SetWithEmptyKeySegmentIsRejected) {
  for (const char* assignment : {"camera..width=1", "camera.=1", ".camera=1"}) {
    SCOPED_TRACE(assignment);
    ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
    const std::string key = std::string(assignment).substr(0, std::string(assignment).find('='));
    EXPECT_TRUE(throws_config_error([&] { doc.set(assignment); },
                                    {"--set " + key + ": ", "empty key segment"}));
  }
}

TEST(ConfigSetTest, SetIndexOutOfRangeNamesListAndSize) {
  ConfigDocument doc =
      ConfigDocument::from_string("scene: {objects: [{class: a}, {class: b}]}\n", "scene.yaml");
  EXPECT_TRUE(throws_config_error(
      [&] { doc.set("scene.objects.2.class=vessel"); },
      {"--set scene.objects.2.class: ", "scene.objects.2", "scene.objects (size 2)"}));
}

TEST(ConfigSetTest, SetNonNumericIndexIntoAListIsRejected) {
  ConfigDocument doc = ConfigDocument::from_string("values: [1, 2]\n", "test.yaml");
  for (const char* assignment : {"values.x=1", "values.-1=1", "values.1a=1"}) {
    SCOPED_TRACE(assignment);
    EXPECT_TRUE(throws_config_error([&] { doc.set(assignment); },
                                    {"--set values.", "not an index of the list values"}));
  }
}

TEST(ConfigSetTest, SetIndexingIntoAScalarIsRejected) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  EXPECT_TRUE(throws_config_error([&] { doc.set("camera.width.0=1"); },
                                  {"--set camera.width.0: ", "camera.width holds a value"}));
  EXPECT_TRUE(throws_config_error([&] { doc.set("camera.width.bits=1"); },
                                  {"--set camera.width.bits: ", "camera.width holds a value"}));
}

TEST(ConfigSetTest, SetUnparsableValueIsRejected) {
  ConfigDocument doc = ConfigDocument::from_string("values: [1]\n", "test.yaml");
  EXPECT_TRUE(throws_config_error([&] { doc.set("values=[1, 2"); },
                                  {"--set values: ", "cannot parse value '[1, 2'"}));
}

TEST(ConfigSetTest, SetUnknownKeyIsReportedAsUnknownByFinish) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  doc.set("camera.nonsense=1");
  EXPECT_TRUE(throws_config_error([&] { (void)CameraConfig::from_config(doc.reader()); },
                                  {"--set camera.nonsense: camera.nonsense: unknown key"}));
}

TEST(ConfigSetTest, SetUnknownNestedMapNamesTheAssignment) {
  ConfigDocument doc = ConfigDocument::from_string("camera: {width: 64}\n", "camera.yaml");
  doc.set("camera.nonsense.deep=1");
  EXPECT_TRUE(throws_config_error([&] { (void)CameraConfig::from_config(doc.reader()); },
                                  {"--set camera.nonsense", "camera.nonsense", "unknown key"}));
}

TEST_F(ConfigFilesTest, SetAddressesAListItemByIndex) {
  const app::AppConfig base = load();
  ASSERT_EQ(base.scene.objects.size(), 2u);
  EXPECT_EQ(base.scene.objects[0].class_id, 1);  // floor
  const app::AppConfig c = load({"scene.objects.0.class=vessel"});
  EXPECT_EQ(c.scene.objects[0].class_id, 2);
  EXPECT_EQ(c.scene.objects[1].class_id, 2);
}

TEST_F(ConfigFilesTest, SetListItemErrorNamesTheAssignment) {
  EXPECT_TRUE(throws_config_error(
      [&] { (void)load({"scene.objects.1.class=spaceship"}); },
      {"--set scene.objects.1.class: scene.objects.1.class: ", "unknown class 'spaceship'"}));
}

TEST_F(ConfigFilesTest, SetOutOfRangeValueNamesAssignmentAndKeyPath) {
  EXPECT_TRUE(throws_config_error([&] { (void)load({"camera.hfov_deg=500"}); },
                                  {"--set camera.hfov_deg: camera.hfov_deg: "}));
}

TEST_F(ConfigFilesTest, OutOfRangeValueInAFileNamesFileAndKeyPath) {
  dir_.write("camera.yaml", "camera: {width: 64, height: 48, hfov_deg: 200}\n");
  EXPECT_TRUE(
      throws_config_error([&] { (void)load(); }, {"camera.yaml: camera.hfov_deg: ", "(1, 179)"}));
}

TEST_F(ConfigFilesTest, UnknownTopLevelKeyNamesFileAndKey) {
  root_ = dir_.write("root.yaml",
                     "include: [classes.yaml, camera.yaml, scene.yaml]\ncamera_typo: {}\n");
  EXPECT_TRUE(throws_config_error([&] { (void)load(); }, {"root.yaml: camera_typo: unknown key"}));
}

TEST_F(ConfigFilesTest, UnknownKeyInListItemNamesFileAndItemPath) {
  dir_.write("scene.yaml",
             "scene:\n"
             "  objects:\n"
             "    - {type: box, class: floor, min: [-1, -1, -1], max: [11, 11, 0]}\n"
             "    - {type: box, class: vessel, min: [4, 4, 0], max: [6, 6, 2], colour: red}\n");
  EXPECT_TRUE(throws_config_error([&] { (void)load(); },
                                  {"scene.yaml: scene.objects.1.colour: unknown key"}));
}

TEST_F(ConfigFilesTest, SetUnknownKeyIsReportedByTheFullLoad) {
  EXPECT_TRUE(throws_config_error([&] { (void)load({"camera.nonsense=1"}); },
                                  {"--set camera.nonsense: camera.nonsense: unknown key"}));
}

TEST_F(ConfigFilesTest, MalformedSetIsReportedByTheFullLoad) {
  EXPECT_TRUE(
      throws_config_error([&] { (void)load({"camera.hfov_deg"}); }, {"--set camera.hfov_deg: "}));
}

// --- the shipped default configuration --------------------------------------------------

// Every leaf (scalar) of `node` with its key path, e.g. "camera.mount.rpy_deg.1" -> "0.0".
void collect_leaves(const YAML::Node& node, const std::string& path,
                    std::vector<std::pair<std::string, std::string>>& out) {
  const auto join = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  if (node.IsMap()) {
    for (const auto& kv : node) collect_leaves(kv.second, join(kv.first.as<std::string>()), out);
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      collect_leaves(node[i], join(std::to_string(i)), out);
  } else {
    out.emplace_back(path, node.IsNull() ? std::string("~") : node.Scalar());
  }
}

void expect_same_config(const app::AppConfig& a, const app::AppConfig& b) {
  ASSERT_EQ(a.classes.size(), b.classes.size());
  for (int i = 0; i < a.classes.size(); ++i) {
    EXPECT_EQ(a.classes.at(i).id, b.classes.at(i).id);
    EXPECT_EQ(a.classes.at(i).name, b.classes.at(i).name);
    EXPECT_EQ(a.classes.at(i).colour_bgr, b.classes.at(i).colour_bgr);
  }
  EXPECT_EQ(a.sky_class, b.sky_class);

  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  EXPECT_EQ(a.camera.hfov_deg, b.camera.hfov_deg);
  EXPECT_EQ(a.camera.min_range, b.camera.min_range);
  EXPECT_EQ(a.camera.max_range, b.camera.max_range);
  EXPECT_EQ(a.camera.rate_hz, b.camera.rate_hz);
  EXPECT_EQ(a.camera.depth_noise_lambda_a, b.camera.depth_noise_lambda_a);
  EXPECT_EQ(a.camera.mount_translation, b.camera.mount_translation);
  EXPECT_EQ(a.camera.mount_rpy_deg, b.camera.mount_rpy_deg);

  EXPECT_EQ(a.vehicle.v_max, b.vehicle.v_max);
  EXPECT_EQ(a.vehicle.a_max, b.vehicle.a_max);
  EXPECT_EQ(a.vehicle.yaw_rate_max_deg, b.vehicle.yaw_rate_max_deg);
  EXPECT_EQ(a.vehicle.position_tolerance, b.vehicle.position_tolerance);
  EXPECT_EQ(a.vehicle.yaw_tolerance_deg, b.vehicle.yaw_tolerance_deg);
  EXPECT_EQ(a.vehicle.body_half_extents, b.vehicle.body_half_extents);

  EXPECT_EQ(a.scene.name, b.scene.name);
  EXPECT_EQ(a.scene.workspace.min, b.scene.workspace.min);
  EXPECT_EQ(a.scene.workspace.max, b.scene.workspace.max);
  EXPECT_EQ(a.scene.default_viewpoint.position, b.scene.default_viewpoint.position);
  EXPECT_EQ(a.scene.default_viewpoint.yaw, b.scene.default_viewpoint.yaw);
  const Lighting& la = a.scene.lighting;
  const Lighting& lb = b.scene.lighting;
  EXPECT_EQ(la.sun_azimuth_deg, lb.sun_azimuth_deg);
  EXPECT_EQ(la.sun_elevation_deg, lb.sun_elevation_deg);
  EXPECT_EQ(la.sun_colour, lb.sun_colour);
  EXPECT_EQ(la.sun_intensity, lb.sun_intensity);
  EXPECT_EQ(la.ambient, lb.ambient);
  EXPECT_EQ(la.sky_zenith, lb.sky_zenith);
  EXPECT_EQ(la.sky_horizon, lb.sky_horizon);
  EXPECT_EQ(la.haze_density, lb.haze_density);
  EXPECT_EQ(la.haze_colour, lb.haze_colour);
  EXPECT_EQ(la.exposure, lb.exposure);
  EXPECT_EQ(la.shadows, lb.shadows);
  ASSERT_EQ(a.scene.materials.size(), b.scene.materials.size());
  for (std::size_t i = 0; i < a.scene.materials.size(); ++i) {
    const Material& ma = a.scene.materials[i];
    const Material& mb = b.scene.materials[i];
    SCOPED_TRACE(ma.name);
    EXPECT_EQ(ma.name, mb.name);
    EXPECT_EQ(ma.base_colour, mb.base_colour);
    EXPECT_EQ(ma.secondary_colour, mb.secondary_colour);
    EXPECT_EQ(ma.texture, mb.texture);
    EXPECT_EQ(ma.texture_scale, mb.texture_scale);
    EXPECT_EQ(ma.roughness, mb.roughness);
    EXPECT_EQ(std::isnan(ma.band_below_z), std::isnan(mb.band_below_z));
    if (!std::isnan(ma.band_below_z)) {
      EXPECT_EQ(ma.band_below_z, mb.band_below_z);
    }
    EXPECT_EQ(ma.band_colour, mb.band_colour);
  }
  ASSERT_EQ(a.scene.objects.size(), b.scene.objects.size());
  for (std::size_t i = 0; i < a.scene.objects.size(); ++i) {
    const SceneObject& oa = a.scene.objects[i];
    const SceneObject& ob = b.scene.objects[i];
    SCOPED_TRACE(oa.name);
    EXPECT_EQ(oa.name, ob.name);
    EXPECT_EQ(oa.shape, ob.shape);
    EXPECT_EQ(oa.class_id, ob.class_id);
    EXPECT_EQ(oa.material, ob.material);
    EXPECT_EQ(oa.solid, ob.solid);
    EXPECT_EQ(oa.centre, ob.centre);
    EXPECT_EQ(oa.half, ob.half);
    EXPECT_EQ(oa.yaw, ob.yaw);
    EXPECT_EQ(oa.triangle_count, ob.triangle_count);
  }
}

TEST(DefaultConfigTest, DefaultConfigLoadsWithoutError) {
  app::AppConfig c;
  ASSERT_NO_THROW(c = app::load_app_config(kDefaultConfig, {}));
  EXPECT_EQ(c.classes.size(), 5);
  EXPECT_EQ(c.classes.at(c.sky_class).name, "sky");
  EXPECT_EQ(c.scene.name, "shipyard");
  EXPECT_FALSE(c.scene.objects.empty());
  EXPECT_TRUE(c.scene.built());
  EXPECT_NO_THROW(c.camera.validate());
  EXPECT_NO_THROW(c.vehicle.validate());
}

TEST(DefaultConfigTest, TypedValuesEqualTheValuesOfTheYamlFiles) {
  const app::AppConfig c = app::load_app_config(kDefaultConfig, {});
  const YAML::Node doc = YAML::Load(c.document.dump());
  const YAML::Node cam = doc["camera"];
  EXPECT_EQ(c.camera.width, cam["width"].as<int>());
  EXPECT_EQ(c.camera.height, cam["height"].as<int>());
  EXPECT_EQ(c.camera.hfov_deg, cam["hfov_deg"].as<double>());
  EXPECT_EQ(c.camera.min_range, cam["min_range"].as<double>());
  EXPECT_EQ(c.camera.max_range, cam["max_range"].as<double>());
  EXPECT_EQ(c.camera.rate_hz, cam["rate_hz"].as<double>());
  EXPECT_EQ(c.camera.depth_noise_lambda_a, cam["depth_noise_lambda_a"].as<double>());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.camera.mount_translation[i], cam["mount"]["translation"][i].as<double>());
    EXPECT_EQ(c.camera.mount_rpy_deg[i], cam["mount"]["rpy_deg"][i].as<double>());
  }
  const YAML::Node veh = doc["vehicle"];
  EXPECT_EQ(c.vehicle.v_max, veh["v_max"].as<double>());
  EXPECT_EQ(c.vehicle.a_max, veh["a_max"].as<double>());
  EXPECT_EQ(c.vehicle.yaw_rate_max_deg, veh["yaw_rate_max_deg"].as<double>());
  EXPECT_EQ(c.vehicle.position_tolerance, veh["position_tolerance"].as<double>());
  EXPECT_EQ(c.vehicle.yaw_tolerance_deg, veh["yaw_tolerance_deg"].as<double>());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.vehicle.body_half_extents[i], veh["body_half_extents"][i].as<double>());
  }
  const YAML::Node classes = doc["classes"];
  ASSERT_EQ(static_cast<int>(classes.size()), c.classes.size());
  for (int i = 0; i < c.classes.size(); ++i) {
    const auto rgb = classes[i]["colour"].as<std::vector<int>>();
    EXPECT_EQ(c.classes.at(i).id, classes[i]["id"].as<int>());
    EXPECT_EQ(c.classes.at(i).name, classes[i]["name"].as<std::string>());
    EXPECT_EQ(c.classes.at(i).colour_bgr, cv::Vec3b(rgb[2], rgb[1], rgb[0]));
  }
  EXPECT_EQ(c.scene.name, doc["scene"]["name"].as<std::string>());
  EXPECT_EQ(c.scene.materials.size(), doc["scene"]["materials"].size());
}

// The documented merge, written out independently of the loader: a file's includes in
// order, then its own keys; maps merge key by key, anything else replaces.
void merge_expected(YAML::Node dst, const YAML::Node& src) {
  for (const auto& kv : src) {
    const auto key = kv.first.as<std::string>();
    if (key == "include") continue;
    if (kv.second.IsMap() && dst[key] && dst[key].IsMap()) {
      merge_expected(dst[key], kv.second);
    } else {
      dst[key] = YAML::Clone(kv.second);
    }
  }
}

void load_expected(const std::filesystem::path& file, YAML::Node& into) {
  const YAML::Node node = YAML::LoadFile(file.string());
  if (node["include"]) {
    for (const auto& include : node["include"]) {
      load_expected(file.parent_path() / include.as<std::string>(), into);
    }
  }
  merge_expected(into, node);
}

TEST(DefaultConfigTest, EveryValueOfTheYamlFilesIsInTheMergedDocument) {
  const app::AppConfig c = app::load_app_config(kDefaultConfig, {});
  YAML::Node expected(YAML::NodeType::Map);
  load_expected(kDefaultConfig, expected);
  std::vector<std::pair<std::string, std::string>> want, got;
  collect_leaves(expected, "", want);
  collect_leaves(YAML::Load(c.document.dump()), "", got);
  EXPECT_GT(want.size(), 100u);
  EXPECT_EQ(got, want);
  for (const auto& section : {"classes", "camera", "vehicle", "scene"}) {
    EXPECT_TRUE(expected[section].IsDefined()) << section;
  }
}

TEST(DefaultConfigTest, EveryValueSurvivesARoundTripThroughDump) {
  const app::AppConfig first = app::load_app_config(kDefaultConfig, {});
  TempDir dir;
  const auto dumped = dir.write("dumped.yaml", first.document.dump());
  const app::AppConfig second = app::load_app_config(dumped, {});

  std::vector<std::pair<std::string, std::string>> a, b;
  collect_leaves(YAML::Load(first.document.dump()), "", a);
  collect_leaves(YAML::Load(second.document.dump()), "", b);
  EXPECT_GT(a.size(), 100u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(first.document.dump(), second.document.dump());
  expect_same_config(first, second);
}

TEST(DefaultConfigTest, SetAddressesAnObjectOfTheDefaultScene) {
  const app::AppConfig c = app::load_app_config(kDefaultConfig, {"scene.objects.0.class=vessel"});
  const auto vessel = c.classes.find("vessel");
  ASSERT_TRUE(vessel.has_value());
  EXPECT_EQ(c.scene.objects.at(0).class_id, *vessel);
}

TEST(DefaultConfigTest, OutOfRangeSetNamesTheAssignmentAndKeyPath) {
  EXPECT_TRUE(throws_config_error(
      [] { (void)app::load_app_config(kDefaultConfig, {"camera.hfov_deg=200"}); },
      {"--set camera.hfov_deg: camera.hfov_deg: "}));
}

}  // namespace
}  // namespace semex
