#include "prehend/geometry/primitives.h"

#include <cassert>
#include <cmath>
#include <numbers>

namespace prehend::geometry {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::int32_t add(TriangleMesh& mesh, const Vec3& p) {
  mesh.vertices.push_back(p);
  return static_cast<std::int32_t>(mesh.vertices.size() - 1);
}

// Quad a b c d, counter-clockwise seen from outside, as two triangles.
void add_quad(TriangleMesh& mesh, std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) {
  mesh.triangles.push_back({a, b, c});
  mesh.triangles.push_back({a, c, d});
}

}  // namespace

void append(TriangleMesh& mesh, const TriangleMesh& other, bool reverse) {
  const auto offset = static_cast<std::int32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const Triangle& t : other.triangles)
    mesh.triangles.push_back(reverse ? Triangle{t[0] + offset, t[2] + offset, t[1] + offset}
                                     : Triangle{t[0] + offset, t[1] + offset, t[2] + offset});
}

TriangleMesh make_box(const Vec3& size_m, const Vec3& center_m) {
  return make_subdivided_box(size_m, 1, center_m);
}

TriangleMesh make_subdivided_box(const Vec3& size_m, int n, const Vec3& center_m) {
  assert(n >= 1);
  TriangleMesh mesh;
  // Vertices on the box surface, indexed by their integer grid coordinates (0..n on each axis).
  std::vector<std::int32_t> index((n + 1) * (n + 1) * (n + 1), -1);
  auto vertex = [&](int i, int j, int k) {
    std::int32_t& id = index[(i * (n + 1) + j) * (n + 1) + k];
    if (id < 0) {
      const Vec3 unit(static_cast<double>(i) / n - 0.5, static_cast<double>(j) / n - 0.5,
                      static_cast<double>(k) / n - 0.5);
      id = add(mesh, center_m + size_m.cwiseProduct(unit));
    }
    return id;
  };
  // For each axis a and side, the face spans axes b = a+1 and c = a+2; (b, c, a) is a cyclic
  // (right-handed) triple, so u along b then v along c is counter-clockwise seen from +a.
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side = 0; side < 2; ++side)
      for (int u = 0; u < n; ++u)
        for (int v = 0; v < n; ++v) {
          auto at = [&](int du, int dv) {
            int ijk[3];
            ijk[a] = side * n;
            ijk[b] = u + du;
            ijk[c] = v + dv;
            return vertex(ijk[0], ijk[1], ijk[2]);
          };
          if (side == 1)
            add_quad(mesh, at(0, 0), at(1, 0), at(1, 1), at(0, 1));
          else
            add_quad(mesh, at(0, 0), at(0, 1), at(1, 1), at(1, 0));
        }
  }
  return mesh;
}

TriangleMesh make_uv_sphere(double radius_m, int segments, int rings) {
  assert(segments >= 3 && rings >= 2);
  TriangleMesh mesh;
  const std::int32_t north = add(mesh, Vec3(0, 0, radius_m));
  for (int r = 1; r < rings; ++r) {
    const double theta = std::numbers::pi * r / rings;  // polar angle from +z
    for (int s = 0; s < segments; ++s) {
      const double phi = kTwoPi * s / segments;
      add(mesh, radius_m * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                std::cos(theta)));
    }
  }
  const std::int32_t south = add(mesh, Vec3(0, 0, -radius_m));
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.push_back({north, ring(1, s), ring(1, s + 1)});
    mesh.triangles.push_back({south, ring(rings - 1, s + 1), ring(rings - 1, s)});
    for (int r = 1; r + 1 < rings; ++r)
      add_quad(mesh, ring(r, s), ring(r + 1, s), ring(r + 1, s + 1), ring(r, s + 1));
  }
  return mesh;
}

TriangleMesh make_cylinder(double radius_m, double height_m, int segments) {
  assert(segments >= 3);
  TriangleMesh mesh;
  const double h = 0.5 * height_m;
  const std::int32_t top = add(mesh, Vec3(0, 0, h));
  const std::int32_t bottom = add(mesh, Vec3(0, 0, -h));
  for (int s = 0; s < segments; ++s) {
    const double phi = kTwoPi * s / segments;
    const Vec3 p(radius_m * std::cos(phi), radius_m * std::sin(phi), 0.0);
    add(mesh, p + Vec3(0, 0, -h));
    add(mesh, p + Vec3(0, 0, h));
  }
  auto lo = [&](int s) { return 2 + 2 * (s % segments); };
  auto hi = [&](int s) { return 3 + 2 * (s % segments); };
  for (int s = 0; s < segments; ++s) {
    add_quad(mesh, lo(s), lo(s + 1), hi(s + 1), hi(s));
    mesh.triangles.push_back({top, hi(s), hi(s + 1)});
    mesh.triangles.push_back({bottom, lo(s + 1), lo(s)});
  }
  return mesh;
}

TriangleMesh make_torus(double major_radius_m, double minor_radius_m, int segments_major,
                        int segments_minor) {
  assert(segments_major >= 3 && segments_minor >= 3);
  TriangleMesh mesh;
  for (int i = 0; i < segments_major; ++i) {
    const double phi = kTwoPi * i / segments_major;
    const Vec3 radial(std::cos(phi), std::sin(phi), 0.0);
    for (int j = 0; j < segments_minor; ++j) {
      const double theta = kTwoPi * j / segments_minor;
      add(mesh, (major_radius_m + minor_radius_m * std::cos(theta)) * radial +
                    Vec3(0, 0, minor_radius_m * std::sin(theta)));
    }
  }
  auto at = [&](int i, int j) {
    return (i % segments_major) * segments_minor + (j % segments_minor);
  };
  for (int i = 0; i < segments_major; ++i)
    for (int j = 0; j < segments_minor; ++j)
      add_quad(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return mesh;
}

TriangleMesh make_hollow_box(const Vec3& outer_size_m, const Vec3& inner_size_m,
                             const Vec3& center_m) {
  TriangleMesh mesh = make_box(outer_size_m, center_m);
  append(mesh, make_box(inner_size_m, center_m), /*reverse=*/true);
  return mesh;
}

}  // namespace prehend::geometry
