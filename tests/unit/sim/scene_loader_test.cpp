#include "semex/sim/scene_loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "semex/core/config/config_document.hpp"
#include "semex/core/config/config_reader.hpp"
#include "semex/core/errors.hpp"
#include "semex/sim/mesh_loader.hpp"
#include "semex/sim/primitive_meshes.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHeader = R"(
scene:
  workspace: {min: [0, 0, 0], max: [10, 10, 5]}
  materials:
    grey: {base_colour: [128, 128, 128], texture: concrete}
  objects:
)";

Scene load(const std::string& objects, const fs::path& dir) {
  const fs::path file = dir / "scene.yaml";
  {
    std::ofstream out(file);
    out << kHeader << objects;
  }
  const ConfigDocument doc = ConfigDocument::load(file);
  const ConfigReader root = doc.reader();
  Scene scene = load_scene(root, ClassSet::shipyard_default());
  root.finish();
  return scene;
}

std::string error_of(const std::string& objects, const fs::path& dir) {
  try {
    (void)load(objects, dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

class SceneLoader : public ::testing::Test {
 protected:
  test::TempDir temp_;  // removed with everything in it after the test
  const std::filesystem::path dir_ = temp_.path();
};

TEST_F(SceneLoader, BuildsBoxesCylindersAndHullsWithTheirClasses) {
  const Scene s = load(R"(
    - {name: ground, type: box, class: floor, material: grey, min: [0, 0, -1], max: [10, 10, 0]}
    - {name: post, type: cylinder, class: unknown, base: [5, 5, 0], radius: 0.5, height: 2}
    - {name: ship, type: hull, class: vessel, stern_keel: [1, 5, 0.5], length: 8, beam: 3, depth: 2, sheer: 0.2}
)",
                       dir_);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].class_id, 1);
  EXPECT_EQ(s.objects[1].class_id, 4);
  EXPECT_EQ(s.objects[2].class_id, 2);
  EXPECT_EQ(s.objects[0].triangle_count, 12);
  EXPECT_NEAR(s.objects[1].bounds.max.z(), 2.0f, 1e-5f);
  EXPECT_NEAR(s.objects[2].bounds.min.x(), 1.0f, 1e-4f);
  EXPECT_NEAR(s.objects[2].bounds.max.x(), 9.0f, 1e-4f);
  EXPECT_NEAR(s.objects[2].bounds.max.y() - s.objects[2].bounds.min.y(), 3.0f, 1e-3f);
  EXPECT_TRUE(s.inside_solid({5.0f, 5.0f, 1.0f}));   // inside the post
  EXPECT_TRUE(s.inside_solid({5.0f, 2.0f, -0.5f}));  // inside the ground
  EXPECT_FALSE(s.inside_solid({5.0f, 2.0f, 1.0f}));
}

TEST_F(SceneLoader, RepeatPlacesCopiesAtOffsets) {
  const Scene s = load(R"(
    - {name: crate, type: box, class: unknown, centre: [1, 1, 0.5], size: [1, 1, 1],
       repeat: {count: 3, offset: [2, 0, 0]}}
)",
                       dir_);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[2].name, "crate_2");
  EXPECT_NEAR(s.objects[2].centre.x(), 5.0, 1e-12);
  EXPECT_NEAR(s.objects[2].bounds.min.x(), 4.5f, 1e-5f);
  EXPECT_TRUE(s.inside_solid({5.0f, 1.0f, 0.5f}));
}

TEST_F(SceneLoader, LoadsMeshObjectsFromPlyAndObjFiles) {
  write_ply(dir_ / "crate.ply", make_box_mesh({0, 0, 0.5}, {0.5, 0.5, 0.5}, 0.0));
  {
    std::ofstream obj(dir_ / "tri.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  }
  const Scene s = load(R"(
    - {name: crate, type: mesh, class: unknown, file: crate.ply, position: [3, 3, 0], yaw_deg: 90, scale: 2, solid: true}
    - {name: sheet, type: mesh, class: vessel, file: tri.obj}
)",
                       dir_);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].triangle_count, 12);
  EXPECT_NEAR(s.objects[0].bounds.min.x(), 2.0f, 1e-5f);  // 1 m box scaled by 2 around x = 3
  EXPECT_NEAR(s.objects[0].bounds.max.z(), 2.0f, 1e-5f);
  EXPECT_TRUE(s.objects[0].solid);
  EXPECT_TRUE(s.inside_solid({3.0f, 3.0f, 1.0f}));  // parity test on the closed mesh
  EXPECT_FALSE(s.objects[1].solid);                 // meshes are open unless said otherwise
  EXPECT_EQ(s.objects[1].class_id, 2);
}

TEST_F(SceneLoader, ErrorsNameTheFileAndKeyPath) {
  EXPECT_NE(error_of("    - {type: box, class: boat, min: [0,0,0], max: [1,1,1]}\n", dir_)
                .find("scene.objects.0.class: unknown class 'boat'"),
            std::string::npos);
  EXPECT_NE(
      error_of("    - {type: box, class: floor, material: gold, min: [0,0,0], max: [1,1,1]}\n",
               dir_)
          .find("scene.objects.0.material"),
      std::string::npos);
  EXPECT_NE(error_of("    - {type: sphere, class: floor}\n", dir_).find("scene.objects.0.type"),
            std::string::npos);
  EXPECT_NE(error_of("    - {type: box, class: floor, min: [0,0,0], max: [1,-1,1]}\n", dir_)
                .find("scene.objects.0.max"),
            std::string::npos);
  EXPECT_NE(
      error_of("    - {type: box, class: floor, min: [0,0,0], max: [1,1,1], colour: red}\n", dir_)
          .find("scene.objects.0.colour: unknown key"),
      std::string::npos);
  const std::string missing =
      error_of("    - {type: mesh, class: vessel, file: nowhere.ply}\n", dir_);
  EXPECT_NE(missing.find("scene.yaml: scene.objects.0.file"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere.ply"), std::string::npos) << missing;
  EXPECT_NE(error_of("", dir_).find("scene.objects: a scene needs at least one object"),
            std::string::npos);
}

TEST_F(SceneLoader, RejectsNonFiniteOrHugeGeometryNamingTheKey) {
  {
    std::ofstream obj(dir_ / "tri.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  }
  // Each of these once loaded as an object with no triangles (NaN normals are dropped), or
  // overflowed float; 1e300 is finite as a double but not as a float.
  const std::pair<const char*, const char*> cases[] = {
      {"{type: box, class: vessel, centre: [.nan, 1, 1], size: [1, 1, 1]}", "objects.0.centre"},
      {"{type: box, class: vessel, centre: [1, 1, 1], size: [1, 1, 1], yaw_deg: .inf}",
       "objects.0.yaw_deg"},
      {"{type: box, class: vessel, centre: [1, 1, 1], size: [.inf, 1, 1]}", "objects.0.size"},
      {"{type: box, class: vessel, min: [-.inf, 0, 0], max: [1, 1, 1]}", "objects.0.min"},
      {"{type: box, class: vessel, min: [0, 0, 0], max: [.inf, 1, 1]}", "objects.0.max"},
      {"{type: box, class: vessel, min: [0, 0, 0], max: [1.0e300, 1, 1]}", "objects.0.max"},
      {"{type: cylinder, class: vessel, base: [1, .nan, 0], radius: 1, height: 2}",
       "objects.0.base"},
      {"{type: cylinder, class: vessel, base: [1, 1, 0], radius: .inf, height: 2}",
       "objects.0.radius"},
      {"{type: hull, class: vessel, stern_keel: [1.0e300, 5, 1], length: 8, beam: 3, depth: 2}",
       "objects.0.stern_keel"},
      {"{type: mesh, class: vessel, file: tri.obj, position: [.nan, 0, 0]}", "objects.0.position"},
      {"{type: mesh, class: vessel, file: tri.obj, yaw_deg: .nan}", "objects.0.yaw_deg"},
      {"{type: mesh, class: vessel, file: tri.obj, scale: 1.0e300}", "objects.0.scale"},
      {"{type: box, class: vessel, min: [0, 0, 0], max: [1, 1, 1], repeat: {count: 3, offset: "
       "[.nan, 0, 0]}}",
       "objects.0.repeat.offset: must be finite"},
      {"{type: box, class: vessel, min: [0, 0, 0], max: [1, 1, 1], repeat: {count: 3, offset: "
       "[6.0e5, 0, 0]}}",
       "objects.0.repeat.offset: puts the last of 3 copies beyond"},
  };
  for (const auto& [object, key] : cases) {
    const std::string message = error_of("    - " + std::string(object) + "\n", dir_);
    EXPECT_NE(message.find(std::string("scene.yaml: scene.") + key), std::string::npos)
        << object << " -> " << message;
  }
}

TEST_F(SceneLoader, RejectsNonFiniteMaterialBandHeight) {
  const fs::path file = dir_ / "band.yaml";
  {
    std::ofstream out(file);
    out << "scene:\n  materials:\n    grey: {base_colour: [128, 128, 128], band_below_z: .nan}\n"
           "  objects:\n    - {type: box, class: floor, min: [0, 0, 0], max: [1, 1, 1]}\n";
  }
  const ConfigDocument doc = ConfigDocument::load(file);
  try {
    (void)load_scene(doc.reader(), ClassSet::shipyard_default());
    ADD_FAILURE() << "band_below_z: .nan accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("band.yaml: scene.materials.grey.band_below_z"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(SceneLoader, ObjectLeftWithoutTrianglesIsAnErrorNamingIt) {
  // Finite, positive, in range, and yet every face of this box has collinear float corners.
  const std::string message = error_of(R"(
    - {name: ground, type: box, class: floor, min: [0, 0, -1], max: [10, 10, 0]}
    - {name: needle, type: box, class: unknown, centre: [5, 5, 0.5], size: [1.0e-30, 1.0e-30, 1]}
)",
                                       dir_);
  EXPECT_NE(message.find("scene.yaml: scene.objects.1: object 'needle' has no triangle"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace semex
