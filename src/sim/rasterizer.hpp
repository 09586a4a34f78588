#pragma once
// Scan conversion shared by the camera renderer and the sun's shadow map: triangles already
// in screen coordinates carry one attribute `d` that is linear in screen space (1/z for a
// perspective camera, negated distance for an orthographic one); the larger d wins.
// Private to src/sim.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace semex::raster {

struct ScreenVertex {
  double x, y;  // pixel coordinates; pixel (u, v) has its centre at (u, v)
  double d;     // depth attribute, larger = closer
};

struct ScreenTriangle {
  ScreenVertex v[3];
  int id;  // triangle index in the scene
  int min_y, max_y;
};

// Builds a ScreenTriangle if any pixel centre of a width x height image may lie inside.
[[nodiscard]] inline bool make_screen_triangle(const ScreenVertex& a, const ScreenVertex& b,
                                               const ScreenVertex& c, int id, int width, int height,
                                               ScreenTriangle& out) {
  const double min_x = std::min({a.x, b.x, c.x}), max_x = std::max({a.x, b.x, c.x});
  const double min_y = std::min({a.y, b.y, c.y}), max_y = std::max({a.y, b.y, c.y});
  if (max_x < 0.0 || min_x > width - 1 || max_y < 0.0 || min_y > height - 1) return false;
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::abs(area) < 1e-12) return false;
  out.v[0] = a;
  out.v[1] = b;
  out.v[2] = c;
  out.id = id;
  out.min_y = std::max(0, static_cast<int>(std::ceil(min_y)));
  out.max_y = std::min(height - 1, static_cast<int>(std::floor(max_y)));
  return out.min_y <= out.max_y;
}

// Rasterises `t` into rows [row_begin, row_end) of depth/id buffers (row-major, `width`
// wide). Pixel centres on an edge count as inside, so shared edges leave no cracks.
inline void rasterize_rows(const ScreenTriangle& t, int row_begin, int row_end, int width,
                           float* depth, std::int32_t* ids) {
  const int y0 = std::max(row_begin, t.min_y), y1 = std::min(row_end - 1, t.max_y);
  if (y0 > y1) return;
  const ScreenVertex &a = t.v[0], &b = t.v[1], &c = t.v[2];
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const double inv_area = 1.0 / area;
  for (int y = y0; y <= y1; ++y) {
    // The x span of the triangle on this row, from its three edges, so thin triangles do
    // not scan their whole bounding box.
    double lo = 1e300, hi = -1e300;
    const ScreenVertex* e[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
    for (const auto& edge : e) {
      const ScreenVertex &p = *edge[0], &q = *edge[1];
      if ((y < std::min(p.y, q.y)) || (y > std::max(p.y, q.y))) continue;
      if (p.y == q.y) {
        lo = std::min({lo, p.x, q.x});
        hi = std::max({hi, p.x, q.x});
      } else {
        const double x = p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    const int x0 = std::max(0, static_cast<int>(std::ceil(lo - 1e-9)));
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(hi + 1e-9)));
    float* drow = depth + static_cast<std::ptrdiff_t>(y) * width;
    std::int32_t* irow = ids + static_cast<std::ptrdiff_t>(y) * width;
    for (int x = x0; x <= x1; ++x) {
      const double w0 = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) * inv_area;
      const double w1 = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) * inv_area;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
      const auto d = static_cast<float>(w0 * a.d + w1 * b.d + w2 * c.d);
      if (d > drow[x]) {
        drow[x] = d;
        irow[x] = t.id;
      }
    }
  }
}

}  // namespace semex::raster
