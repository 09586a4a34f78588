#include "semex/sim/renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "rasterizer.hpp"
#include "semex/sim/depth_noise.hpp"
#include "semex/sim/procedural_texture.hpp"

namespace semex {
namespace {

// Near clip distance for rasterisation. Below min_range no depth is returned anyway, but the
// RGB image still shows what is that close.
constexpr double kNearClip = 0.05;
constexpr int kBandRows = 16;
constexpr int kSetupBlock = 256;

struct CameraVertex {
  Eigen::Vector3d p;  // camera frame
};

// Clips a camera-frame triangle to z >= kNearClip (Sutherland-Hodgman on one plane); the
// result has 0, 3 or 4 vertices.
int clip_near(const Eigen::Vector3d in[3], Eigen::Vector3d out[4]) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % 3];
    const bool a_in = a.z() >= kNearClip, b_in = b.z() >= kNearClip;
    if (a_in) out[n++] = a;
    if (a_in != b_in) {
      const double t = (kNearClip - a.z()) / (b.z() - a.z());
      out[n++] = a + t * (b - a);
    }
  }
  return n;
}

// Linear light -> 8-bit display value: a soft shoulder, then gamma 2.2. Tabulated over
// sqrt(linear), which spends the table's resolution on the dark end where the eye needs it.
class DisplayCurve {
 public:
  static constexpr int kSize = 4096;
  static constexpr float kMaxLinear = 4.0f;
  DisplayCurve() {
    for (int i = 0; i < kSize; ++i) {
      const float s = static_cast<float>(i) / (kSize - 1);
      const float linear = s * s * kMaxLinear;
      const float mapped = linear / (1.0f + 0.25f * linear) * 1.25f;
      const float g = std::pow(std::clamp(mapped, 0.0f, 1.0f), 1.0f / 2.2f);
      table_[i] = static_cast<std::uint8_t>(std::lround(g * 255.0f));
    }
  }
  [[nodiscard]] std::uint8_t operator()(float linear) const {
    const float s = std::sqrt(std::clamp(linear, 0.0f, kMaxLinear) * (1.0f / kMaxLinear));
    return table_[static_cast<int>(s * (kSize - 1) + 0.5f)];
  }

 private:
  std::uint8_t table_[kSize];
};

Eigen::Vector3f sky_colour(const Lighting& l, const Eigen::Vector3f& sun_dir,
                           const Eigen::Vector3f& dir) {
  const float up = std::clamp(dir.z(), 0.0f, 1.0f);
  Eigen::Vector3f c = l.sky_horizon + (l.sky_zenith - l.sky_horizon) * std::sqrt(up);
  const float sun = std::max(0.0f, dir.dot(sun_dir));
  const float s2 = sun * sun, s4 = s2 * s2;
  float glow = 0.25f * s4 * s4;                                      // wide halo
  if (sun > 0.98f) glow += 2.0f * std::exp(600.0f * std::log(sun));  // the disc
  c += l.sun_colour * glow;
  if (dir.z() < 0.0f) c = l.haze_colour;  // below the horizon: distant haze
  return c;
}

// Normal at p_W on triangle `tri`: the face normal, or for smooth meshes the vertex normals
// interpolated with p_W's barycentric weights.
Eigen::Vector3f surface_normal(const SceneGeometry& g, int tri, const Eigen::Vector3f& p_W) {
  Eigen::Vector3f n = g.face_normals[tri];
  if (!g.triangle_smooth[tri]) return n;
  const auto& ids = g.triangles[tri];
  const Eigen::Vector3f a = g.vertices[ids[0]];
  const Eigen::Vector3f e1 = g.vertices[ids[1]] - a, e2 = g.vertices[ids[2]] - a;
  const Eigen::Vector3f w = p_W - a;
  const float d00 = e1.dot(e1), d01 = e1.dot(e2), d11 = e2.dot(e2);
  const float d20 = w.dot(e1), d21 = w.dot(e2);
  const float den = d00 * d11 - d01 * d01;
  if (!(den > 0.0f)) return n;
  const float b1 = (d11 * d20 - d01 * d21) / den, b2 = (d00 * d21 - d01 * d20) / den;
  const Eigen::Vector3f s = (1.0f - b1 - b2) * g.vertex_normals[ids[0]] +
                            b1 * g.vertex_normals[ids[1]] + b2 * g.vertex_normals[ids[2]];
  return s.squaredNorm() > 1e-12f ? s.normalized() : n;
}

// Linear radiance of a surface point: hemisphere ambient + sun (with shadow) + a Blinn
// highlight whose sharpness grows as roughness falls.
Eigen::Vector3f shade(const SceneGeometry& g, int tri, const Material& m, const Lighting& light,
                      const Eigen::Vector3f& sun, const ShadowMap& shadows,
                      const Eigen::Vector3f& p_W, const Eigen::Vector3f& view) {
  Eigen::Vector3f n = surface_normal(g, tri, p_W);
  if (n.dot(view) < 0.0f) n = -n;  // seen from behind (open meshes): light that side
  const Eigen::Vector3f albedo = surface_albedo(m, p_W, n);
  const float n_dot_l = std::max(0.0f, n.dot(sun));
  const float lit = n_dot_l > 0.0f ? shadows.visibility(p_W, n) : 0.0f;
  const float sky_share = 0.75f + 0.25f * n.z();  // surfaces facing up see more sky
  const Eigen::Vector3f sun_rgb = light.sun_colour * light.sun_intensity;
  Eigen::Vector3f c = albedo.cwiseProduct(light.ambient * sky_share + sun_rgb * (n_dot_l * lit));
  const float gloss = 1.0f - m.roughness;
  if (lit > 0.0f && gloss > 0.0f) {
    const float x = std::max(0.0f, n.dot((sun + view).normalized()));
    const float k = 8.0f + 120.0f * gloss * gloss;
    c += sun_rgb * (gloss * gloss * x / (k - k * x + x));  // Schlick's cheap pow(x, k)
  }
  return c;
}

}  // namespace

Renderer::Renderer(Scene scene, CameraConfig camera, int sky_class)
    : scene_(std::move(scene)),
      camera_config_(camera),
      camera_(camera.intrinsics()),
      T_B_C_(camera.T_B_C()),
      sky_class_(sky_class) {
  if (!scene_.built()) scene_.build();
  if (scene_.lighting.shadows) shadows_ = ShadowMap(scene_);
}

RenderedImages Renderer::render_body(const Eigen::Isometry3d& T_W_B, std::uint64_t seed) const {
  return render(T_W_B * T_B_C_, seed);
}

void Renderer::render_frame(const Eigen::Isometry3d& T_W_B, std::uint64_t seed,
                            Frame& frame) const {
  frame.T_W_C = T_W_B * T_B_C_;
  RenderedImages images = render(frame.T_W_C, seed);
  frame.bgr = std::move(images.bgr);
  frame.depth = std::move(images.depth);
  frame.labels = std::move(images.labels);
}

RenderedImages Renderer::render(const Eigen::Isometry3d& T_W_C, std::uint64_t seed) const {
  const int W = camera_.width, H = camera_.height;
  const SceneGeometry& g = scene_.geometry();
  const Eigen::Isometry3d T_C_W = T_W_C.inverse();
  const Eigen::Matrix3d R_C_W = T_C_W.linear();
  const Eigen::Vector3d t_C_W = T_C_W.translation();
  const Eigen::Vector3d cam_W = T_W_C.translation();

  // 1. Frustum planes in W (inside: n . x + d >= 0), from the four image-corner rays + near.
  std::vector<Plane> planes;
  {
    const double u_lo = -0.5, u_hi = W - 0.5, v_lo = -0.5, v_hi = H - 0.5;
    const Eigen::Vector3d corners[4] = {camera_.ray(u_lo, v_lo), camera_.ray(u_hi, v_lo),
                                        camera_.ray(u_hi, v_hi), camera_.ray(u_lo, v_hi)};
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d n_C = corners[i].cross(corners[(i + 1) % 4]).normalized();
      const Eigen::Vector3d n_W = T_W_C.linear() * n_C;
      planes.emplace_back(static_cast<float>(n_W.x()), static_cast<float>(n_W.y()),
                          static_cast<float>(n_W.z()), static_cast<float>(-n_W.dot(cam_W)));
    }
    const Eigen::Vector3d fwd = T_W_C.linear().col(2);
    planes.emplace_back(static_cast<float>(fwd.x()), static_cast<float>(fwd.y()),
                        static_cast<float>(fwd.z()),
                        static_cast<float>(-fwd.dot(cam_W) - kNearClip));
  }
  std::vector<int> candidates;
  candidates.reserve(4096);
  g.bvh.collect_in_frustum(planes, candidates);

  // 2. Triangle setup in parallel blocks; blocks are concatenated in order so the result,
  // and with it the tie-breaking in the z-buffer, never depends on scheduling.
  const int n_blocks = (static_cast<int>(candidates.size()) + kSetupBlock - 1) / kSetupBlock;
  std::vector<std::vector<raster::ScreenTriangle>> blocks(n_blocks);
  tbb::parallel_for(0, n_blocks, [&](int b) {
    auto& out = blocks[b];
    const int end = std::min(static_cast<int>(candidates.size()), (b + 1) * kSetupBlock);
    for (int k = b * kSetupBlock; k < end; ++k) {
      const int tri = candidates[k];
      const auto& ids = g.triangles[tri];
      Eigen::Vector3d v[3];
      for (int q = 0; q < 3; ++q) v[q] = R_C_W * g.vertices[ids[q]].cast<double>() + t_C_W;
      // Back faces of closed solids are hidden by their front faces: skip them.
      const int object = g.triangle_object[tri];
      if (scene_.objects[object].solid && (v[1] - v[0]).cross(v[2] - v[0]).dot(v[0]) > 0.0) {
        continue;
      }
      Eigen::Vector3d clipped[4];
      const int n = clip_near(v, clipped);
      if (n < 3) continue;
      raster::ScreenVertex s[4];
      for (int q = 0; q < n; ++q) {
        const Eigen::Vector2d px = camera_.project(clipped[q]);
        s[q] = {px.x(), px.y(), 1.0 / clipped[q].z()};
      }
      raster::ScreenTriangle st{};
      if (raster::make_screen_triangle(s[0], s[1], s[2], tri, W, H, st)) out.push_back(st);
      if (n == 4 && raster::make_screen_triangle(s[0], s[2], s[3], tri, W, H, st)) {
        out.push_back(st);
      }
    }
  });
  std::vector<raster::ScreenTriangle> tris;
  for (auto& b : blocks) tris.insert(tris.end(), b.begin(), b.end());

  // 3. Rasterise and shade row bands in parallel.
  RenderedImages out;
  out.bgr.create(H, W, CV_8UC3);
  out.depth.create(H, W, CV_32FC1);
  out.labels.create(H, W, CV_8UC1);
  std::vector<float> inv_z(static_cast<std::size_t>(W) * H, 0.0f);
  std::vector<std::int32_t> tri_id(inv_z.size(), -1);
  const Lighting& light = scene_.lighting;
  const Eigen::Matrix3f R_W_C = T_W_C.linear().cast<float>();
  const Eigen::Vector3f cam_Wf = cam_W.cast<float>();
  const double lambda_a = camera_config_.depth_noise_lambda_a;
  const Eigen::Vector3f sun = light.sun_direction();
  static const DisplayCurve to_display;  // immutable table, built once

  const int n_bands = (H + kBandRows - 1) / kBandRows;
  tbb::parallel_for(0, n_bands, [&](int band) {
    const int r0 = band * kBandRows, r1 = std::min(H, r0 + kBandRows);
    for (const auto& t : tris) {
      if (t.max_y >= r0 && t.min_y < r1) {
        raster::rasterize_rows(t, r0, r1, W, inv_z.data(), tri_id.data());
      }
    }
    for (int v = r0; v < r1; ++v) {
      auto* bgr = out.bgr.ptr<cv::Vec3b>(v);
      auto* depth = out.depth.ptr<float>(v);
      auto* label = out.labels.ptr<std::uint8_t>(v);
      const float ray_y = static_cast<float>((v - camera_.cy) / camera_.fy);
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const Eigen::Vector3f ray_C(static_cast<float>((u - camera_.cx) / camera_.fx), ray_y, 1.0f);
        const int tri = tri_id[i];
        Eigen::Vector3f colour;
        if (tri < 0) {
          colour = sky_colour(light, sun, (R_W_C * ray_C).normalized());
          depth[u] = 0.0f;
          label[u] = static_cast<std::uint8_t>(sky_class_);
        } else {
          const float z = 1.0f / inv_z[i];
          const float range = ray_C.norm() * z;
          const Eigen::Vector3f p_W = R_W_C * (ray_C * z) + cam_Wf;
          const Eigen::Vector3f view = (cam_Wf - p_W) / range;
          const SceneObject& object = scene_.objects[g.triangle_object[tri]];
          colour =
              shade(g, tri, scene_.materials[object.material], light, sun, shadows_, p_W, view);
          const float fog = std::exp(-light.haze_density * range);
          colour = colour * fog + light.haze_colour * (1.0f - fog);
          label[u] = static_cast<std::uint8_t>(object.class_id);
          // Axial noise: the range along the pixel's ray gets N(0, (lambda_a r^2)^2), so the
          // noisy point stays on the ray; depth is its optical-axis z. A surface beyond
          // max_range gives no return at all: the noise model holds within the sensor's
          // range only, and applied to a surface 100 m away (sigma 50 m) it would put
          // phantom returns anywhere along the ray, right in front of the camera. Within
          // range, the limits apply to what the sensor measures, so a noisy return beyond
          // max_range (or nearer than min_range) is no return either.
          const double noisy =
              range + axial_noise_sigma(lambda_a, range) * standard_normal(seed, i);
          depth[u] =
              range <= camera_.max_range && noisy >= camera_.min_range && noisy <= camera_.max_range
                  ? static_cast<float>(z * noisy / range)
                  : 0.0f;
        }
        colour *= light.exposure;
        bgr[u] = cv::Vec3b(to_display(colour.z()), to_display(colour.y()), to_display(colour.x()));
      }
    }
  });
  return out;
}

}  // namespace semex
