#include "prehend/geometry/repair.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace prehend::geometry {

namespace {

constexpr std::int32_t kNone = -1;

// ---------------------------------------------------------------------------------------------
// Welding on a uniform hash grid. Cells are at least the tolerance wide, so every vertex within
// the tolerance of p lies in p's cell or in a neighbouring cell on a side p is closer than the
// tolerance to. Vertices are visited in index order; each joins the nearest earlier
// representative within the tolerance or becomes a representative itself (so representatives
// are more than the tolerance apart). Expected O(n).
class WeldGrid {
 public:
  WeldGrid(const Vec3& origin, double cell, std::size_t expected)
      : origin_(origin), inv_cell_(1.0 / cell) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, kNone);
    mask_ = capacity - 1;
  }

  // Representative of `v` (itself if none within tolerance). Positions must outlive the grid.
  std::int32_t weld(const std::vector<Vec3>& points, std::int32_t v, double tol) {
    const Vec3& p = points[v];
    const Eigen::Vector3d f = (p - origin_) * inv_cell_;
    Eigen::Array3i lo, hi, c;
    const double tol_cells = tol * inv_cell_;
    for (int k = 0; k < 3; ++k) {
      c[k] = static_cast<int>(std::floor(f[k]));
      lo[k] = f[k] - c[k] <= tol_cells ? c[k] - 1 : c[k];
      hi[k] = c[k] + 1 - f[k] <= tol_cells ? c[k] + 1 : c[k];
    }
    std::int32_t best = kNone;
    double best_sq = tol * tol;
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) {
          const std::size_t slot = find(points, {x, y, z});
          for (std::int32_t r = slots_[slot]; r != kNone; r = next_[r]) {
            const double sq = (points[r] - p).squaredNorm();
            // The nearest; among equally near, the lowest index (deterministic).
            if (sq < best_sq || (sq == best_sq && (best == kNone || r < best))) {
              best = r;
              best_sq = sq;
            }
          }
        }
    if (best != kNone) return best;
    if (next_.size() < points.size()) next_.resize(points.size(), kNone);
    const std::size_t slot = find(points, c);
    next_[v] = slots_[slot];
    slots_[slot] = v;
    return v;
  }

 private:
  Eigen::Array3i cell_of(const Vec3& p) const {
    const Eigen::Vector3d f = (p - origin_) * inv_cell_;
    return {static_cast<int>(std::floor(f[0])), static_cast<int>(std::floor(f[1])),
            static_cast<int>(std::floor(f[2]))};
  }
  // The slot holding `cell`'s list, or the empty slot where it would go (linear probing; the
  // key is not stored, it is recomputed from the list's first vertex).
  std::size_t find(const std::vector<Vec3>& points, const Eigen::Array3i& cell) const {
    std::uint64_t h = static_cast<std::uint32_t>(cell[0]) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint32_t>(cell[1]) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint32_t>(cell[2]) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    h ^= h >> 29;
    for (std::size_t slot = h & mask_;; slot = (slot + 1) & mask_) {
      const std::int32_t head = slots_[slot];
      if (head == kNone || (cell_of(points[head]) == cell).all()) return slot;
    }
  }

  Vec3 origin_;
  double inv_cell_;
  std::vector<std::int32_t> slots_;  // first representative of a cell, or kNone
  std::vector<std::int32_t> next_;   // next representative in the same cell
  std::size_t mask_ = 0;
};

// ---------------------------------------------------------------------------------------------
struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::int32_t root(std::int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::int32_t a, std::int32_t b) {
    a = root(a);
    b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::int32_t> parent;
};

// Solid angle of triangle (a, b, c) seen from the origin (A. Van Oosterom and J. Strackee, "The
// solid angle of a plane triangle", IEEE Trans. Biomed. Eng. 30(2), 1983).
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(num, den);
}

Triangle oriented(const Triangle& t, bool flip) {
  return flip ? Triangle{t[0], t[2], t[1]} : t;
}

}  // namespace

RepairReport repair(TriangleMesh& mesh, const RepairOptions& options) {
  RepairReport report;
  report.input_vertices = mesh.num_vertices();
  report.input_triangles = mesh.num_triangles();
  const auto num_v = static_cast<std::int64_t>(mesh.num_vertices());

  // 1. Triangles that cannot be used at all: an index out of range or a non-finite corner.
  std::vector<char> used(mesh.num_vertices(), 0);
  std::vector<Triangle> tris;
  tris.reserve(mesh.num_triangles());
  for (const Triangle& t : mesh.triangles) {
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k)
      ok = t[k] >= 0 && t[k] < num_v && mesh.vertices[t[k]].allFinite();
    if (!ok) {
      ++report.invalid_removed;
      continue;
    }
    tris.push_back(t);
    for (int k = 0; k < 3; ++k) used[t[k]] = 1;
  }

  // 2. Weld the used vertices.
  BoundingBox box;
  std::size_t num_used = 0;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    if (used[v]) {
      box.extend(mesh.vertices[v]);
      ++num_used;
    }
  const double diagonal = box.diagonal();
  const double tol = std::max(0.0, options.weld_tolerance_rel) * diagonal;
  std::vector<std::int32_t> rep(mesh.num_vertices(), kNone);
  if (num_used > 0) {
    // Cells 8x the tolerance keep the neighbour lookups near one per vertex; the floor keeps
    // cell indices within int range for tiny or zero tolerances.
    const double cell = std::max({8.0 * tol, 1e-8 * diagonal, 1e-300});
    WeldGrid grid(box.min, cell, num_used);
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
      if (!used[v]) continue;
      rep[v] = grid.weld(mesh.vertices, static_cast<std::int32_t>(v), tol);
      if (rep[v] != static_cast<std::int32_t>(v)) ++report.welded_vertices;
    }
  }

  // 3. Degenerate triangles: a repeated index after welding, or (numerically) zero area.
  std::size_t kept = 0;
  for (const Triangle& t0 : tris) {
    const Triangle t{rep[t0[0]], rep[t0[1]], rep[t0[2]]};
    bool degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (!degenerate) {
      const Vec3 e1 = mesh.vertices[t[1]] - mesh.vertices[t[0]];
      const Vec3 e2 = mesh.vertices[t[2]] - mesh.vertices[t[0]];
      const double doubled_area = e1.cross(e2).norm();
      degenerate = !(doubled_area > 1e-12 * e1.norm() * e2.norm());
    }
    if (degenerate)
      ++report.degenerate_removed;
    else
      tris[kept++] = t;
  }
  tris.resize(kept);

  // 4. Duplicates: the same vertex set as an earlier triangle (either winding).
  {
    // Key: the sorted corner indices packed into two words, and the triangle's position.
    struct Key {
      std::uint64_t ab, c_index;
    };
    std::vector<Key> keys(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
      std::array<std::int32_t, 3> v = tris[i];
      std::sort(v.begin(), v.end());
      keys[i] = {(static_cast<std::uint64_t>(v[0]) << 32) | static_cast<std::uint32_t>(v[1]),
                 (static_cast<std::uint64_t>(v[2]) << 32) | i};
    }
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
      return a.ab != b.ab ? a.ab < b.ab : a.c_index < b.c_index;
    });
    auto same_set = [](const Key& a, const Key& b) {
      return a.ab == b.ab && (a.c_index >> 32) == (b.c_index >> 32);
    };
    std::vector<char> duplicate(tris.size(), 0);
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (same_set(keys[i], keys[i - 1])) duplicate[keys[i].c_index & 0xffffffffu] = 1;
    kept = 0;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      if (duplicate[i])
        ++report.duplicate_removed;
      else
        tris[kept++] = tris[i];
    }
    tris.resize(kept);
  }

  // 5. Compact the vertices: representatives used by a kept triangle, in input order.
  {
    std::vector<std::int32_t> new_index(mesh.num_vertices(), kNone);
    for (const Triangle& t : tris)
      for (int k = 0; k < 3; ++k) new_index[t[k]] = 0;
    std::vector<Vec3> vertices;
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
      if (new_index[v] == 0) {
        new_index[v] = static_cast<std::int32_t>(vertices.size());
        vertices.push_back(mesh.vertices[v]);
      }
    for (Triangle& t : tris)
      for (int k = 0; k < 3; ++k) t[k] = new_index[t[k]];
    report.unreferenced_removed = mesh.num_vertices() - report.welded_vertices - vertices.size();
    mesh.vertices = std::move(vertices);
  }
  mesh.triangles = std::move(tris);
  const std::size_t nf = mesh.num_triangles();
  const std::size_t nv = mesh.num_vertices();
  if (nf == 0) return report;

  // 6. Edges: half-edges bucketed by their smaller vertex (counting sort), then sorted by the
  // larger one inside each small bucket. Edge k of triangle t runs t[k] -> t[k+1].
  std::vector<std::uint32_t> bucket_start(nv + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++bucket_start[std::min(t[k], t[(k + 1) % 3]) + 1];
  std::partial_sum(bucket_start.begin(), bucket_start.end(), bucket_start.begin());
  // Each bucket entry packs (larger vertex << 32 | half-edge 3 t + k), so sorting the words
  // sorts by the other end and keeps the half-edges of one edge in triangle order.
  std::vector<std::uint64_t> halfedges(3 * nf);
  {
    std::vector<std::uint32_t> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (std::size_t t = 0; t < nf; ++t)
      for (int k = 0; k < 3; ++k) {
        const Triangle& tri = mesh.triangles[t];
        const std::int32_t a = tri[k], b = tri[(k + 1) % 3];
        halfedges[fill[std::min(a, b)]++] =
            (static_cast<std::uint64_t>(std::max(a, b)) << 32) | (3 * t + k);
      }
  }
  auto forward = [&](std::uint32_t he) {  // runs from the smaller to the larger vertex
    const Triangle& tri = mesh.triangles[he / 3];
    return tri[he % 3] < tri[(he % 3 + 1) % 3];
  };

  UnionFind shells_uf(nf);
  std::vector<char> shell_open_mark(nf, 0);  // triangle touches a boundary or non-manifold edge
  // Manifold adjacency: for half-edge 3t+k, the triangle across it and whether both triangles
  // run the edge the same way (then one of them must flip).
  std::vector<std::int32_t> across(3 * nf, kNone);
  std::vector<char> same_way(3 * nf, 0);
  struct Pair {
    std::uint32_t a, b;
  };
  std::vector<Pair> manifold_pairs;
  manifold_pairs.reserve(3 * nf / 2);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto begin = halfedges.begin() + bucket_start[v];
    const auto end = halfedges.begin() + bucket_start[v + 1];
    std::sort(begin, end);
    for (auto g = begin; g != end;) {
      auto g_end = g + 1;
      while (g_end != end && (*g_end >> 32) == (*g >> 32)) ++g_end;
      const auto count = g_end - g;
      if (count == 1) {
        ++report.boundary_edges;
        shell_open_mark[static_cast<std::uint32_t>(*g) / 3] = 1;
      } else if (count == 2) {
        const auto a = static_cast<std::uint32_t>(g[0]), b = static_cast<std::uint32_t>(g[1]);
        across[a] = static_cast<std::int32_t>(b / 3);
        across[b] = static_cast<std::int32_t>(a / 3);
        same_way[a] = same_way[b] = forward(a) == forward(b);
        manifold_pairs.push_back({a, b});
        shells_uf.join(static_cast<std::int32_t>(a / 3), static_cast<std::int32_t>(b / 3));
      } else {
        ++report.non_manifold_edges;
        const auto first = static_cast<std::int32_t>(static_cast<std::uint32_t>(*g) / 3);
        for (auto h = g; h != g_end; ++h) {
          const auto t = static_cast<std::int32_t>(static_cast<std::uint32_t>(*h) / 3);
          shell_open_mark[t] = 1;
          shells_uf.join(first, t);
        }
      }
      g = g_end;
    }
  }
  report.manifold = report.non_manifold_edges == 0;
  report.closed = report.boundary_edges == 0 && report.non_manifold_edges == 0;

  // Shell ids in order of their first triangle.
  std::vector<std::int32_t> shell(nf);
  std::vector<std::int32_t> shell_of_root(nf, kNone);
  std::size_t num_shells = 0;
  for (std::size_t t = 0; t < nf; ++t) {
    const std::int32_t r = shells_uf.root(static_cast<std::int32_t>(t));
    if (shell_of_root[r] == kNone) shell_of_root[r] = static_cast<std::int32_t>(num_shells++);
    shell[t] = shell_of_root[r];
  }
  report.shells = num_shells;
  std::vector<char> shell_closed(num_shells, 1);
  for (std::size_t t = 0; t < nf; ++t)
    if (shell_open_mark[t]) shell_closed[shell[t]] = 0;

  std::vector<char> flip(nf, 0);
  if (options.orient_outward) {
    // 7. Consistent winding by breadth-first search over manifold edges, one patch at a time.
    // An open patch keeps the winding most of its triangles came with.
    std::vector<char> visited(nf, 0);
    std::vector<std::int32_t> patch;
    for (std::size_t seed = 0; seed < nf; ++seed) {
      if (visited[seed]) continue;
      patch.clear();
      patch.push_back(static_cast<std::int32_t>(seed));
      visited[seed] = 1;
      for (std::size_t q = 0; q < patch.size(); ++q) {
        const std::int32_t t = patch[q];
        for (int k = 0; k < 3; ++k) {
          const std::int32_t u = across[3 * t + k];
          if (u == kNone || visited[u]) continue;
          visited[u] = 1;
          flip[u] = flip[t] ^ same_way[3 * t + k];
          patch.push_back(u);
        }
      }
      std::size_t flipped = 0;
      for (const std::int32_t t : patch) flipped += flip[t];
      if (2 * flipped > patch.size())
        for (const std::int32_t t : patch) flip[t] ^= 1;
    }

    // 8. Closed shells outward: signed volume (relative to the shell's box centre) positive.
    std::vector<BoundingBox> shell_box(num_shells);
    for (std::size_t t = 0; t < nf; ++t)
      for (int k = 0; k < 3; ++k) shell_box[shell[t]].extend(mesh.vertices[mesh.triangles[t][k]]);
    std::vector<double> volume6(num_shells, 0.0);
    std::vector<std::int32_t> largest_face(num_shells, kNone);
    std::vector<double> largest_area(num_shells, -1.0);
    for (std::size_t t = 0; t < nf; ++t) {
      const std::int32_t s = shell[t];
      if (!shell_closed[s]) continue;
      const Vec3 ref = 0.5 * (shell_box[s].min + shell_box[s].max);
      const Triangle tri = oriented(mesh.triangles[t], flip[t]);
      const Vec3 a = mesh.vertices[tri[0]] - ref;
      const Vec3 b = mesh.vertices[tri[1]] - ref;
      const Vec3 c = mesh.vertices[tri[2]] - ref;
      volume6[s] += a.dot(b.cross(c));
      const double area = (b - a).cross(c - a).squaredNorm();
      if (area > largest_area[s]) {
        largest_area[s] = area;
        largest_face[s] = static_cast<std::int32_t>(t);
      }
    }
    std::vector<char> flip_shell(num_shells, 0);
    std::vector<std::size_t> closed_shells;
    for (std::size_t s = 0; s < num_shells; ++s)
      if (shell_closed[s]) {
        closed_shells.push_back(s);
        flip_shell[s] = volume6[s] < 0.0;
      }

    // 9. Nesting: a closed shell inside an odd number of other closed shells bounds a cavity and
    // gets negative volume. Containment of a point of shell s (its largest face's centroid) in
    // shell c is decided by c's winding number there (sum of solid angles / 4 pi), after a
    // bounding-box and volume prefilter. The winding number is used rather than ray parity
    // because it has no degenerate cases when a ray grazes an edge or vertex.
    if (closed_shells.size() > 1) {
      std::vector<std::vector<std::int32_t>> faces_of(num_shells);
      for (std::size_t t = 0; t < nf; ++t)
        if (shell_closed[shell[t]]) faces_of[shell[t]].push_back(static_cast<std::int32_t>(t));
      std::vector<std::size_t> depth(num_shells, 0);
      for (const std::size_t s : closed_shells) {
        const Triangle& f = mesh.triangles[largest_face[s]];
        const Vec3 q = (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0;
        for (const std::size_t c : closed_shells) {
          if (c == s || std::abs(volume6[c]) <= std::abs(volume6[s])) continue;
          if (!shell_box[c].contains(shell_box[s].min) || !shell_box[c].contains(shell_box[s].max))
            continue;
          double omega = 0.0;
          for (const std::int32_t t : faces_of[c]) {
            const Triangle tri = oriented(mesh.triangles[t], flip[t]);  // consistent by now
            omega += solid_angle(mesh.vertices[tri[0]] - q, mesh.vertices[tri[1]] - q,
                                 mesh.vertices[tri[2]] - q);
          }
          if (std::abs(omega) > 2.0 * std::numbers::pi) ++depth[s];
        }
      }
      for (const std::size_t s : closed_shells)
        if (depth[s] % 2 == 1) flip_shell[s] ^= 1;
    }
    for (std::size_t t = 0; t < nf; ++t) flip[t] ^= flip_shell[shell[t]];
    for (std::size_t t = 0; t < nf; ++t) {
      if (!flip[t]) continue;
      mesh.triangles[t] = oriented(mesh.triangles[t], true);
      ++report.flipped;
    }
  }
  for (std::size_t s = 0; s < num_shells; ++s) report.closed_shells += shell_closed[s];

  // 10. Manifold edges whose triangles still disagree (a non-orientable patch, or orientation
  // switched off).
  for (const Pair& p : manifold_pairs)
    if (same_way[p.a] ^ flip[p.a / 3] ^ flip[p.b / 3]) ++report.inconsistent_edges;
  return report;
}

}  // namespace prehend::geometry
