// The virtual depth camera: a bounding volume hierarchy over the mesh's triangles (median
// split on the longest axis), one Moller-Trumbore ray per pixel centre, then the sensor model
// drawn pixel by pixel in raster order (docs/shot.md, "Virtual depth camera").
#include "prehend/features/depth_camera.h"

#include "prehend/error.h"
#include "prehend/geometry/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace prehend::features {

namespace {

using geometry::Vec3;

struct Node {
  geometry::BoundingBox box;
  std::int32_t left = -1, right = -1;  // children, or -1 for a leaf
  std::int32_t begin = 0, end = 0;     // leaf: triangles order[begin, end)
};

class Bvh {
 public:
  explicit Bvh(const geometry::TriangleMesh& mesh) : mesh_(mesh) {
    const std::size_t n = mesh.num_triangles();
    order_.resize(n);
    centroids_.resize(n);
    boxes_.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      order_[t] = static_cast<std::int32_t>(t);
      for (int c = 0; c < 3; ++c) boxes_[t].extend(mesh.vertices[mesh.triangles[t][c]]);
      centroids_[t] = (boxes_[t].min + boxes_[t].max) * 0.5;
    }
    nodes_.reserve(2 * n / kLeaf + 2);
    build(0, static_cast<std::int32_t>(n));
  }

  /// Nearest hit along origin + t dir, t > 0: the triangle, or -1.
  std::int32_t intersect(const Vec3& origin, const Vec3& dir, double& t_hit) const {
    const Vec3 inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
    t_hit = std::numeric_limits<double>::infinity();
    std::int32_t hit = -1;
    std::int32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!slab(node.box, origin, inv, t_hit)) continue;
      if (node.left < 0) {
        for (std::int32_t i = node.begin; i < node.end; ++i) {
          double t;
          if (triangle(order_[i], origin, dir, t) && t < t_hit) {
            t_hit = t;
            hit = order_[i];
          }
        }
      } else {  // median splits: depth <= 32 for any int32 count, so 128 entries suffice
        stack[top++] = node.left;
        stack[top++] = node.right;
      }
    }
    return hit;
  }

 private:
  static constexpr std::int32_t kLeaf = 4;

  std::int32_t build(std::int32_t begin, std::int32_t end) {
    const auto index = static_cast<std::int32_t>(nodes_.size());
    nodes_.emplace_back();
    geometry::BoundingBox box, centres;
    for (std::int32_t i = begin; i < end; ++i) {
      box.extend(boxes_[order_[i]].min);
      box.extend(boxes_[order_[i]].max);
      centres.extend(centroids_[order_[i]]);
    }
    nodes_[index].box = box;
    if (end - begin <= kLeaf) {
      nodes_[index].begin = begin;
      nodes_[index].end = end;
      return index;
    }
    int axis = 0;
    const Vec3 extent = centres.size();
    if (extent.y() > extent[axis]) axis = 1;
    if (extent.z() > extent[axis]) axis = 2;
    const std::int32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
        [&](std::int32_t a, std::int32_t b) { return centroids_[a][axis] < centroids_[b][axis]; });
    const std::int32_t left = build(begin, mid);
    const std::int32_t right = build(mid, end);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  static bool slab(const geometry::BoundingBox& b, const Vec3& o, const Vec3& inv, double t_max) {
    double t0 = 0.0, t1 = t_max;
    for (int d = 0; d < 3; ++d) {
      double near = (b.min[d] - o[d]) * inv[d];
      double far = (b.max[d] - o[d]) * inv[d];
      if (near > far) std::swap(near, far);
      t0 = std::max(t0, near);
      t1 = std::min(t1, far);
      if (t0 > t1) return false;
    }
    return true;
  }

  // Moller & Trumbore 1997, both sides.
  bool triangle(std::int32_t t, const Vec3& o, const Vec3& dir, double& t_out) const {
    const auto& tri = mesh_.triangles[t];
    const Vec3& a = mesh_.vertices[tri[0]];
    const Vec3 e1 = mesh_.vertices[tri[1]] - a;
    const Vec3 e2 = mesh_.vertices[tri[2]] - a;
    const Vec3 p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) return false;
    const double inv_det = 1.0 / det;
    const Vec3 s = o - a;
    const double u = s.dot(p) * inv_det;
    if (u < 0.0 || u > 1.0) return false;
    const Vec3 q = s.cross(e1);
    const double v = dir.dot(q) * inv_det;
    if (v < 0.0 || u + v > 1.0) return false;
    t_out = e2.dot(q) * inv_det;
    return t_out > 0.0;
  }

  const geometry::TriangleMesh& mesh_;
  std::vector<std::int32_t> order_;
  std::vector<Vec3> centroids_;
  std::vector<geometry::BoundingBox> boxes_;
  std::vector<Node> nodes_;
};

void validate(const geometry::TriangleMesh& mesh, const DepthCameraOptions& o) {
  if (mesh.empty()) throw InputError("depth camera", "the mesh has no triangles");
  auto finite = [](const Vec3& v) { return v.allFinite(); };
  if (!finite(o.eye_m) || !finite(o.target_m) || !finite(o.up))
    throw InputError("depth camera", "eye, target and up must be finite");
  const Vec3 forward = o.target_m - o.eye_m;
  if (!(forward.norm() > 0.0)) throw InputError("depth camera", "eye and target coincide");
  if (!(forward.normalized().cross(o.up).norm() > 1e-9))
    throw InputError("depth camera", "up is parallel to the viewing direction");
  if (o.width_px < 1 || o.height_px < 1 || o.width_px > 16384 || o.height_px > 16384)
    throw InputError("depth camera", "image size must be between 1 and 16384 pixels a side");
  if (!(o.horizontal_fov_rad > 0.0 && o.horizontal_fov_rad < std::numbers::pi))
    throw InputError("depth camera", "the field of view must be in (0, pi) radians");
  if (!(o.min_range_m >= 0.0) || !(o.max_range_m > o.min_range_m))
    throw InputError("depth camera", "the range must satisfy 0 <= min < max");
  if (!(o.noise_sigma_a_m >= 0.0) || !(o.noise_sigma_b_per_m2 >= 0.0) ||
      !std::isfinite(o.noise_sigma_a_m) || !std::isfinite(o.noise_sigma_b_per_m2) ||
      !std::isfinite(o.noise_z0_m))
    throw InputError("depth camera", "noise parameters must be finite and >= 0");
  if (!(o.quantisation_step_m >= 0.0) || !std::isfinite(o.quantisation_step_m))
    throw InputError("depth camera", "the quantisation step must be finite and >= 0");
  if (!(o.dropout_probability >= 0.0 && o.dropout_probability < 1.0))
    throw InputError("depth camera", "the dropout probability must be in [0, 1)");
  if (!(o.grazing_limit_rad > 0.0))
    throw InputError("depth camera", "the grazing limit must be > 0");
}

}  // namespace

DepthCameraOptions DepthCameraOptions::kinect_v1() {
  DepthCameraOptions o;
  o.width_px = 640;
  o.height_px = 480;
  o.horizontal_fov_rad = 58.1 * std::numbers::pi / 180.0;
  o.min_range_m = 0.5;
  o.max_range_m = 4.5;
  o.noise_sigma_a_m = 0.0012;
  o.noise_sigma_b_per_m2 = 0.0019;
  o.noise_z0_m = 0.4;
  o.quantisation_step_m = 0.001;
  o.dropout_probability = 0.02;
  o.grazing_limit_rad = 80.0 * std::numbers::pi / 180.0;
  return o;
}

DepthScan depth_scan(const geometry::TriangleMesh& mesh, const DepthCameraOptions& options,
                     geometry::Random& rng) {
  validate(mesh, options);
  const Bvh bvh(mesh);
  const Vec3 forward = (options.target_m - options.eye_m).normalized();
  const Vec3 right = forward.cross(options.up).normalized();
  const Vec3 up = right.cross(forward);
  const int w = options.width_px, h = options.height_px;
  // Square pixels: focal length in pixels from the horizontal field of view.
  const double focal_px = 0.5 * w / std::tan(0.5 * options.horizontal_fov_rad);
  const std::size_t rays = static_cast<std::size_t>(w) * h;

  std::vector<std::int32_t> face(rays, -1);
  std::vector<double> t_hit(rays, 0.0);
  geometry::parallel_for(
      rays, options.threads, 256, [&](std::size_t begin, std::size_t end, unsigned) {
        for (std::size_t pixel = begin; pixel < end; ++pixel) {
          const double col = static_cast<double>(pixel % w) + 0.5 - 0.5 * w;
          const double row = static_cast<double>(pixel / w) + 0.5 - 0.5 * h;
          const Vec3 dir = (forward * focal_px + right * col - up * row).normalized();
          face[pixel] = bvh.intersect(options.eye_m, dir, t_hit[pixel]);
        }
      });

  DepthScan scan;
  scan.rays = rays;
  const double cos_limit = std::cos(std::min(options.grazing_limit_rad, std::numbers::pi / 2));
  for (std::size_t pixel = 0; pixel < rays; ++pixel) {
    if (face[pixel] < 0) continue;
    ++scan.hits;
    const double col = static_cast<double>(pixel % w) + 0.5 - 0.5 * w;
    const double row = static_cast<double>(pixel / w) + 0.5 - 0.5 * h;
    const Vec3 dir = (forward * focal_px + right * col - up * row).normalized();
    const double along = dir.dot(forward);  // depth per unit of ray length
    double depth = t_hit[pixel] * along;
    if (depth < options.min_range_m || depth > options.max_range_m) continue;
    Vec3 normal = geometry::triangle_normal(mesh, static_cast<std::size_t>(face[pixel]));
    if (normal.dot(dir) > 0) normal = -normal;   // towards the camera
    if (-normal.dot(dir) < cos_limit) continue;  // grazing view: no return
    // Draws in a fixed order for every hit pixel, so that a seed gives one scan.
    const double noise = rng.normal();
    const double keep = rng.uniform();
    if (keep < options.dropout_probability) continue;
    const double dz = depth - options.noise_z0_m;
    depth += (options.noise_sigma_a_m + options.noise_sigma_b_per_m2 * dz * dz) * noise;
    if (options.quantisation_step_m > 0)
      depth = std::round(depth / options.quantisation_step_m) * options.quantisation_step_m;
    if (!(depth > 0.0)) continue;
    scan.cloud.points.push_back(options.eye_m + dir * (depth / along));
    scan.cloud.normals.push_back(normal);
    scan.face_ids.push_back(face[pixel]);
    scan.pixels.push_back(static_cast<std::int32_t>(pixel));
  }
  return scan;
}

}  // namespace prehend::features
