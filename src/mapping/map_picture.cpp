#include "semex/mapping/map_picture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "semex/core/errors.hpp"
#include "semex/io/image_file.hpp"
#include "semex/mapping/map_queries.hpp"

namespace semex {
namespace {

constexpr int kMaxPerspectiveSide = 8192;
constexpr int kMaxTopSide = 16384;
constexpr float kPi = 3.14159265358979323846f;

cv::Vec3b shaded_bgr(RgbColour c, float factor) {
  return {cv::saturate_cast<uchar>(c.b * factor), cv::saturate_cast<uchar>(c.g * factor),
          cv::saturate_cast<uchar>(c.r * factor)};
}

bool finite_box(const Eigen::AlignedBox3f& box) {
  return box.min().allFinite() && box.max().allFinite() &&
         (box.min().array() <= box.max().array()).all();
}

// Calls f(iterator) for every occupied leaf, or only for those intersecting `bounds`.
template <typename F>
void for_each_occupied_leaf(const SemanticOcTree& tree,
                            const std::optional<Eigen::AlignedBox3f>& bounds, F&& f) {
  if (!bounds) {
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      if (tree.isNodeOccupied(*it)) f(it);
    }
    return;
  }
  const auto& lo = bounds->min();
  const auto& hi = bounds->max();
  const auto box = key_box(tree, {lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()});
  if (!box) return;
  for (auto it = tree.begin_leafs_bbx(box->min, box->max), end = tree.end_leafs_bbx(); it != end;
       ++it) {
    if (!key_boxes_overlap(leaf_key_range(it.getKey(), it.getDepth()), *box)) continue;
    if (tree.isNodeOccupied(*it)) f(it);
  }
}

// -- perspective rasteriser -----------------------------------------------------------------

struct ScreenPoint {
  float x, y;  // continuous pixel coordinates; pixel (i, j) has its centre at (i+.5, j+.5)
  float w;     // 1 / camera depth: linear in screen space, larger = closer
};

class FaceRasterizer {
 public:
  explicit FaceRasterizer(cv::Mat& image) : image_(image), depth_(image.total(), 0.0f) {}

  // Fills the pixels whose centres lie inside (or on an edge of) the triangle and are
  // closer than what is already drawn there.
  void triangle(const ScreenPoint& a, const ScreenPoint& b, const ScreenPoint& c, cv::Vec3b bgr) {
    const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (!(std::fabs(area) > 1e-9f)) return;
    const float inv_area = 1.0f / area;
    const int w = image_.cols, h = image_.rows;
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x, b.x, c.x}) - 0.5f)));
    const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({a.x, b.x, c.x}) - 0.5f)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}) - 0.5f)));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}) - 0.5f)));
    for (int y = y0; y <= y1; ++y) {
      const float py = static_cast<float>(y) + 0.5f;
      auto* row = image_.ptr<cv::Vec3b>(y);
      float* zrow = depth_.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
      for (int x = x0; x <= x1; ++x) {
        const float px = static_cast<float>(x) + 0.5f;
        // Barycentric weights; dividing by the signed area makes both windings positive.
        const float l0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv_area;
        const float l1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv_area;
        const float l2 = 1.0f - l0 - l1;
        if (l0 < 0.0f || l1 < 0.0f || l2 < 0.0f) continue;
        const float depth = l0 * a.w + l1 * b.w + l2 * c.w;
        if (depth > zrow[x]) {
          zrow[x] = depth;
          row[x] = bgr;
        }
      }
    }
  }

 private:
  cv::Mat& image_;
  std::vector<float> depth_;  // 1/z of the drawn surface; 0 = nothing (infinitely far)
};

struct Camera {
  Eigen::Matrix3f rotation;  // rows: image right, image down, viewing direction (C from W)
  Eigen::Vector3f eye;
  float focal, cx, cy, near_clip;
};

Camera make_camera(const PerspectiveView& v) {
  const Eigen::Vector3f forward = (v.target - v.eye).normalized();
  const Eigen::Vector3f right = forward.cross(v.up).normalized();
  const Eigen::Vector3f down = forward.cross(right);
  Camera cam;
  cam.rotation.row(0) = right;
  cam.rotation.row(1) = down;
  cam.rotation.row(2) = forward;
  cam.eye = v.eye;
  cam.focal =
      0.5f * static_cast<float>(v.height) / std::tan(0.5f * v.vertical_fov_deg * kPi / 180.0f);
  cam.cx = 0.5f * static_cast<float>(v.width);
  cam.cy = 0.5f * static_cast<float>(v.height);
  cam.near_clip = v.near_clip;
  return cam;
}

// Clips a convex polygon in camera coordinates to z >= near (Sutherland-Hodgman, one
// plane), projects it and fans it into triangles.
void draw_face(const Camera& cam, const std::array<Eigen::Vector3f, 4>& quad, cv::Vec3b bgr,
               FaceRasterizer& raster) {
  std::array<Eigen::Vector3f, 8> clipped;
  int n = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3f& p = quad[i];
    const Eigen::Vector3f& q = quad[(i + 1) % 4];
    const bool p_in = p.z() >= cam.near_clip, q_in = q.z() >= cam.near_clip;
    if (p_in) clipped[n++] = p;
    if (p_in != q_in) {
      const float t = (cam.near_clip - p.z()) / (q.z() - p.z());
      clipped[n++] = p + t * (q - p);
    }
  }
  if (n < 3) return;
  std::array<ScreenPoint, 8> s;
  for (int i = 0; i < n; ++i) {
    const float inv_z = 1.0f / clipped[i].z();
    s[i] = {cam.focal * clipped[i].x() * inv_z + cam.cx,
            cam.focal * clipped[i].y() * inv_z + cam.cy, inv_z};
  }
  for (int i = 1; i + 1 < n; ++i) raster.triangle(s[0], s[i], s[i + 1], bgr);
}

void draw_cube(const Camera& cam, const Eigen::Vector3f& centre, float half, RgbColour colour,
               FaceRasterizer& raster) {
  // Corner (bx, by, bz) in camera coordinates; index = bx | by << 1 | bz << 2.
  const Eigen::Vector3f c = cam.rotation * (centre - cam.eye);
  std::array<Eigen::Vector3f, 8> corner;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f offset((i & 1) ? half : -half, (i & 2) ? half : -half,
                                 (i & 4) ? half : -half);
    corner[i] = c + cam.rotation * offset;
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {  // 0: +axis, 1: -axis
      const float sign = side == 0 ? 1.0f : -1.0f;
      // Back-face culling: the eye must be strictly outside the face's plane.
      if (!(sign * (cam.eye[axis] - centre[axis]) > half)) continue;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int base = side == 0 ? (1 << axis) : 0;
      const int du = 1 << u, dv = 1 << v;
      const std::array<Eigen::Vector3f, 4> quad = {corner[base], corner[base | du],
                                                   corner[base | du | dv], corner[base | dv]};
      draw_face(cam, quad, shaded_bgr(colour, kFaceShade[2 * axis + side]), raster);
    }
  }
}

}  // namespace

void PerspectiveView::validate() const {
  check_field(eye.allFinite() && target.allFinite() && up.allFinite(), "eye",
              "eye, target and up must be finite");
  check_field((target - eye).norm() > 1e-6f, "target", "must differ from eye");
  check_field(up.norm() > 1e-6f, "up", "must not be zero");
  const Eigen::Vector3f forward = (target - eye).normalized();
  check_field(forward.cross(up.normalized()).norm() > 1e-4f, "up",
              "must not be parallel to the viewing direction");
  check_field(vertical_fov_deg > 0.0f && vertical_fov_deg < 170.0f, "vertical_fov_deg",
              "must be in (0, 170)");
  check_field(
      width >= 1 && width <= kMaxPerspectiveSide && height >= 1 && height <= kMaxPerspectiveSide,
      "width", "width and height must be in [1, 8192]");
  check_field(near_clip > 0.0f && std::isfinite(near_clip), "near_clip", "must be > 0");
  check_field(!bounds || finite_box(*bounds), "bounds", "must be finite with min <= max");
}

void TopView::validate() const {
  check_field(std::isfinite(metres_per_pixel) && metres_per_pixel >= 0.0, "metres_per_pixel",
              "must be >= 0 (0: derive from width)");
  check_field(metres_per_pixel > 0.0 || (width >= 1 && width <= kMaxTopSide), "width",
              "must be in [1, 16384] when metres_per_pixel is 0");
}

cv::Mat render_perspective(const SemanticOcTree& tree, const ClassColours& colours,
                           const PerspectiveView& view) {
  view.validate();
  cv::Mat image(view.height, view.width, CV_8UC3, view.background_bgr);
  FaceRasterizer raster(image);
  const Camera cam = make_camera(view);
  const int num_classes = tree.num_classes();
  for_each_occupied_leaf(tree, view.bounds, [&](const auto& it) {
    const octomap::point3d c = it.getCoordinate();
    draw_cube(cam, {c.x(), c.y(), c.z()}, 0.5f * static_cast<float>(it.getSize()),
              colour_of(colours, it->most_likely(num_classes)), raster);
  });
  return image;
}

cv::Mat render_top_view(const SemanticOcTree& tree, const ClassColours& colours,
                        const Eigen::AlignedBox3f& workspace, const TopView& view) {
  view.validate();
  if (!finite_box(workspace)) {
    throw std::invalid_argument("render_top_view: the workspace must be finite with min <= max");
  }
  const Eigen::Vector3d lo = workspace.min().cast<double>();
  const Eigen::Vector3d hi = workspace.max().cast<double>();
  const double extent_x = hi.x() - lo.x(), extent_y = hi.y() - lo.y();
  const double m = view.metres_per_pixel > 0.0 ? view.metres_per_pixel
                                               : extent_x / static_cast<double>(view.width);
  if (!(m > 0.0)) {
    throw std::invalid_argument("render_top_view: the workspace has no x extent to fit a width");
  }
  const double cols_d = std::max(1.0, std::ceil(extent_x / m - 1e-9));
  const double rows_d = std::max(1.0, std::ceil(extent_y / m - 1e-9));
  if (cols_d > kMaxTopSide || rows_d > kMaxTopSide) {
    throw std::invalid_argument("render_top_view: the image would exceed 16384 pixels a side");
  }
  const int cols = static_cast<int>(cols_d), rows = static_cast<int>(rows_d);
  cv::Mat image(rows, cols, CV_8UC3, view.background_bgr);
  std::vector<float> top(static_cast<std::size_t>(rows) * cols,
                         -std::numeric_limits<float>::infinity());
  const double z_span = hi.z() - lo.z();
  const int num_classes = tree.num_classes();

  // Pixels [first, last] whose centres (first + 0.5) * m lie in [a, b) (offsets from the
  // image edge, metres); a footprint narrower than a pixel keeps the pixel of its centre.
  const auto pixel_span = [m](double a, double b, int count, int& first, int& last) {
    first = static_cast<int>(std::ceil(a / m - 0.5));
    last = static_cast<int>(std::ceil(b / m - 0.5)) - 1;
    if (first > last) first = last = static_cast<int>(std::floor(0.5 * (a + b) / m));
    first = std::max(first, 0);
    last = std::min(last, count - 1);
    return first <= last;
  };

  for_each_occupied_leaf(tree, workspace, [&](const auto& it) {
    const octomap::point3d c = it.getCoordinate();
    const double half = 0.5 * it.getSize();
    int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
    if (!pixel_span(c.x() - half - lo.x(), c.x() + half - lo.x(), cols, c0, c1)) return;
    if (!pixel_span(hi.y() - (c.y() + half), hi.y() - (c.y() - half), rows, r0, r1)) return;
    const float z_top = static_cast<float>(c.z() + half);
    const double t = z_span > 0.0 ? std::clamp((z_top - lo.z()) / z_span, 0.0, 1.0) : 1.0;
    const cv::Vec3b bgr = shaded_bgr(colour_of(colours, it->most_likely(num_classes)),
                                     kTopMinShade + (1.0f - kTopMinShade) * static_cast<float>(t));
    for (int r = r0; r <= r1; ++r) {
      auto* row = image.ptr<cv::Vec3b>(r);
      float* trow = top.data() + static_cast<std::size_t>(r) * cols;
      for (int col = c0; col <= c1; ++col) {
        if (z_top > trow[col]) {
          trow[col] = z_top;
          row[col] = bgr;
        }
      }
    }
  });
  return image;
}

PerspectiveView overview_camera(const Eigen::AlignedBox3f& workspace, int width, int height) {
  if (!finite_box(workspace)) {
    throw std::invalid_argument("overview_camera: the workspace must be finite with min <= max");
  }
  PerspectiveView v;
  v.width = width;
  v.height = height;
  v.target = workspace.center();
  // Fit the workspace's bounding sphere into the narrower field of view, with a margin.
  const float radius = std::max(0.5f * workspace.diagonal().norm(), 0.5f);
  const float half_v = 0.5f * v.vertical_fov_deg * kPi / 180.0f;
  const float half_h = std::atan(std::tan(half_v) * static_cast<float>(width) /
                                 static_cast<float>(std::max(height, 1)));
  const float distance = 1.05f * radius / std::sin(std::min(half_v, half_h));
  v.eye = v.target + distance * Eigen::Vector3f(-1.0f, -1.4f, 1.1f).normalized();
  v.bounds = workspace;
  return v;
}

void write_map_pictures(const SemanticOcTree& tree, const ClassColours& colours,
                        const Eigen::AlignedBox3f& workspace,
                        const std::filesystem::path& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir, "cannot create the output directory: " + ec.message());
  write_png_atomically(out_dir / "map_perspective.png",
                       render_perspective(tree, colours, overview_camera(workspace)));
  write_png_atomically(out_dir / "map_top.png", render_top_view(tree, colours, workspace));
}

}  // namespace semex
