#include "semex/sim/renderer.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include "semex/sim/scene.hpp"
#include "unit/sim/test_scenes.hpp"

namespace semex {
namespace {

using test::add_box;
using test::add_floor;
using test::kFloor;
using test::kHarborWall;
using test::kSky;
using test::kUnknown;
using test::kVessel;
using test::look_along;
using test::look_at;
using test::small_camera;

constexpr double kRelTol = 1e-4;
constexpr std::uint64_t kRenderSeed = 1234;

double radians_of(double d) { return d * std::numbers::pi / 180.0; }

float depth_at(const RenderedImages& im, int u, int v) { return im.depth.at<float>(v, u); }
int label_at(const RenderedImages& im, int u, int v) { return im.labels.at<std::uint8_t>(v, u); }

void expect_formats(const RenderedImages& im, const CameraConfig& c) {
  EXPECT_EQ(im.bgr.type(), CV_8UC3);
  EXPECT_EQ(im.depth.type(), CV_32FC1);
  EXPECT_EQ(im.labels.type(), CV_8UC1);
  for (const cv::Mat* m : {&im.bgr, &im.depth, &im.labels}) {
    EXPECT_EQ(m->cols, c.width);
    EXPECT_EQ(m->rows, c.height);
  }
}

// Depth and labels agree: a return is never sky, and sky never has a return.
void expect_labels_agree_with_depth(const RenderedImages& im, int sky = kSky) {
  int bad = 0;
  for (int v = 0; v < im.depth.rows; ++v) {
    for (int u = 0; u < im.depth.cols; ++u) {
      const float d = depth_at(im, u, v);
      if (!std::isfinite(d) || d < 0.0f) ++bad;
      if (d > 0.0f && label_at(im, u, v) == sky) ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
}

// A wall whose front face is the plane through `face_centre` with unit normal towards
// -`facing` (horizontal); the wall is 80 m x 80 m, 1 m thick.
void add_wall(Scene& s, int class_id, const Eigen::Vector3d& face_centre, double heading) {
  const Eigen::Vector3d facing(std::cos(heading), std::sin(heading), 0.0);
  add_box(s, "wall", class_id, face_centre + 0.5 * facing, Eigen::Vector3d(0.5, 40.0, 40.0),
          heading);
}

// ---------------------------------------------------------------------------------------
// Depth of planes against the analytic value.

TEST(RendererDepth, WallFacingTheCameraHasConstantDepth) {
  const CameraConfig cam = small_camera();
  for (const double heading_deg : {0.0, 35.0, -120.0}) {
    for (const double d : {0.5, 2.0, 5.0}) {
      const double h = radians_of(heading_deg);
      const Eigen::Vector3d facing(std::cos(h), std::sin(h), 0.0);
      const Eigen::Vector3d face_centre(3.0, -1.0, 2.0);
      Scene s = test::empty_scene();
      add_wall(s, kHarborWall, face_centre, h);
      const Renderer r(s, cam);
      // The camera sits d in front of the face, off its centre (lateral offset does not
      // change the perpendicular distance), looking along the face normal.
      const Eigen::Vector3d lateral(-std::sin(h), std::cos(h), 0.0);
      const Eigen::Vector3d eye =
          face_centre - d * facing + 1.3 * lateral + Eigen::Vector3d(0, 0, -0.7);
      const RenderedImages im = r.render(look_along(eye, facing), kRenderSeed);
      expect_formats(im, cam);
      int bad_depth = 0, bad_label = 0;
      for (int v = 0; v < cam.height; ++v) {
        for (int u = 0; u < cam.width; ++u) {
          if (std::abs(depth_at(im, u, v) - d) > kRelTol * d) ++bad_depth;
          if (label_at(im, u, v) != kHarborWall) ++bad_label;
        }
      }
      EXPECT_EQ(bad_depth, 0) << "heading " << heading_deg << " d " << d << " centre depth "
                              << depth_at(im, cam.width / 2, cam.height / 2);
      EXPECT_EQ(bad_label, 0) << "heading " << heading_deg << " d " << d;
    }
  }
}

TEST(RendererDepth, FloorSeenFromAPitchedCameraMatchesRayPlaneIntersection) {
  const CameraConfig cam = small_camera(160, 120, 90.0);
  Scene s = test::empty_scene();
  add_floor(s);
  const Renderer r(s, cam);
  const PinholeCamera& K = r.camera();
  // (pitch, roll about the optical axis) in degrees.
  for (const auto& [pitch_deg, roll_deg] : {std::pair{20.0, 0.0}, {45.0, 0.0}, {30.0, 15.0}}) {
    const double h = 2.0, yaw = radians_of(25.0), pitch = radians_of(pitch_deg);
    const Eigen::Vector3d eye(1.0, -2.0, h);
    const Eigen::Vector3d fwd(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                              -std::sin(pitch));
    Eigen::Isometry3d T_W_C = look_along(eye, fwd);
    T_W_C.linear() =
        T_W_C.linear() * Eigen::AngleAxisd(radians_of(roll_deg), Eigen::Vector3d::UnitZ());
    const RenderedImages im = r.render(T_W_C, kRenderSeed);
    expect_formats(im, cam);
    int checked = 0, out_of_range = 0, sky = 0, bad = 0;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const Eigen::Vector3d ray_C = K.ray(u, v);  // optical z = 1: t along it is depth
        const Eigen::Vector3d ray_W = T_W_C.linear() * ray_C;
        const float depth = depth_at(im, u, v);
        const int label = label_at(im, u, v);
        if (ray_W.z() > 1e-3) {  // above the horizon
          ++sky;
          if (depth != 0.0f || label != kSky) ++bad;
          continue;
        }
        if (ray_W.z() > -1e-3) continue;  // grazing the horizon
        const double z = -h / ray_W.z();  // ray/plane z = 0
        const double range = z * ray_C.norm();
        const double ground = z * ray_W.head<2>().norm();
        if (ground < 90.0 && label != kFloor) ++bad;
        if (range > K.min_range * (1 + kRelTol) && range < K.max_range * (1 - kRelTol)) {
          ++checked;
          if (std::abs(depth - z) > kRelTol * z) {
            if (++bad < 5) {
              ADD_FAILURE() << "pixel " << u << "," << v << " depth " << depth << " expected " << z;
            }
          }
        } else if (range > K.max_range * (1 + kRelTol)) {
          ++out_of_range;
          if (depth != 0.0f) ++bad;
        }
      }
    }
    EXPECT_EQ(bad, 0) << "pitch " << pitch_deg << " roll " << roll_deg;
    EXPECT_GT(checked, cam.width * cam.height / 4) << "pitch " << pitch_deg << " roll " << roll_deg;
    if (pitch_deg == 20.0) {
      EXPECT_GT(out_of_range, 100);
      EXPECT_GT(sky, 100);
    }
    expect_labels_agree_with_depth(im);
  }
}

TEST(RendererDepth, RenderBodyAppliesTheCameraMount) {
  // Mount pitched 90 degrees (positive pitch looks down), 0.3 m below the body origin:
  // from a body 2.5 m above the floor the camera looks straight down from 2.2 m.
  CameraConfig cam = small_camera();
  cam.mount_translation = Eigen::Vector3d(0.2, 0.1, -0.3);
  cam.mount_rpy_deg = Eigen::Vector3d(0.0, 90.0, 0.0);
  Scene s = test::empty_scene();
  add_floor(s);
  const Renderer r(s, cam);
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  T_W_B.linear() = Eigen::AngleAxisd(radians_of(40.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_B.translation() = Eigen::Vector3d(1.0, 2.0, 2.5);
  const RenderedImages im = r.render_body(T_W_B, kRenderSeed);
  int bad = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) bad += std::abs(depth_at(im, u, v) - 2.2f) > 2.2f * kRelTol;
  }
  EXPECT_EQ(bad, 0);
  Frame f;
  r.render_frame(T_W_B, kRenderSeed, f);
  EXPECT_TRUE(f.T_W_C.isApprox(T_W_B * cam.T_B_C()));
  EXPECT_TRUE(test::identical(f.depth, im.depth));
  EXPECT_TRUE(test::identical(f.labels, im.labels));
  EXPECT_TRUE(test::identical(f.bgr, im.bgr));
}

// ---------------------------------------------------------------------------------------
// A box in front of the camera.

struct BoxView {
  // Box centre (4, 0.3, -0.2), half (0.5, 0.6, 0.4): front face x = 3.5, y in [-0.3, 0.9],
  // z in [-0.6, 0.2]. The camera at the origin looks along +x; it lies within the box's y
  // and z extents, so only the front face is visible and it is the silhouette.
  static constexpr double kFront = 3.5;
  double u_lo, u_hi, v_lo, v_hi;  // the front face's projection
};

BoxView project_box(const PinholeCamera& K, const Eigen::Isometry3d& T_W_C) {
  const Eigen::Isometry3d T_C_W = T_W_C.inverse();
  BoxView b{1e9, -1e9, 1e9, -1e9};
  for (const double y : {-0.3, 0.9}) {
    for (const double z : {-0.6, 0.2}) {
      const Eigen::Vector2d px = K.project(T_C_W * Eigen::Vector3d(BoxView::kFront, y, z));
      b.u_lo = std::min(b.u_lo, px.x());
      b.u_hi = std::max(b.u_hi, px.x());
      b.v_lo = std::min(b.v_lo, px.y());
      b.v_hi = std::max(b.v_hi, px.y());
    }
  }
  return b;
}

// Signed distance in pixels of (u, v) inside the projected rectangle (negative outside).
double inside_by(const BoxView& b, int u, int v) {
  return std::min({u - b.u_lo, b.u_hi - u, v - b.v_lo, b.v_hi - v});
}

TEST(RendererBox, FrontFaceDepthAndSilhouetteMatchProjection) {
  const CameraConfig cam = small_camera();
  for (const bool background : {true, false}) {
    Scene s = test::empty_scene();
    add_box(s, "crate", kUnknown, Eigen::Vector3d(4.0, 0.3, -0.2), Eigen::Vector3d(0.5, 0.6, 0.4));
    // At 6 m even the corner pixels (ray 1.59 times the depth) are within max range.
    if (background) add_wall(s, kHarborWall, Eigen::Vector3d(6.0, 0.0, 0.0), 0.0);
    const Renderer r(s, cam);
    const Eigen::Isometry3d T_W_C = look_along(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
    const RenderedImages im = r.render(T_W_C, kRenderSeed);
    const BoxView b = project_box(r.camera(), T_W_C);
    // By hand: fx = 64, (cx, cy) = (63.5, 47.5); image right = world -y, down = world -z.
    EXPECT_NEAR(b.u_lo, 63.5 - 64.0 * 0.9 / 3.5, 1e-9);
    EXPECT_NEAR(b.u_hi, 63.5 + 64.0 * 0.3 / 3.5, 1e-9);
    EXPECT_NEAR(b.v_lo, 47.5 - 64.0 * 0.2 / 3.5, 1e-9);
    EXPECT_NEAR(b.v_hi, 47.5 + 64.0 * 0.6 / 3.5, 1e-9);

    int box_pixels = 0, bad = 0;
    int row_first = 1 << 30, row_last = -1, col_first = 1 << 30, col_last = -1;
    const int row = static_cast<int>(std::lround(0.5 * (b.v_lo + b.v_hi)));
    const int col = static_cast<int>(std::lround(0.5 * (b.u_lo + b.u_hi)));
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const double in = inside_by(b, u, v);
        const float depth = depth_at(im, u, v);
        const int label = label_at(im, u, v);
        if (label == kUnknown) {
          ++box_pixels;
          if (v == row) {
            row_first = std::min(row_first, u);
            row_last = std::max(row_last, u);
          }
          if (u == col) {
            col_first = std::min(col_first, v);
            col_last = std::max(col_last, v);
          }
          if (std::abs(depth - BoxView::kFront) > kRelTol * BoxView::kFront) ++bad;
        }
        if (in > 1.0 && label != kUnknown) ++bad;
        if (in < -1.0) {
          if (background) {
            if (label != kHarborWall || std::abs(depth - 6.0f) > 6.0f * kRelTol) ++bad;
          } else if (label != kSky || depth != 0.0f) {
            ++bad;
          }
        }
      }
    }
    EXPECT_EQ(bad, 0) << "background " << background;
    // Silhouette edges within a pixel of the projected corners; pixel centres inside count.
    EXPECT_NEAR(row_first, std::ceil(b.u_lo), 1.0);
    EXPECT_NEAR(row_last, std::floor(b.u_hi), 1.0);
    EXPECT_NEAR(col_first, std::ceil(b.v_lo), 1.0);
    EXPECT_NEAR(col_last, std::floor(b.v_hi), 1.0);
    const double area = (b.u_hi - b.u_lo) * (b.v_hi - b.v_lo);
    const double perimeter = 2.0 * ((b.u_hi - b.u_lo) + (b.v_hi - b.v_lo));
    EXPECT_NEAR(box_pixels, area, perimeter);
    expect_labels_agree_with_depth(im);
  }
}

// ---------------------------------------------------------------------------------------
// Range limits and sky.

TEST(RendererRange, SurfacesOutsideTheRangeLimitsHaveNoDepthButALabel) {
  const CameraConfig cam = small_camera();  // min 0.3, max 10
  // Corner rays of a 90-degree 4:3 image are 1.59 times longer than the axis.
  for (const double d : {0.15, 12.0}) {
    Scene s = test::empty_scene();
    add_wall(s, kHarborWall, Eigen::Vector3d(d, 0.0, 0.0), 0.0);
    const Renderer r(s, cam);
    const RenderedImages im =
        r.render(look_along({0, 0, 0}, Eigen::Vector3d::UnitX()), kRenderSeed);
    EXPECT_EQ(cv::countNonZero(im.depth), 0) << "wall at " << d;
    EXPECT_EQ(cv::countNonZero(im.labels != kHarborWall), 0) << "wall at " << d;
  }
}

TEST(RendererRange, MaxRangeAppliesToRangeAlongTheRayNotDepth) {
  // A wall at depth 8: the centre pixels have range 8, the corners up to 8 * 1.59 = 12.7.
  const CameraConfig cam = small_camera();
  Scene s = test::empty_scene();
  add_wall(s, kHarborWall, Eigen::Vector3d(8.0, 0.0, 0.0), 0.0);
  const Renderer r(s, cam);
  const RenderedImages im = r.render(look_along({0, 0, 0}, Eigen::Vector3d::UnitX()), kRenderSeed);
  int valid = 0, cut = 0, bad = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double range = 8.0 * r.camera().ray(u, v).norm();
      const float depth = depth_at(im, u, v);
      if (label_at(im, u, v) != kHarborWall) ++bad;
      if (range < cam.max_range * (1 - kRelTol)) {
        ++valid;
        if (std::abs(depth - 8.0f) > 8.0f * kRelTol) ++bad;
      } else if (range > cam.max_range * (1 + kRelTol)) {
        ++cut;
        if (depth != 0.0f) ++bad;
      }
    }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_GT(valid, 1000);
  EXPECT_GT(cut, 1000);
}

TEST(RendererRange, NoisyReturnsBeyondMaxRangeAreNoReturn) {
  // A wall at 9.8 m with lambda_a = 0.005: sigma = 0.48 m, so about a third of the centre
  // pixels measure more than 10 m. Those must be 0 (no return), never depth > max_range.
  CameraConfig cam = small_camera();
  cam.depth_noise_lambda_a = 0.005;
  Scene s = test::empty_scene();
  add_wall(s, kHarborWall, Eigen::Vector3d(9.8, 0.0, 0.0), 0.0);
  const Renderer r(s, cam);
  const RenderedImages im = r.render(look_along({0, 0, 0}, Eigen::Vector3d::UnitX()), kRenderSeed);
  int returns = 0, dropped = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const float depth = depth_at(im, u, v);
      const double measured_range = depth * r.camera().ray(u, v).norm();
      if (depth > 0.0f) {
        ++returns;
        EXPECT_LE(measured_range, cam.max_range + 1e-5) << u << "," << v;
      } else if (9.8 * r.camera().ray(u, v).norm() < cam.max_range) {
        ++dropped;  // true range inside, measured range outside
      }
    }
  }
  EXPECT_GT(returns, 100);
  EXPECT_GT(dropped, 100);
}

TEST(RendererRange, SkyPixelsHaveNoDepthAndTheSkyLabel) {
  const CameraConfig cam = small_camera();
  Scene s = test::empty_scene();
  add_floor(s);
  for (const int sky : {kSky, 7}) {
    const Renderer r(s, cam, sky);
    // Straight up (image up = world +x).
    const RenderedImages im = r.render(
        look_along({0, 0, 1.5}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()), kRenderSeed);
    EXPECT_EQ(cv::countNonZero(im.depth), 0);
    EXPECT_EQ(cv::countNonZero(im.labels != sky), 0) << "sky class " << sky;
    // Level: the top half sees sky, the bottom half the floor.
    const RenderedImages level =
        r.render(look_along({0, 0, 1.5}, Eigen::Vector3d::UnitX()), kRenderSeed);
    EXPECT_EQ(label_at(level, 64, 10), sky);
    EXPECT_EQ(depth_at(level, 64, 10), 0.0f);
    EXPECT_EQ(label_at(level, 64, 90), kFloor);
    expect_labels_agree_with_depth(level, sky);
  }
}

// ---------------------------------------------------------------------------------------
// Labels.

TEST(RendererLabels, TwoObjectsLeftAndRightAreLabelledAtTheirPixels) {
  const CameraConfig cam = small_camera();
  Scene s = test::empty_scene();
  // Image right = world -y: the vessel (y = +1.5) appears left, the wall (y = -1.5) right.
  add_box(s, "vessel", kVessel, Eigen::Vector3d(5.5, 1.5, 0.0), Eigen::Vector3d(0.5, 1.0, 1.0));
  add_box(s, "quay", kHarborWall, Eigen::Vector3d(5.5, -1.5, 0.0), Eigen::Vector3d(0.5, 1.0, 1.0));
  const Renderer r(s, cam);
  const Eigen::Isometry3d T_W_C = look_along(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
  const RenderedImages im = r.render(T_W_C, kRenderSeed);
  const PinholeCamera& K = r.camera();
  auto pixel = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector2d px = K.project(T_W_C.inverse() * p_W);
    return std::pair<int, int>(static_cast<int>(std::lround(px.x())),
                               static_cast<int>(std::lround(px.y())));
  };
  // Front-face centres at x = 5.
  const auto [ul, vl] = pixel({5.0, 1.5, 0.0});
  const auto [ur, vr] = pixel({5.0, -1.5, 0.0});
  EXPECT_LT(ul, K.cx);
  EXPECT_GT(ur, K.cx);
  EXPECT_EQ(label_at(im, ul, vl), kVessel);
  EXPECT_EQ(label_at(im, ur, vr), kHarborWall);
  EXPECT_NEAR(depth_at(im, ul, vl), 5.0f, 5.0f * kRelTol);
  EXPECT_NEAR(depth_at(im, ur, vr), 5.0f, 5.0f * kRelTol);
  // Near the inner and outer edges of each face (0.2 m in).
  const auto [a, va] = pixel({5.0, 0.7, 0.8});
  const auto [b, vb] = pixel({5.0, 2.3, -0.8});
  const auto [c, vc] = pixel({5.0, -0.7, -0.8});
  const auto [d, vd] = pixel({5.0, -2.3, 0.8});
  EXPECT_EQ(label_at(im, a, va), kVessel);
  EXPECT_EQ(label_at(im, b, vb), kVessel);
  EXPECT_EQ(label_at(im, c, vc), kHarborWall);
  EXPECT_EQ(label_at(im, d, vd), kHarborWall);
  // The gap between them (y in (-0.5, 0.5)), above and below them: sky.
  const auto [g, vg] = pixel({5.0, 0.0, 0.0});
  EXPECT_EQ(label_at(im, g, vg), kSky);
  EXPECT_EQ(depth_at(im, g, vg), 0.0f);
  EXPECT_EQ(label_at(im, 64, 2), kSky);
  EXPECT_EQ(label_at(im, 64, 93), kSky);
  expect_labels_agree_with_depth(im);
  // Every pixel of either object lies on its side of the image, at a depth between its
  // front face (5 m) and back (6 m): the inner side faces are visible from the camera.
  int bad = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const int l = label_at(im, u, v);
      const float depth = depth_at(im, u, v);
      if (l == kVessel && u >= K.cx) ++bad;
      if (l == kHarborWall && u <= K.cx) ++bad;
      if (l != kSky && (depth < 5.0f * (1 - kRelTol) || depth > 6.0f * (1 + kRelTol))) ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
}

// ---------------------------------------------------------------------------------------
// The depth noise model.

struct NoiseStats {
  double mean_normalised = 0.0;  // of (r_noisy - r_true) / sigma(r_true)
  double std_normalised = 0.0;
  double std_raw = 0.0;    // of r_noisy - r_true
  double rms_sigma = 0.0;  // sqrt(mean sigma^2): what std_raw should be
  int n = 0;
};

NoiseStats wall_noise(double d, double lambda_a, std::uint64_t seed) {
  // A narrow field of view (20 degrees) keeps every pixel's range within 2.2 % of d.
  const CameraConfig cam = small_camera(192, 128, 20.0, lambda_a);
  Scene s = test::empty_scene();
  add_wall(s, kHarborWall, Eigen::Vector3d(d, 0.0, 0.0), 0.0);
  const Renderer r(s, cam);
  const RenderedImages im = r.render(look_along({0, 0, 0}, Eigen::Vector3d::UnitX()), seed);
  std::vector<double> e, en;
  double sum_sigma2 = 0.0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double ray = r.camera().ray(u, v).norm();
      const double r_true = d * ray;
      const double r_noisy = depth_at(im, u, v) * ray;  // depth scales with range on the ray
      const double sigma = lambda_a * r_true * r_true;
      e.push_back(r_noisy - r_true);
      en.push_back((r_noisy - r_true) / sigma);
      sum_sigma2 += sigma * sigma;
    }
  }
  NoiseStats st;
  st.n = static_cast<int>(e.size());
  auto mean_std = [](const std::vector<double>& x, double& m, double& sd) {
    m = 0.0;
    for (const double v : x) m += v;
    m /= static_cast<double>(x.size());
    double ss = 0.0;
    for (const double v : x) ss += (v - m) * (v - m);
    sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
  };
  double m_raw = 0.0;
  mean_std(e, m_raw, st.std_raw);
  mean_std(en, st.mean_normalised, st.std_normalised);
  st.rms_sigma = std::sqrt(sum_sigma2 / static_cast<double>(st.n));
  return st;
}

TEST(RendererNoise, AxialNoiseHasSigmaLambdaRangeSquaredAndZeroMean) {
  constexpr double kLambda = 0.005;
  for (const double d : {3.0, 7.0}) {
    const NoiseStats st = wall_noise(d, kLambda, 99);
    ASSERT_GT(st.n, 20000);
    // lambda r^2 at r = d: 0.045 m at 3 m, 0.245 m at 7 m.
    EXPECT_NEAR(st.rms_sigma, kLambda * d * d, 0.05 * kLambda * d * d);
    EXPECT_NEAR(st.std_raw / st.rms_sigma, 1.0, 0.03) << "d " << d;
    EXPECT_NEAR(st.std_normalised, 1.0, 0.03) << "d " << d;
    EXPECT_LT(std::abs(st.mean_normalised), 3.0 / std::sqrt(static_cast<double>(st.n)))
        << "d " << d;
  }
}

TEST(RendererNoise, SurfacesBeyondMaxRangeGiveNoReturnWhateverTheNoise) {
  // A wall at 25 m: sigma = 0.005 * 25^2 = 3.1 m, so noise applied before the range test
  // would put about 1 % of its returns inside the 10 m range, in front of the camera.
  const CameraConfig cam = small_camera(128, 96, 90.0, 0.005);
  Scene s = test::empty_scene();
  add_wall(s, kHarborWall, Eigen::Vector3d(25.0, 0.0, 0.0), 0.0);
  const Renderer r(s, cam);
  const RenderedImages im = r.render(look_along({0, 0, 0}, Eigen::Vector3d::UnitX()), 17);
  EXPECT_EQ(cv::countNonZero(im.depth), 0);
  EXPECT_GT(cv::countNonZero(im.labels == kHarborWall), cam.width * cam.height / 2);
}

TEST(RendererNoise, IsReproducibleForASeedAndDiffersAcrossSeeds) {
  const CameraConfig cam = small_camera(128, 96, 90.0, 0.005);
  Scene s = test::empty_scene();
  add_wall(s, kHarborWall, Eigen::Vector3d(4.0, 0.0, 0.0), 0.0);
  const Renderer r(s, cam);
  const Eigen::Isometry3d T = look_along({0, 0, 0}, Eigen::Vector3d::UnitX());
  const RenderedImages a = r.render(T, 5), b = r.render(T, 5), c = r.render(T, 6);
  EXPECT_TRUE(test::identical(a.depth, b.depth));
  EXPECT_GT(cv::countNonZero(a.depth != c.depth), cam.width * cam.height * 9 / 10);
  // Noise moves depth only: labels and colour do not depend on the seed.
  EXPECT_TRUE(test::identical(a.labels, c.labels));
  EXPECT_TRUE(test::identical(a.bgr, c.bgr));
  // Without noise the seed does not matter and depth is exact.
  const Renderer exact(s, small_camera(128, 96, 90.0, 0.0));
  const RenderedImages e5 = exact.render(T, 5), e6 = exact.render(T, 6);
  EXPECT_TRUE(test::identical(e5.depth, e6.depth));
  const cv::Mat err = cv::abs(e5.depth - 4.0f);
  double max_err = 0.0;
  cv::minMaxLoc(err, nullptr, &max_err);
  EXPECT_LT(max_err, 4.0 * kRelTol);
}

TEST(RendererNoise, ImagesAreIndependentOfTheThreadCount) {
  // A scene exercising every path: floor, boxes, a smooth cylinder, textures, shadows (the
  // shadow map is built with the renderer, so it is built under each thread limit too).
  CameraConfig cam;  // 512 x 288
  cam.depth_noise_lambda_a = 0.005;
  Scene s = test::empty_scene(/*shadows=*/true);
  s.lighting.haze_density = 0.01f;
  Material rust = test::plain_material({0.6f, 0.3f, 0.2f});
  rust.texture = TextureKind::kRust;
  rust.roughness = 0.3f;
  Material brick = test::plain_material({0.5f, 0.2f, 0.15f});
  brick.texture = TextureKind::kBrick;
  s.materials.push_back(rust);
  s.materials.push_back(brick);
  add_floor(s);
  add_box(s, "crate", kUnknown, Eigen::Vector3d(5.0, 1.0, 0.8), Eigen::Vector3d(0.8, 0.8, 0.8), 0.4,
          1);
  add_box(s, "quay", kHarborWall, Eigen::Vector3d(9.0, 0.0, 1.5), Eigen::Vector3d(0.5, 6.0, 1.5),
          0.0, 2);
  test::add_cylinder(s, "bollard", kUnknown, Eigen::Vector3d(4.0, -1.5, 0.0), 0.4, 1.2);
  const Eigen::Isometry3d T = look_at({0.0, 0.0, 2.0}, {6.0, 0.0, 0.5});
  auto render_with = [&](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const Renderer r(s, cam);
    return r.render(T, kRenderSeed);
  };
  const RenderedImages one = render_with(1), two = render_with(2), four = render_with(4);
  for (const RenderedImages* other : {&two, &four}) {
    EXPECT_TRUE(test::identical(one.bgr, other->bgr));
    EXPECT_TRUE(test::identical(one.depth, other->depth));
    EXPECT_TRUE(test::identical(one.labels, other->labels));
  }
  // The scene is not trivially empty.
  EXPECT_GT(cv::countNonZero(one.labels == kUnknown), 1000);
  EXPECT_GT(cv::countNonZero(one.labels == kHarborWall), 1000);
  EXPECT_GT(cv::countNonZero(one.labels == kFloor), 1000);
}

// ---------------------------------------------------------------------------------------
// Shadows.

int brightness(const RenderedImages& im, const std::pair<int, int>& px) {
  const cv::Vec3b c = im.bgr.at<cv::Vec3b>(px.second, px.first);
  return c[0] + c[1] + c[2];
}

TEST(RendererShadows, FloorUnderABoxIsDarkerWithTheSunOverhead) {
  // A slab 2.25-2.75 m above the floor, [-1.5, 1.5]^2; the sun straight overhead casts its
  // shadow straight down. The camera looks from the side under the slab.
  const CameraConfig cam = small_camera(160, 120, 90.0);
  const Eigen::Isometry3d T_W_C = look_at({-6.0, 0.0, 1.2}, {0.0, 0.0, 0.0});
  const Eigen::Vector3d under(0.0, 0.0, 0.0);
  const std::vector<Eigen::Vector3d> away = {{0.0, -3.5, 0.0}, {0.0, 3.5, 0.0}, {-3.0, 0.0, 0.0}};
  std::vector<RenderedImages> images;
  for (const bool shadows : {true, false}) {
    Scene s = test::empty_scene(shadows);
    s.lighting.sun_elevation_deg = 90.0f;
    add_floor(s);
    add_box(s, "slab", kUnknown, Eigen::Vector3d(0.0, 0.0, 2.5), Eigen::Vector3d(1.5, 1.5, 0.25));
    const Renderer r(s, cam);
    images.push_back(r.render(T_W_C, kRenderSeed));
  }
  const PinholeCamera K = cam.intrinsics();
  auto pixel = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector2d px = K.project(T_W_C.inverse() * p_W);
    return std::pair<int, int>(static_cast<int>(std::lround(px.x())),
                               static_cast<int>(std::lround(px.y())));
  };
  const RenderedImages& on = images[0];
  const RenderedImages& off = images[1];
  const auto p_under = pixel(under);
  ASSERT_EQ(label_at(on, p_under.first, p_under.second), kFloor);
  for (const auto& p : away) {
    const auto p_away = pixel(p);
    ASSERT_EQ(label_at(on, p_away.first, p_away.second), kFloor);
    // Shadowed floor gets ambient light only: much darker.
    EXPECT_LT(brightness(on, p_under) + 60, brightness(on, p_away))
        << "under " << brightness(on, p_under) << " away " << brightness(on, p_away);
    // Without shadows the floor is evenly lit (plain material, no haze, no highlight).
    EXPECT_NEAR(brightness(off, p_under), brightness(off, p_away), 3);
    // And the unshadowed floor looks the same with shadows on or off.
    EXPECT_NEAR(brightness(on, p_away), brightness(off, p_away), 3);
  }
}

}  // namespace
}  // namespace semex
