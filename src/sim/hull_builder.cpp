#include "semex/sim/hull_builder.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "semex/core/errors.hpp"

namespace semex {
namespace {

struct Section {
  double half_beam;
  double keel_z;
  double deck_z;
};

Section section_at(const HullParams& p, double s) {
  Section sec{};
  double factor = 1.0;
  if (s < 0.1) factor = 0.88 + 0.12 * std::sin(0.5 * M_PI * s / 0.1);  // transom narrows
  const double bow_start = 1.0 - p.bow_fraction;
  if (s > bow_start) {
    const double t = (s - bow_start) / p.bow_fraction;
    factor = std::max(0.01, 1.0 - t * t);  // ogive bow, not quite a point (no degenerate faces)
  }
  sec.half_beam = 0.5 * p.beam * factor;
  sec.keel_z = s > 0.8 ? p.depth * 0.45 * std::pow((s - 0.8) / 0.2, 2.0) : 0.0;
  sec.deck_z = p.depth + p.sheer * std::pow(std::max(0.0, (s - 0.6) / 0.4), 2.0);
  return sec;
}

// Adds triangle (a, b, c), flipped if needed so its normal points along `outward`.
void add_oriented(TriangleMesh& m, int a, int b, int c, const Eigen::Vector3d& outward) {
  const Eigen::Vector3d pa = m.vertices[a].cast<double>(), pb = m.vertices[b].cast<double>(),
                        pc = m.vertices[c].cast<double>();
  const Eigen::Vector3d n = (pb - pa).cross(pc - pa);
  if (n.squaredNorm() < 1e-18) return;  // degenerate at the bow tip
  if (n.dot(outward) >= 0.0) {
    m.triangles.emplace_back(a, b, c);
  } else {
    m.triangles.emplace_back(a, c, b);
  }
}

}  // namespace

void HullParams::validate() const {
  check_field(length > kMinLength && length < kMaxLength, "length", "must be in (1, 1000) m");
  check_field(beam > kMinBeam && beam < length, "beam", "must be in (0.5, length) m");
  check_field(depth > kMinDepth && depth < kMaxDepth, "depth", "must be in (0.5, 100) m");
  check_field(bow_fraction > 0.05 && bow_fraction < 0.9, "bow_fraction", "must be in (0.05, 0.9)");
  check_field(bilge_exponent >= 2.0 && bilge_exponent <= 20.0, "bilge_exponent",
              "must be in [2, 20]");
  check_field(sheer >= 0.0 && sheer < depth, "sheer", "must be in [0, depth)");
  check_field(stations >= 4 && stations <= 1000, "stations", "must be in [4, 1000]");
  check_field(section_points >= 2 && section_points <= 200, "section_points",
              "must be in [2, 200]");
  check_field(stern_keel.allFinite(), "stern_keel", "must be finite");
  check_field(std::isfinite(yaw), "yaw_deg", "must be finite");
}

TriangleMesh build_hull_mesh(const HullParams& p) {
  p.validate();
  const int n_st = p.stations;
  const int P = p.section_points;
  const int ring = 2 * P + 1;  // port deck edge .. keel .. starboard deck edge
  const double e = 2.0 / p.bilge_exponent;
  TriangleMesh m;
  std::vector<Section> sections(n_st);
  for (int i = 0; i < n_st; ++i) {
    const double s = static_cast<double>(i) / (n_st - 1);
    sections[i] = section_at(p, s);
    const Section& sec = sections[i];
    for (int k = 0; k < ring; ++k) {
      const int j = k <= P ? k : 2 * P - k;
      const double side = k <= P ? 1.0 : -1.0;  // port (+y) first
      const double theta = 0.5 * M_PI * j / P;
      const double y = side * sec.half_beam * std::pow(std::cos(theta), e);
      const double z = sec.deck_z - (sec.deck_z - sec.keel_z) * std::pow(std::sin(theta), e);
      m.vertices.emplace_back(static_cast<float>(s * p.length), static_cast<float>(y),
                              static_cast<float>(z));
    }
  }
  auto idx = [ring](int i, int k) { return i * ring + k; };
  // Sides: the cross-sections are convex, so "away from the section's centre" is outward.
  for (int i = 0; i + 1 < n_st; ++i) {
    for (int k = 0; k + 1 < ring; ++k) {
      const Eigen::Vector3d centroid = (m.vertices[idx(i, k)] + m.vertices[idx(i, k + 1)] +
                                        m.vertices[idx(i + 1, k)] + m.vertices[idx(i + 1, k + 1)])
                                           .cast<double>() /
                                       4.0;
      const Section& sec = sections[i];
      const Eigen::Vector3d axis(centroid.x(), 0.0, 0.5 * (sec.keel_z + sec.deck_z));
      Eigen::Vector3d outward = centroid - axis;
      outward.x() = 0.0;
      add_oriented(m, idx(i, k), idx(i, k + 1), idx(i + 1, k + 1), outward);
      add_oriented(m, idx(i, k), idx(i + 1, k + 1), idx(i + 1, k), outward);
    }
  }
  // Smooth normals on the sides only: area-weighted face normals summed per vertex.
  const std::size_t side_vertices = m.vertices.size();
  std::vector<Eigen::Vector3d> acc(side_vertices, Eigen::Vector3d::Zero());
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    for (int q = 0; q < 3; ++q) acc[t[q]] += n;
  }
  for (const auto& n : acc) m.normals.push_back(n.normalized().cast<float>());

  // Deck: its own vertices so the deck edge is a crease, not a smoothed curve.
  const int deck0 = static_cast<int>(m.vertices.size());
  for (int i = 0; i < n_st; ++i) {
    m.vertices.push_back(m.vertices[idx(i, 0)]);
    m.vertices.push_back(m.vertices[idx(i, 2 * P)]);
    m.normals.emplace_back(0.f, 0.f, 1.f);
    m.normals.emplace_back(0.f, 0.f, 1.f);
  }
  for (int i = 0; i + 1 < n_st; ++i) {
    const int a = deck0 + 2 * i, b = deck0 + 2 * i + 1, c = deck0 + 2 * i + 3,
              d = deck0 + 2 * i + 2;
    add_oriented(m, a, b, c, Eigen::Vector3d::UnitZ());
    add_oriented(m, a, c, d, Eigen::Vector3d::UnitZ());
  }
  // Transom and bow caps: fans around the section centroid.
  for (const int i : {0, n_st - 1}) {
    const Eigen::Vector3d outward(i == 0 ? -1.0 : 1.0, 0.0, 0.0);
    const int first = static_cast<int>(m.vertices.size());
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (int k = 0; k < ring; ++k) {
      m.vertices.push_back(m.vertices[idx(i, k)]);
      m.normals.push_back(outward.cast<float>());
      centre += m.vertices[idx(i, k)];
    }
    m.vertices.push_back(centre / static_cast<float>(ring));
    m.normals.push_back(outward.cast<float>());
    const int c = static_cast<int>(m.vertices.size()) - 1;
    for (int k = 0; k < ring; ++k) {
      add_oriented(m, c, first + k, first + (k + 1) % ring, outward);
    }
  }
  // Local hull frame -> world.
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(static_cast<float>(p.yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  const Eigen::Vector3f t = p.stern_keel.cast<float>();
  for (auto& v : m.vertices) v = R * v + t;
  for (auto& n : m.normals) n = R * n;
  return m;
}

}  // namespace semex
