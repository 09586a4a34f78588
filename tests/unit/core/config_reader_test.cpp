// ConfigReader: typed, strict access to one map of the configuration. Wrong types, missing
// required keys, unknown keys and failed validate() calls are ConfigErrors that name the
// file (origin) and the full key path.

#include "semex/core/config/config_reader.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "semex/core/config/config_document.hpp"
#include "semex/core/errors.hpp"
#include "unit/core/config_test_support.hpp"

namespace semex {
namespace {

using test::TempDir;
using test::throws_config_error;

ConfigDocument doc_of(const std::string& yaml, const std::string& origin = "test.yaml") {
  return ConfigDocument::from_string(yaml, origin);
}

// A component config with a validate() as every Config struct has.
struct LimitConfig {
  double limit = 1.0;
  void validate() const { check_field(limit <= 10.0, "limit", "must be <= 10"); }
};

TEST(ConfigReaderTest, GetReadsEverySupportedType) {
  const ConfigDocument doc = doc_of(
      "flag: true\n"
      "count: -7\n"
      "ratio: 0.25\n"
      "gain: 1.5\n"
      "label: hello world\n"
      "doubles: [1.5, -2, 3e2]\n"
      "ints: [1, 2, 3]\n"
      "names: [a, b]\n"
      "vector: [1, 2.5, -3]\n"
      "array: [4, 5, 6]\n");
  ConfigReader r = doc.reader();
  bool flag = false;
  int count = 0;
  double ratio = 0.0;
  float gain = 0.0f;
  std::string label;
  std::vector<double> doubles;
  std::vector<int> ints;
  std::vector<std::string> names;
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();
  std::array<double, 3> array{};
  r.get("flag", flag)
      .get("count", count)
      .get("ratio", ratio)
      .get("gain", gain)
      .get("label", label)
      .get("doubles", doubles)
      .get("ints", ints)
      .get("names", names)
      .get("vector", vector)
      .get("array", array);
  EXPECT_NO_THROW(r.finish());
  EXPECT_TRUE(flag);
  EXPECT_EQ(count, -7);
  EXPECT_DOUBLE_EQ(ratio, 0.25);
  EXPECT_FLOAT_EQ(gain, 1.5f);
  EXPECT_EQ(label, "hello world");
  EXPECT_EQ(doubles, (std::vector<double>{1.5, -2.0, 300.0}));
  EXPECT_EQ(ints, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(vector, Eigen::Vector3d(1.0, 2.5, -3.0));
  EXPECT_EQ(array, (std::array<double, 3>{4.0, 5.0, 6.0}));
}

TEST(ConfigReaderTest, AbsentKeyKeepsTheDefault) {
  const ConfigDocument doc = doc_of("other: 1\n");
  ConfigReader r = doc.reader();
  int count = 42;
  Eigen::Vector3d v(1, 2, 3);
  r.get("count", count).get("v", v);
  EXPECT_EQ(count, 42);
  EXPECT_EQ(v, Eigen::Vector3d(1, 2, 3));
}

TEST(ConfigReaderTest, StringWhereANumberIsExpectedNamesFileAndKeyPath) {
  const ConfigDocument doc = doc_of("camera:\n  hfov_deg: wide\n", "camera.yaml");
  ConfigReader camera = doc.reader().child("camera");
  double hfov = 90.0;
  EXPECT_TRUE(throws_config_error([&] { camera.get("hfov_deg", hfov); },
                                  {"camera.yaml: camera.hfov_deg: expected a number"}));
  EXPECT_EQ(hfov, 90.0);  // left untouched
}

TEST(ConfigReaderTest, FractionWhereAnIntegerIsExpectedNamesKeyPath) {
  const ConfigDocument doc = doc_of("camera: {width: 512.5}\n", "camera.yaml");
  ConfigReader camera = doc.reader().child("camera");
  int width = 0;
  EXPECT_TRUE(throws_config_error([&] { camera.get("width", width); },
                                  {"camera.yaml: camera.width: expected an integer"}));
}

TEST(ConfigReaderTest, NonBooleanWhereABooleanIsExpectedNamesKeyPath) {
  const ConfigDocument doc = doc_of("scene: {lighting: {shadows: sometimes}}\n", "scene.yaml");
  ConfigReader lighting = doc.reader().child("scene").child("lighting");
  bool shadows = true;
  EXPECT_TRUE(throws_config_error([&] { lighting.get("shadows", shadows); },
                                  {"scene.yaml: scene.lighting.shadows: expected a boolean"}));
}

TEST(ConfigReaderTest, ListWhereAScalarIsExpectedNamesKeyPath) {
  const ConfigDocument doc = doc_of("camera: {width: [512, 288]}\n", "camera.yaml");
  ConfigReader camera = doc.reader().child("camera");
  int width = 0;
  EXPECT_TRUE(throws_config_error([&] { camera.get("width", width); },
                                  {"camera.yaml: camera.width: expected an integer"}));
}

TEST(ConfigReaderTest, MapWhereAScalarIsExpectedNamesKeyPath) {
  const ConfigDocument doc = doc_of("scene: {name: {first: a}}\n", "scene.yaml");
  ConfigReader scene = doc.reader().child("scene");
  std::string name;
  EXPECT_TRUE(throws_config_error([&] { scene.get("name", name); },
                                  {"scene.yaml: scene.name: expected a string"}));
}

TEST(ConfigReaderTest, ScalarWhereAMapIsExpectedNamesKeyPath) {
  const ConfigDocument doc = doc_of("camera: {mount: 3}\n", "camera.yaml");
  const ConfigReader camera = doc.reader().child("camera");
  EXPECT_TRUE(throws_config_error([&] { (void)camera.child("mount"); },
                                  {"camera.yaml: camera.mount: expected a map of keys"}));
}

TEST(ConfigReaderTest, TopLevelScalarWhereAMapIsExpectedNamesKey) {
  const ConfigDocument doc = doc_of("camera: 5\n", "camera.yaml");
  EXPECT_TRUE(throws_config_error([&] { (void)doc.reader().child("camera"); },
                                  {"camera.yaml: camera: expected a map of keys"}));
}

TEST(ConfigReaderTest, TwoNumbersWhereAThreeVectorIsExpectedNamesKeyPath) {
  const ConfigDocument doc = doc_of("camera: {mount: {translation: [0.1, 0.0]}}\n", "camera.yaml");
  ConfigReader mount = doc.reader().child("camera").child("mount");
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  std::array<double, 3> a{};
  EXPECT_TRUE(
      throws_config_error([&] { mount.get("translation", t); },
                          {"camera.yaml: camera.mount.translation: expected a list of 3 numbers"}));
  EXPECT_TRUE(
      throws_config_error([&] { mount.get("translation", a); },
                          {"camera.yaml: camera.mount.translation: expected a list of 3 numbers"}));
}

TEST(ConfigReaderTest, FourNumbersOrAScalarWhereAThreeVectorIsExpectedAreRejected) {
  const ConfigDocument doc = doc_of("a: [1, 2, 3, 4]\nb: 5\nc: [1, x, 3]\nd: [1, [2], 3]\n");
  ConfigReader r = doc.reader();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const char* key : {"a", "b", "c", "d"}) {
    SCOPED_TRACE(key);
    EXPECT_TRUE(throws_config_error([&] { r.get(key, v); },
                                    {std::string("test.yaml: ") + key + ": expected a list of 3"}));
  }
}

TEST(ConfigReaderTest, ScalarWhereAListIsExpectedNamesKeyPath) {
  const ConfigDocument doc = doc_of("scene: {tags: vessel}\n", "scene.yaml");
  ConfigReader scene = doc.reader().child("scene");
  std::vector<std::string> tags;
  // Only the start of the reason: its wording ("a list of a strings") is reported as a typo.
  EXPECT_TRUE(throws_config_error([&] { scene.get("tags", tags); },
                                  {"scene.yaml: scene.tags: expected a list"}));
}

TEST(ConfigReaderTest, WrongListItemNamesItsIndex) {
  const ConfigDocument doc = doc_of("classes: {ids: [0, 1, two, 3]}\n", "classes.yaml");
  ConfigReader classes = doc.reader().child("classes");
  std::vector<int> ids;
  EXPECT_TRUE(throws_config_error([&] { classes.get("ids", ids); },
                                  {"classes.yaml: classes.ids.2: expected an integer"}));
}

TEST(ConfigReaderTest, RequiredKeyMissingNamesKeyPath) {
  const ConfigDocument doc = doc_of("scene: {objects: [{type: box}]}\n", "scene.yaml");
  const auto items = doc.reader().child("scene").items("objects");
  ASSERT_EQ(items.size(), 1u);
  ConfigReader object = items[0];
  std::string type, class_name;
  object.require("type", type);
  EXPECT_EQ(type, "box");
  EXPECT_TRUE(throws_config_error([&] { object.require("class", class_name); },
                                  {"scene.yaml: scene.objects.0.class: required key is missing"}));
}

TEST(ConfigReaderTest, EmptyValueIsAnErrorNotTheDefault) {
  // `width:` alone is YAML null: the writer meant to set something, so it is reported
  // rather than silently replaced by the default (required or not).
  const ConfigDocument doc = doc_of("camera: {width: ~, height: }\n", "camera.yaml");
  ConfigReader camera = doc.reader().child("camera");
  int width = 7, height = 9;
  EXPECT_TRUE(throws_config_error([&] { camera.require("width", width); },
                                  {"camera.yaml: camera.width: empty value, expected an integer"}));
  EXPECT_TRUE(throws_config_error([&] { camera.get("height", height); },
                                  {"camera.yaml: camera.height: empty value"}));
  EXPECT_EQ(height, 9);
}

TEST(ConfigReaderTest, MissingRequiredKeyIsNotAlsoReportedAsUnknown) {
  const ConfigDocument doc = doc_of("a: 1\n");
  ConfigReader r = doc.reader();
  int a = 0, b = 0;
  r.get("a", a);
  EXPECT_THROW(r.require("b", b), ConfigError);
  EXPECT_NO_THROW(r.finish());
}

TEST(ConfigReaderTest, UnknownKeyNamesFileAndKeyPath) {
  const ConfigDocument doc = doc_of("camera: {width: 64}\nvehicel: {v_max: 1}\n", "default.yaml");
  const ConfigReader r = doc.reader();
  r.skip("camera");
  EXPECT_TRUE(throws_config_error([&] { r.finish(); }, {"default.yaml: vehicel: unknown key"}));
}

TEST(ConfigReaderTest, NestedUnknownKeyNamesFullKeyPath) {
  const ConfigDocument doc =
      doc_of("camera:\n  mount:\n    translation: [0, 0, 0]\n    foo: 1\n", "camera.yaml");
  ConfigReader mount = doc.reader().child("camera").child("mount");
  Eigen::Vector3d t;
  mount.get("translation", t);
  EXPECT_TRUE(
      throws_config_error([&] { mount.finish(); }, {"camera.yaml: camera.mount.foo: unknown key"}));
}

TEST(ConfigReaderTest, UnknownKeyInAListItemNamesItemIndex) {
  const ConfigDocument doc = doc_of(
      "scene:\n"
      "  objects:\n"
      "    - {type: box}\n"
      "    - {type: box}\n"
      "    - {type: box}\n"
      "    - {type: box, colour: red}\n",
      "scenes/shipyard.yaml");
  const auto items = doc.reader().child("scene").items("objects");
  ASSERT_EQ(items.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    ConfigReader item = items[i];
    std::string type;
    item.get("type", type);
    EXPECT_NO_THROW(item.finish());
  }
  ConfigReader item = items[3];
  std::string type;
  item.get("type", type);
  EXPECT_TRUE(throws_config_error([&] { item.finish(); },
                                  {"scenes/shipyard.yaml: scene.objects.3.colour: unknown key"}));
}

TEST(ConfigReaderTest, ListItemThatIsNotAMapNamesItemIndex) {
  const ConfigDocument doc = doc_of("scene: {objects: [{type: box}, box]}\n", "scene.yaml");
  const ConfigReader scene = doc.reader().child("scene");
  EXPECT_TRUE(throws_config_error([&] { (void)scene.items("objects"); },
                                  {"scene.yaml: scene.objects.1: expected a map of keys"}));
}

TEST(ConfigReaderTest, ItemsOfAScalarNamesKeyPath) {
  const ConfigDocument doc = doc_of("scene: {objects: 3}\n", "scene.yaml");
  const ConfigReader scene = doc.reader().child("scene");
  EXPECT_TRUE(throws_config_error([&] { (void)scene.items("objects"); },
                                  {"scene.yaml: scene.objects: expected a list"}));
}

TEST(ConfigReaderTest, MissingChildIsAnEmptyMapSoDefaultsApply) {
  const ConfigDocument doc = doc_of("other: 1\n");
  ConfigReader camera = doc.reader().child("camera");
  int width = 512;
  camera.get("width", width);
  EXPECT_EQ(width, 512);
  EXPECT_TRUE(camera.keys().empty());
  EXPECT_NO_THROW(camera.finish());
  EXPECT_EQ(camera.path(), "camera");
}

TEST(ConfigReaderTest, SkippedKeyIsNotReportedAsUnknown) {
  const ConfigDocument doc = doc_of("a: 1\nb: {c: 2}\n");
  ConfigReader r = doc.reader();
  int a = 0;
  r.get("a", a);
  r.skip("b");
  EXPECT_NO_THROW(r.finish());
}

TEST(ConfigReaderTest, CopiesShareWhatWasRead) {
  const ConfigDocument doc = doc_of("a: 1\nb: 2\n");
  const ConfigReader r = doc.reader();
  ConfigReader copy = r;
  int a = 0, b = 0;
  copy.get("a", a).get("b", b);
  EXPECT_NO_THROW(r.finish());
}

TEST(ConfigReaderTest, HasIsTrueForEveryWrittenKey) {
  const ConfigDocument doc = doc_of("a: 1\nb: ~\nc: {d: 2}\n");
  const ConfigReader r = doc.reader();
  EXPECT_TRUE(r.has("a"));
  EXPECT_TRUE(r.has("b"));  // written, if empty: get() reports it
  EXPECT_TRUE(r.has("c"));
  EXPECT_FALSE(r.has("missing"));
  EXPECT_FALSE(r.child("c").has("c"));
}

TEST(ConfigReaderTest, KeysAreInDocumentOrder) {
  const ConfigDocument doc = doc_of("materials: {zinc: {}, alu: {}, brass: {}}\n");
  EXPECT_EQ(doc.reader().child("materials").keys(),
            (std::vector<std::string>{"zinc", "alu", "brass"}));
}

TEST(ConfigReaderTest, ValidateTurnsAnInvalidFieldIntoFileAndKeyPath) {
  const ConfigDocument doc = doc_of("planner: {limit: 20}\n", "planner.yaml");
  ConfigReader r = doc.reader().child("planner");
  LimitConfig c;
  r.get("limit", c.limit);
  EXPECT_TRUE(
      throws_config_error([&] { r.validate(c); }, {"planner.yaml: planner.limit: must be <= 10"}));
  c.limit = 5.0;
  EXPECT_NO_THROW(r.validate(c));
}

TEST(ConfigReaderTest, FailNamesOriginAndKeyPath) {
  const ConfigDocument doc = doc_of("scene: {workspace: {max: [1, 1, 1]}}\n", "scene.yaml");
  const ConfigReader ws = doc.reader().child("scene").child("workspace");
  EXPECT_TRUE(throws_config_error([&] { ws.fail("max", "too small"); },
                                  {"scene.yaml: scene.workspace.max: too small"}));
}

TEST(ConfigReaderTest, KeyPathJoinsThePathAndKey) {
  const ConfigDocument doc = doc_of("a: {b: {c: 1}}\n");
  const ConfigReader r = doc.reader();
  EXPECT_EQ(r.key_path("a"), "a");
  EXPECT_EQ(r.child("a").child("b").key_path("c"), "a.b.c");
  EXPECT_EQ(r.child("a").key_path(""), "a");
}

TEST(ConfigReaderTest, OriginOfAKeyWithoutOwnOriginIsItsLongestRecordedPrefix) {
  const ConfigDocument doc = doc_of("camera: {mount: {translation: [0, 0, 0]}}\n", "camera.yaml");
  const ConfigReader mount = doc.reader().child("camera").child("mount");
  EXPECT_EQ(mount.origin_of("translation"), "camera.yaml");
  EXPECT_EQ(mount.origin_of("not_there"), "camera.yaml");  // falls back to camera.mount
  // A key no file sets is named by the document's root, where it would go.
  EXPECT_EQ(doc.reader().origin_of("nowhere"), "camera.yaml");
}

TEST(ConfigReaderTest, AKeyMissingFromAnIncludedTreeIsNamedByTheRootFile) {
  TempDir dir;
  dir.write("camera.yaml", "camera: {width: 64}\n");
  const auto root = dir.write("root.yaml", "include: [camera.yaml]\n");
  const ConfigDocument doc = ConfigDocument::load(root);
  EXPECT_EQ(doc.reader().child("camera").origin_of("height"), "camera.yaml");
  EXPECT_EQ(doc.reader().origin_of("classes"), "root.yaml");
}

TEST(ConfigReaderTest, ResolvePathIsRelativeToTheFileThatWroteTheKey) {
  TempDir dir;
  dir.write("sub/scene.yaml", "scene: {name: x, file: meshes/hull.obj}\n");
  const auto root = dir.write("root.yaml", "include: [sub/scene.yaml]\nroot_file: a.obj\n");
  ConfigDocument doc = ConfigDocument::load(root);
  const ConfigReader scene = doc.reader().child("scene");
  const std::filesystem::path resolved = scene.resolve_path("file", "meshes/../meshes/hull.obj");
  EXPECT_EQ(resolved.filename(), "hull.obj");
  EXPECT_EQ(resolved.parent_path().filename(), "meshes");
  EXPECT_TRUE(
      std::filesystem::equivalent(resolved.parent_path().parent_path(), dir.path() / "sub"));
  EXPECT_EQ(scene.resolve_path("file", "/abs/hull.obj"), "/abs/hull.obj");
  const std::filesystem::path at_root = doc.reader().resolve_path("root_file", "a.obj");
  EXPECT_TRUE(std::filesystem::equivalent(at_root.parent_path(), dir.path()));
  doc.set("scene.file=here.obj");
  EXPECT_EQ(std::filesystem::path(doc.reader().child("scene").resolve_path("file", "here.obj")),
            std::filesystem::current_path() / "here.obj");
}

}  // namespace
}  // namespace semex
