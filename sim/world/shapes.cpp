#include "sim/world/shapes.hpp"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace sb::sim {

namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

void add_quad(Mesh& m, int a, int b, int c, int d) {
  m.triangles.emplace_back(a, b, c);
  m.triangles.emplace_back(a, c, d);
}

// Flips every triangle that faces `inside`: makes a convex mesh outward without bookkeeping.
void orient_convex(Mesh& m, const Eigen::Vector3f& inside) {
  for (auto& t : m.triangles) {
    const Eigen::Vector3f& a = m.vertices[t(0)];
    const Eigen::Vector3f n = (m.vertices[t(1)] - a).cross(m.vertices[t(2)] - a);
    if (n.dot(a - inside) < 0) std::swap(t(1), t(2));
  }
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

double cross2(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return double(a.x() - o.x()) * (b.y() - o.y()) - double(a.y() - o.y()) * (b.x() - o.x());
}

bool inside_triangle(const Eigen::Vector2f& p, const Eigen::Vector2f& a, const Eigen::Vector2f& b,
                     const Eigen::Vector2f& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

// Ear clipping of a counter-clockwise simple polygon: n - 2 triangles of polygon indices.
std::vector<Eigen::Vector3i> ear_clip(const std::vector<Eigen::Vector2f>& poly) {
  std::vector<int> idx(poly.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::vector<Eigen::Vector3i> out;
  while (idx.size() > 3) {
    bool clipped = false;
    const std::size_t n = idx.size();
    for (std::size_t i = 0; i < n && !clipped; ++i) {
      const int a = idx[(i + n - 1) % n], b = idx[i], c = idx[(i + 1) % n];
      if (cross2(poly[a], poly[b], poly[c]) <= 0) continue;  // reflex or flat corner
      bool empty = true;
      for (int j : idx) {
        if (j != a && j != b && j != c && inside_triangle(poly[j], poly[a], poly[b], poly[c])) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.emplace_back(a, b, c);
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    require(clipped, "prism: footprint is not a simple counter-clockwise polygon");
  }
  out.emplace_back(idx[0], idx[1], idx[2]);
  return out;
}

}  // namespace

Mesh box(float sx_m, float sy_m, float sz_m) {
  require(sx_m > 0 && sy_m > 0 && sz_m > 0, "box: sizes must be > 0");
  Mesh m;
  // Corner i has x = bit 0, y = bit 1, z = bit 2.
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1 ? 0.5f : -0.5f) * sx_m, (i & 2 ? 0.5f : -0.5f) * sy_m,
                            i & 4 ? sz_m : 0.0f);
  }
  add_quad(m, 0, 2, 3, 1);  // -z
  add_quad(m, 4, 5, 7, 6);  // +z
  add_quad(m, 0, 1, 5, 4);  // -y
  add_quad(m, 2, 6, 7, 3);  // +y
  add_quad(m, 0, 4, 6, 2);  // -x
  add_quad(m, 1, 3, 7, 5);  // +x
  return m;
}

Mesh box_at(const Eigen::Vector3f& centre_m, const Eigen::Vector3f& size_m) {
  Mesh m = box(size_m.x(), size_m.y(), size_m.z());
  const Eigen::Vector3f shift = centre_m - Eigen::Vector3f(0, 0, 0.5f * size_m.z());
  for (auto& v : m.vertices) v += shift;
  return m;
}

Mesh frustum(float r_bottom_m, float r_top_m, float height_m, int segments) {
  require(r_bottom_m > 0 && r_top_m > 0 && height_m > 0 && segments >= 3,
          "frustum: radii and height must be > 0 and segments >= 3");
  Mesh m;
  for (int i = 0; i < segments; ++i) {
    const float a = kTwoPi * static_cast<float>(i) / static_cast<float>(segments);
    m.vertices.emplace_back(r_bottom_m * std::cos(a), r_bottom_m * std::sin(a), 0.0f);
    m.vertices.emplace_back(r_top_m * std::cos(a), r_top_m * std::sin(a), height_m);
  }
  const int cb = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0f, 0.0f, 0.0f);
  m.vertices.emplace_back(0.0f, 0.0f, height_m);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    add_quad(m, 2 * i, 2 * j, 2 * j + 1, 2 * i + 1);
    m.triangles.emplace_back(cb, 2 * j, 2 * i);
    m.triangles.emplace_back(cb + 1, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

Mesh cone(float radius_m, float height_m, int segments) {
  require(radius_m > 0 && height_m > 0 && segments >= 3,
          "cone: radius and height must be > 0 and segments >= 3");
  Mesh m;
  for (int i = 0; i < segments; ++i) {
    const float a = kTwoPi * static_cast<float>(i) / static_cast<float>(segments);
    m.vertices.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), 0.0f);
  }
  const int centre = segments, apex = segments + 1;
  m.vertices.emplace_back(0.0f, 0.0f, 0.0f);
  m.vertices.emplace_back(0.0f, 0.0f, height_m);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(i, j, apex);
    m.triangles.emplace_back(centre, j, i);
  }
  return m;
}

Mesh icosphere(float radius_m, int subdivisions) {
  require(radius_m > 0 && subdivisions >= 0 && subdivisions <= 6,
          "icosphere: radius must be > 0 and subdivisions in 0..6");
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  Mesh m;
  m.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : m.vertices) v.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const int id = static_cast<int>(m.vertices.size());
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(m.triangles.size() * 4);
    for (const auto& tri : m.triangles) {
      const int ab = mid(tri(0), tri(1)), bc = mid(tri(1), tri(2)), ca = mid(tri(2), tri(0));
      next.emplace_back(tri(0), ab, ca);
      next.emplace_back(tri(1), bc, ab);
      next.emplace_back(tri(2), ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    m.triangles = std::move(next);
  }
  for (auto& v : m.vertices) v *= radius_m;
  orient_convex(m, Eigen::Vector3f::Zero());
  return m;
}

Mesh prism(const std::vector<Eigen::Vector2f>& footprint_m, float height_m) {
  require(footprint_m.size() >= 3 && height_m > 0,
          "prism: footprint needs >= 3 corners and height must be > 0");
  double area2 = 0;
  const int n = static_cast<int>(footprint_m.size());
  for (int i = 0; i < n; ++i) {
    const auto& a = footprint_m[i];
    const auto& b = footprint_m[(i + 1) % n];
    area2 += double(a.x()) * b.y() - double(b.x()) * a.y();
  }
  require(area2 > 0, "prism: footprint must be counter-clockwise seen from above");
  Mesh m;
  for (const auto& p : footprint_m) {
    m.vertices.emplace_back(p.x(), p.y(), 0.0f);
    m.vertices.emplace_back(p.x(), p.y(), height_m);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    add_quad(m, 2 * i, 2 * j, 2 * j + 1, 2 * i + 1);
  }
  for (const auto& t : ear_clip(footprint_m)) {
    m.triangles.emplace_back(2 * t(0) + 1, 2 * t(1) + 1, 2 * t(2) + 1);  // roof, up
    m.triangles.emplace_back(2 * t(0), 2 * t(2), 2 * t(1));              // floor, down
  }
  return m;
}

Mesh gable_house(float length_m, float width_m, float wall_height_m, float roof_pitch_rad) {
  Mesh m = box(length_m, width_m, wall_height_m);
  const float rise = 0.5f * width_m * std::tan(roof_pitch_rad);
  if (rise <= 1e-3f) return m;
  require(roof_pitch_rad < 1.4f, "gable_house: roof pitch must be below 80 degrees");
  // The roof: a triangular prism along x sitting on the walls.
  Mesh roof;
  const float x = 0.5f * length_m, y = 0.5f * width_m, z = wall_height_m;
  roof.vertices = {{-x, -y, z}, {-x, y, z}, {-x, 0, z + rise},
                   {x, -y, z},  {x, y, z},  {x, 0, z + rise}};
  roof.triangles = {{0, 1, 2}, {3, 5, 4}, {0, 3, 4}, {0, 4, 1},
                    {0, 2, 5}, {0, 5, 3}, {1, 4, 5}, {1, 5, 2}};
  orient_convex(roof, Eigen::Vector3f(0, 0, z + 0.3f * rise));
  m.append(roof);
  return m;
}

Mesh terrain_mesh(const HeightField& ground, const std::function<bool(double, double)>& keep) {
  require(!ground.empty(), "terrain_mesh: the height field needs at least 2 x 2 samples");
  Mesh m;
  m.vertices.reserve(static_cast<std::size_t>(ground.nx) * static_cast<std::size_t>(ground.ny));
  for (int iy = 0; iy < ground.ny; ++iy) {
    for (int ix = 0; ix < ground.nx; ++ix) {
      m.vertices.emplace_back(static_cast<float>(ground.x0_m + ix * ground.cell_m),
                              static_cast<float>(ground.y0_m + iy * ground.cell_m),
                              ground.sample(ix, iy));
    }
  }
  m.triangles.reserve(2 * static_cast<std::size_t>(ground.nx - 1) *
                      static_cast<std::size_t>(ground.ny - 1));
  for (int iy = 0; iy + 1 < ground.ny; ++iy) {
    for (int ix = 0; ix + 1 < ground.nx; ++ix) {
      if (keep && !keep(ground.x0_m + (ix + 0.5) * ground.cell_m,
                        ground.y0_m + (iy + 0.5) * ground.cell_m)) {
        continue;
      }
      const int a = iy * ground.nx + ix;
      add_quad(m, a, a + 1, a + 1 + ground.nx, a + ground.nx);
    }
  }
  return m;
}

Mesh scaled(const Mesh& mesh, const Eigen::Vector3f& scale) {
  Mesh m = mesh;
  for (auto& v : m.vertices) v = v.cwiseProduct(scale);
  return m;
}

double signed_volume(const Mesh& mesh) {
  double v6 = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t(0)].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t(1)].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t(2)].cast<double>();
    v6 += a.dot(b.cross(c));
  }
  return v6 / 6.0;
}

std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds(const Mesh& mesh) {
  if (mesh.vertices.empty()) return {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  Eigen::Vector3f lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

}  // namespace sb::sim
