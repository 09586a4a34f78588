// Map pictures: top-view pixels at hand-computed positions and shades; a perspective cube at
// the image centre in its class colour and face shades; z-buffering; near-plane clipping;
// the PNG files.

#include "semex/mapping/map_picture.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "semex/core/errors.hpp"
#include "support/class_log_probs.hpp"
#include "support/temp_dir.hpp"

namespace semex {
namespace {

using test::log_of;

namespace fs = std::filesystem;

// RGB; in the BGR images: class 1 = (50, 100, 200), class 2 = (128, 255, 0).
const ClassColours kPictureColours = {{10, 20, 30}, {200, 100, 50}, {0, 255, 128}};
const cv::Vec3b kBackground{224, 224, 224};  // the views' default

// An occupied voxel at (x, y, z) of class `cls` (K = 3), or free when !occupied.
void add_voxel(SemanticOcTree& tree, double x, double y, double z, int cls, bool occupied = true) {
  const octomap::OcTreeKey key = tree.coordToKey(x, y, z);
  tree.setNodeValue(key, occupied ? 2.0f : -2.0f);
  ClassArray l = log_of({0.1f, 0.1f, 0.1f});
  l[cls] = std::log(0.8f);
  EXPECT_TRUE(tree.integrate_class_log_likelihood(key, l));
}

int count_colour(const cv::Mat& image, cv::Vec3b colour) {
  int n = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) n += image.at<cv::Vec3b>(r, c) == colour;
  }
  return n;
}

// -- top view ---------------------------------------------------------------------------------

class MapTopViewTest : public ::testing::Test {
 protected:
  MapTopViewTest() : tree_(0.1, 3) {
    add_voxel(tree_, 0.05, 0.05, 0.05, 1);  // top at z = 0.1
    add_voxel(tree_, 0.55, 0.55, 0.05, 1);  // a column: low class 1 ...
    add_voxel(tree_, 0.55, 0.55, 0.85, 2);  // ... under high class 2 (top z = 0.9)
    add_voxel(tree_, 0.25, 0.25, 1.55, 2);  // above the workspace
    add_voxel(tree_, 1.55, 0.05, 0.05, 2);  // beside the workspace
    add_voxel(tree_, 0.75, 0.75, 0.45, 2, /*occupied=*/false);
  }
  SemanticOcTree tree_;
  const Eigen::AlignedBox3f workspace_{Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 1)};
};

TEST_F(MapTopViewTest, ShowsHighestOccupiedVoxelPerColumnDarkenedByHeight) {
  const cv::Mat top =
      render_top_view(tree_, kPictureColours, workspace_, {.metres_per_pixel = 0.1});
  ASSERT_EQ(top.type(), CV_8UC3);
  ASSERT_EQ(top.size(), cv::Size(10, 10));
  // (0.05, 0.05): column 0, row 9 (image up = +y). Shade 0.4 + 0.6 * 0.1 = 0.46 of class 1.
  EXPECT_EQ(top.at<cv::Vec3b>(9, 0), cv::Vec3b(23, 46, 92));
  // (0.55, 0.55): column 5, row 4; the high voxel wins: 0.4 + 0.6 * 0.9 = 0.94 of class 2.
  EXPECT_EQ(top.at<cv::Vec3b>(4, 5), cv::Vec3b(120, 240, 0));
  // Above the workspace, free, and empty columns: background.
  EXPECT_EQ(top.at<cv::Vec3b>(7, 2), kBackground);
  EXPECT_EQ(top.at<cv::Vec3b>(2, 7), kBackground);
  EXPECT_EQ(count_colour(top, kBackground), 98);
}

TEST_F(MapTopViewTest, WidthSetsTheGroundSampling) {
  // 20 pixels over 1 m: 0.05 m per pixel, a voxel covers 2 x 2 pixels.
  const cv::Mat top = render_top_view(tree_, kPictureColours, workspace_, {.width = 20});
  ASSERT_EQ(top.size(), cv::Size(20, 20));
  for (const cv::Point p :
       {cv::Point(0, 18), cv::Point(1, 18), cv::Point(0, 19), cv::Point(1, 19)}) {
    EXPECT_EQ(top.at<cv::Vec3b>(p), cv::Vec3b(23, 46, 92)) << p;
  }
  EXPECT_EQ(top.at<cv::Vec3b>(19, 2), kBackground);
  EXPECT_EQ(top.at<cv::Vec3b>(17, 0), kBackground);
  EXPECT_EQ(count_colour(top, kBackground), 400 - 8);
}

TEST_F(MapTopViewTest, VoxelSmallerThanAPixelMarksThePixelOfItsCentre) {
  // 0.25 m pixels: no pixel centre lies inside a 0.1 m voxel.
  const cv::Mat top =
      render_top_view(tree_, kPictureColours, workspace_, {.metres_per_pixel = 0.25});
  ASSERT_EQ(top.size(), cv::Size(4, 4));
  EXPECT_EQ(top.at<cv::Vec3b>(3, 0), cv::Vec3b(23, 46, 92));   // (0.05, 0.05)
  EXPECT_EQ(top.at<cv::Vec3b>(1, 2), cv::Vec3b(120, 240, 0));  // (0.55, 0.55)
  EXPECT_EQ(count_colour(top, kBackground), 14);
}

TEST_F(MapTopViewTest, RejectsBadViews) {
  EXPECT_THROW(
      (void)render_top_view(tree_, kPictureColours, workspace_, {.metres_per_pixel = -1.0}),
      InvalidField);
  EXPECT_THROW((void)render_top_view(tree_, kPictureColours, workspace_, {.width = 0}),
               InvalidField);
  const Eigen::AlignedBox3f inverted(Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 1));
  EXPECT_THROW((void)render_top_view(tree_, kPictureColours, inverted), std::invalid_argument);
  EXPECT_THROW(
      (void)render_top_view(tree_, kPictureColours, workspace_, {.metres_per_pixel = 1e-6}),
      std::invalid_argument);  // a million pixels a side
}

// -- perspective ------------------------------------------------------------------------------

PerspectiveView small_view(Eigen::Vector3f eye, Eigen::Vector3f target) {
  PerspectiveView v;
  v.eye = eye;
  v.target = target;
  v.vertical_fov_deg = 40.0f;
  v.width = 64;
  v.height = 48;
  return v;
}

cv::Vec3b shade(cv::Vec3b bgr, float factor) {
  return {cv::saturate_cast<uchar>(bgr[0] * factor), cv::saturate_cast<uchar>(bgr[1] * factor),
          cv::saturate_cast<uchar>(bgr[2] * factor)};
}

const cv::Vec3b kClass1{50, 100, 200};
const cv::Vec3b kClass2{128, 255, 0};

TEST(MapPerspectiveTest, CubeFacingTheCameraLandsAtTheImageCentre) {
  SemanticOcTree tree(0.1, 3);
  add_voxel(tree, 0.05, 0.05, 0.05, 2);
  // Looking along +y at the cube centre from 0.5 m: only the -y face is visible, 0.45 m
  // away. focal = 24 / tan(20 deg) = 65.94 px; the face's half width 0.05 m spans
  // 65.94 * 0.05 / 0.45 = 7.33 px around the centre (32, 24): pixel centres 25.5 .. 38.5
  // (columns 25..38) and rows 17..30.
  const cv::Mat img = render_perspective(tree, kPictureColours,
                                         small_view({0.05f, -0.45f, 0.05f}, {0.05f, 0.05f, 0.05f}));
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.size(), cv::Size(64, 48));
  const cv::Vec3b face = shade(kClass2, kFaceShade[3]);  // -y face: (79, 158, 0)
  EXPECT_EQ(face, cv::Vec3b(79, 158, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(24, 32), face);
  EXPECT_EQ(img.at<cv::Vec3b>(24, 25), face);
  EXPECT_EQ(img.at<cv::Vec3b>(24, 38), face);
  EXPECT_EQ(img.at<cv::Vec3b>(24, 24), kBackground);
  EXPECT_EQ(img.at<cv::Vec3b>(24, 39), kBackground);
  EXPECT_EQ(img.at<cv::Vec3b>(17, 32), face);
  EXPECT_EQ(img.at<cv::Vec3b>(30, 32), face);
  EXPECT_EQ(img.at<cv::Vec3b>(16, 32), kBackground);
  EXPECT_EQ(img.at<cv::Vec3b>(31, 32), kBackground);
  EXPECT_EQ(count_colour(img, face), 14 * 14);
  EXPECT_EQ(count_colour(img, kBackground), 64 * 48 - 14 * 14);
}

TEST(MapPerspectiveTest, ObliqueViewShowsThreeFacesInDistinctShades) {
  SemanticOcTree tree(0.1, 3);
  add_voxel(tree, 0.05, 0.05, 0.05, 2);
  const Eigen::Vector3f c(0.05f, 0.05f, 0.05f);
  // From (+x, -y, +z): the +x, -y and +z faces face the eye. The line of sight to the centre
  // has its largest component along z, so it enters through the top face.
  const cv::Mat img = render_perspective(tree, kPictureColours,
                                         small_view(c + Eigen::Vector3f(0.3f, -0.36f, 0.45f), c));
  EXPECT_EQ(img.at<cv::Vec3b>(24, 32), shade(kClass2, kFaceShade[4]));
  EXPECT_GT(count_colour(img, shade(kClass2, kFaceShade[0])), 0);  // +x
  EXPECT_GT(count_colour(img, shade(kClass2, kFaceShade[3])), 0);  // -y
  EXPECT_GT(count_colour(img, shade(kClass2, kFaceShade[4])), 0);  // +z
  const int drawn = 64 * 48 - count_colour(img, kBackground);
  EXPECT_EQ(drawn, count_colour(img, shade(kClass2, kFaceShade[0])) +
                       count_colour(img, shade(kClass2, kFaceShade[3])) +
                       count_colour(img, shade(kClass2, kFaceShade[4])));
}

TEST(MapPerspectiveTest, NearerCubeHidesTheFartherOneWhateverTheDrawOrder) {
  SemanticOcTree tree(0.1, 3);
  add_voxel(tree, 0.05, 0.05, 0.05, 1);
  add_voxel(tree, 0.05, 0.55, 0.05, 2);
  const Eigen::Vector3f a(0.05f, 0.05f, 0.05f), b(0.05f, 0.55f, 0.05f);
  const cv::Mat from_a_side =
      render_perspective(tree, kPictureColours, small_view({0.05f, -0.45f, 0.05f}, b));
  EXPECT_EQ(from_a_side.at<cv::Vec3b>(24, 32), shade(kClass1, kFaceShade[3]));
  EXPECT_EQ(count_colour(from_a_side, shade(kClass2, kFaceShade[3])), 0);
  const cv::Mat from_b_side =
      render_perspective(tree, kPictureColours, small_view({0.05f, 1.05f, 0.05f}, a));
  EXPECT_EQ(from_b_side.at<cv::Vec3b>(24, 32), shade(kClass2, kFaceShade[2]));
  EXPECT_EQ(count_colour(from_b_side, shade(kClass1, kFaceShade[2])), 0);
}

TEST(MapPerspectiveTest, ClipsGeometryBehindTheCamera) {
  SemanticOcTree tree(0.1, 3);
  // A row of voxels at x in [0.2, 0.3) from y = -1 to 1, passing beside and behind the eye.
  for (int i = 0; i < 20; ++i) add_voxel(tree, 0.25, -0.95 + 0.1 * i, 0.05, i % 2 + 1);
  const cv::Mat img =
      render_perspective(tree, kPictureColours, small_view({0, 0, 0.05f}, {0, 1, 0.05f}));
  // Everything ahead lies right of the optical axis; geometry behind the camera, if it were
  // projected without clipping, would land mirrored on the left.
  EXPECT_EQ(count_colour(img(cv::Rect(0, 0, 32, 48)), kBackground), 32 * 48);
  EXPECT_LT(count_colour(img(cv::Rect(32, 0, 32, 48)), kBackground), 32 * 48);

  // Looking away from a cube: nothing drawn.
  SemanticOcTree behind(0.1, 3);
  add_voxel(behind, 0.05, 0.05, 0.05, 2);
  const cv::Mat away = render_perspective(behind, kPictureColours,
                                          small_view({0.05f, 0.5f, 0.05f}, {0.05f, 1.5f, 0.05f}));
  EXPECT_EQ(count_colour(away, kBackground), 64 * 48);
}

TEST(MapPerspectiveTest, BoundsLimitTheDrawnVoxels) {
  SemanticOcTree tree(0.1, 3);
  add_voxel(tree, 0.05, 0.05, 0.05, 2);
  PerspectiveView v = small_view({0.05f, -0.45f, 0.05f}, {0.05f, 0.05f, 0.05f});
  v.bounds = Eigen::AlignedBox3f(Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(2, 2, 2));
  EXPECT_EQ(count_colour(render_perspective(tree, kPictureColours, v), kBackground), 64 * 48);
}

TEST(MapPerspectiveTest, RejectsDegenerateCameras) {
  const SemanticOcTree tree(0.1, 3);
  EXPECT_THROW((void)render_perspective(tree, kPictureColours, small_view({1, 1, 1}, {1, 1, 1})),
               InvalidField);
  EXPECT_THROW((void)render_perspective(tree, kPictureColours, small_view({0, 0, 5}, {0, 0, 0})),
               InvalidField);  // looking straight down with up = +z
  PerspectiveView v = small_view({0, -1, 0}, {0, 0, 0});
  v.width = 0;
  EXPECT_THROW((void)render_perspective(tree, kPictureColours, v), InvalidField);
}

// -- files ------------------------------------------------------------------------------------

TEST(MapPicturesTest, WritesBothPicturesAtomically) {
  test::TempDir temp;
  SemanticOcTree tree(0.1, 3);
  add_voxel(tree, 0.55, 0.55, 0.25, 2);
  const Eigen::AlignedBox3f workspace(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 2, 1));
  const fs::path dir = temp.path() / "pictures";
  write_map_pictures(tree, kPictureColours, workspace, dir);
  const cv::Mat perspective = cv::imread((dir / "map_perspective.png").string());
  const cv::Mat top = cv::imread((dir / "map_top.png").string());
  EXPECT_EQ(perspective.size(), cv::Size(1024, 768));
  EXPECT_EQ(top.size(), cv::Size(1024, 2048));  // 1 m / 1024 px, 2 m in y
  EXPECT_LT(count_colour(perspective, kBackground), 1024 * 768) << "the voxel is in view";
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u) << "no temporary left behind";

  // A directory that cannot be created: IoError naming it.
  const fs::path blocked = temp.write("a_file", "x") / "pictures";
  try {
    write_map_pictures(tree, kPictureColours, workspace, blocked);
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
  }
}

TEST(MapPicturesTest, RendersFiftyThousandVoxelsQuickly) {
  // A 250 x 200 height field of single voxels (heights vary, so nothing prunes).
  SemanticOcTree tree(0.1, 3);
  for (int i = 0; i < 250; ++i) {
    for (int j = 0; j < 200; ++j) {
      const double z = 0.05 + 0.1 * ((i * 7 + j * 3) % 10);
      tree.setNodeValue(tree.coordToKey(0.05 + 0.1 * i, 0.05 + 0.1 * j, z), 2.0f);
    }
  }
  ASSERT_EQ(tree.getNumLeafNodes(), 50000u);
  const Eigen::AlignedBox3f workspace(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(25, 20, 1));
  const auto start = std::chrono::steady_clock::now();
  const cv::Mat perspective = render_perspective(tree, kPictureColours, overview_camera(workspace));
  const cv::Mat top =
      render_top_view(tree, kPictureColours, workspace, {.metres_per_pixel = 0.025});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("render_seconds", std::to_string(seconds));
  // The field is at the image centre and covers the whole top view (no timing assertion:
  // sanitizer and debug builds are slower; the ~1 s budget is checked on Release by hand).
  EXPECT_NE(perspective.at<cv::Vec3b>(384, 512), kBackground);
  ASSERT_EQ(top.size(), cv::Size(1000, 800));
  EXPECT_EQ(count_colour(top, kBackground), 0);
}

}  // namespace
}  // namespace semex
