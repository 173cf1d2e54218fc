// The mirror completion of a one-view graspable component (include/prehend/robot/completion.h).
#include "prehend/robot/completion.h"

#include "prehend/error.h"
#include "prehend/geometry/knn.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unordered_set>

namespace prehend::robot {

using geometry::Vec3;

namespace {

// Single-linkage pieces of the points (union-find over the pairs closer than `link`): the piece
// index of each point, pieces numbered in order of their first point.
std::vector<int> pieces_of(std::span<const Contact> points, double link) {
  const std::size_t n = points.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (link <= 0 || (points[i].position_m - points[j].position_m).norm() < link)
        parent[root(j)] = root(i);
  std::vector<int> piece(n, -1), id_of_root(n, -1);
  int next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = root(i);
    if (id_of_root[r] < 0) id_of_root[r] = next++;
    piece[i] = id_of_root[r];
  }
  return piece;
}

}  // namespace

Vec3 mirror_axis(const Vec3& view_axis, const Vec3& up) {
  if (up.squaredNorm() == 0) return view_axis;
  const Vec3 u = up.normalized();
  const Vec3 h = view_axis - view_axis.dot(u) * u;
  if (h.norm() < std::sin(10.0 * std::numbers::pi / 180)) return view_axis;
  return h.normalized();
}

MirrorCompletion mirror_complete(std::span<const Contact> graspable, std::span<const Vec3> cloud,
                                 const Vec3& view_axis, const MirrorCompletionOptions& options) {
  PREHEND_CHECK(std::abs(view_axis.norm() - 1) < 1e-6, "the view axis is a unit vector");
  PREHEND_CHECK(options.far_quantile >= 0 && options.far_quantile <= 1, "far_quantile in [0, 1]");
  MirrorCompletion out;
  out.graspable.assign(graspable.begin(), graspable.end());
  out.cloud.assign(cloud.begin(), cloud.end());
  const Vec3 axis = mirror_axis(view_axis, options.up);
  out.axis = axis;
  if (graspable.size() < 3) return out;
  const std::vector<int> piece = pieces_of(graspable, options.link_distance_m);
  const int count = *std::max_element(piece.begin(), piece.end()) + 1;
  std::size_t largest = 0;
  for (int p = 0; p < count; ++p) {
    std::vector<std::size_t> members;
    std::vector<double> depth;
    for (std::size_t i = 0; i < graspable.size(); ++i)
      if (piece[i] == p) members.push_back(i), depth.push_back(graspable[i].position_m.dot(axis));
    if (members.size() < 3) continue;
    std::vector<double> sorted = depth;
    const auto k = static_cast<std::size_t>(std::lround(options.far_quantile * static_cast<double>(sorted.size() - 1)));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
    const double plane = sorted[k];
    if (members.size() > largest) largest = members.size(), out.plane_depth_m = plane;
    ++out.pieces;
    for (std::size_t m = 0; m < members.size(); ++m) {
      const double gap = plane - depth[m];
      if (gap <= 0) continue;
      const Contact& c = graspable[members[m]];
      const Vec3 n = c.normal_out - 2 * c.normal_out.dot(axis) * axis;
      out.graspable.push_back({c.position_m + 2 * gap * axis, n});
      out.cloud.push_back(out.graspable.back().position_m);
      ++out.mirrored;
    }
  }
  return out;
}

namespace {

// The voxel of edge `edge` holding p, as one key (21 bits per axis: +-10 km at 5 mm).
std::uint64_t voxel_key(const Vec3& p, double edge) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::int64_t>(std::floor(p[a] / edge)) + (std::int64_t{1} << 20);
    key = (key << 21) | (static_cast<std::uint64_t>(i) & ((std::uint64_t{1} << 21) - 1));
  }
  return key;
}

}  // namespace

OcclusionShadow occlusion_shadow(std::span<const Vec3> visible, const Vec3& eye_m, std::span<const Contact> graspable,
                                 const SupportPlane& table, const ShadowOptions& o) {
  PREHEND_CHECK(o.voxel_m > 0 && o.depth_m >= 0, "the shadow's voxel > 0 and depth >= 0");
  OcclusionShadow out;
  std::vector<Vec3> grasp_points;
  for (const Contact& c : graspable) grasp_points.push_back(c.position_m);
  const geometry::PointKdTree grasp(std::move(grasp_points));
  std::vector<geometry::Neighbor> nearest;
  auto near_graspable = [&](const Vec3& p) {
    return grasp.size() > 0 && grasp.knn(p, 1, nearest) == 1 &&
           nearest[0].sq_dist < o.graspable_near_m * o.graspable_near_m;
  };
  std::unordered_set<std::uint64_t> taken;
  for (const Vec3& p : visible) {
    const Vec3 ray = p - eye_m;
    if (ray.norm() < 1e-9 || near_graspable(p)) continue;
    const Vec3 dir = ray.normalized();
    ++out.casting;
    for (double t = o.voxel_m; t <= o.depth_m + 1e-12; t += o.voxel_m) {
      const Vec3 q = p + t * dir;
      if (table.active() && table.depth_m(q) > 0) break;
      if (taken.insert(voxel_key(q, o.voxel_m)).second) out.points.push_back(q);
    }
  }
  return out;
}

ScanCompletion complete_scan(std::span<const Contact> graspable, std::span<const Vec3> cloud,
                             const Vec3& eye_m, const Vec3& view_axis, const SupportPlane& table,
                             const ShadowOptions& shadow) {
  ScanCompletion c;
  if (shadow.depth_m > 0) c.shadow = occlusion_shadow(cloud, eye_m, graspable, table, shadow);
  MirrorCompletionOptions mo;
  mo.up = table.up;  // the mirror plane stands perpendicular to the table too
  c.mirror = mirror_complete(graspable, cloud, view_axis, mo);
  c.mirror.cloud.insert(c.mirror.cloud.end(), c.shadow.points.begin(), c.shadow.points.end());
  return c;
}

}  // namespace prehend::robot
