// A virtual depth camera: ray casting a triangle mesh from a viewpoint, with Kinect-like sensor
// noise, to produce the partial point cloud a real sensor would see (seed 001's partial-cloud
// experiment). docs/shot.md ("Virtual depth camera") gives the noise model and its sources.
#pragma once

#include "prehend/geometry/mesh.h"
#include "prehend/geometry/random.h"

#include <cstddef>

namespace prehend::features {

/// A pinhole camera at `eye_m` looking at `target_m`; `up` fixes the image's vertical.
struct DepthCameraOptions {
  geometry::Vec3 eye_m = geometry::Vec3(0, 0, 1);     // camera centre, metres, mesh frame
  geometry::Vec3 target_m = geometry::Vec3(0, 0, 0);  // point on the optical axis
  geometry::Vec3 up = geometry::Vec3(0, 1, 0);        // roughly the image's up direction
  int width_px = 320;                                 // image columns
  int height_px = 240;                                // image rows
  double horizontal_fov_rad = 1.0143;                 // 58.1 deg, Kinect v1's horizontal field
  double min_range_m = 0.0;                           // depths below this give no return
  double max_range_m = 1e9;                           // depths above this give no return
  // Kinect-like noise. Depth z (distance along the optical axis) gets Gaussian noise of standard
  // deviation noise_sigma_a_m + noise_sigma_b_per_m2 * (z - noise_z0_m)^2 (the axial model of
  // Nguyen, Izadi & Lovell 2012), is then rounded to a multiple of quantisation_step_m (Kinect
  // reports millimetres); a return is dropped with probability dropout_probability, and always
  // when the surface is seen at more than grazing_limit_rad from its normal. All zero gives the
  // exact ray-mesh hits.
  double noise_sigma_a_m = 0.0;       // sigma at z = noise_z0_m, metres
  double noise_sigma_b_per_m2 = 0.0;  // quadratic growth of sigma, metres per square metre
  double noise_z0_m = 0.0;            // depth of least noise, metres
  double quantisation_step_m = 0.0;   // depth rounding step, metres (0: none)
  double dropout_probability = 0.0;   // random missing returns, in [0, 1)
  double grazing_limit_rad = 1.5707963267948966;  // views steeper than this return nothing
  unsigned threads = 0;  // ray casting threads, 0: all cores (the noise is drawn
                         // in pixel order afterwards, so the result does not depend on it)
  /// Kinect v1-like settings: 640 x 480, 58.1 deg horizontal field, 0.5-4.5 m, sigma 1.2 mm +
  /// 1.9 mm/m^2 (z - 0.4 m)^2, 1 mm steps, 2 % dropout, nothing beyond 80 deg from the normal.
  static DepthCameraOptions kinect_v1();
};

struct DepthScan {
  geometry::PointCloud cloud;          // #P seen points (mesh frame, metres) with the unit normals
                                       // of the hit faces, turned towards the camera
  std::vector<std::int32_t> face_ids;  // #P triangle each point's ray hit
  std::vector<std::int32_t> pixels;    // #P row * width_px + column of each point
  std::size_t rays = 0;                // width_px x height_px rays cast
  std::size_t hits = 0;                // rays that hit the mesh (before range, grazing, dropout)
};

/// Casts one ray per pixel centre through `mesh` (a BVH over the triangles, Moller-Trumbore
/// hits, nearest hit wins) and returns the noisy partial cloud. The noise moves a point along
/// its ray so that its depth (distance along the optical axis) changes as described above.
/// Normals come from the hit faces (exact, not re-estimated from the noisy points).
/// Throws InputError for an empty mesh or bad options (eye == target, fov outside (0, pi),
/// sizes < 1, negative noise, dropout outside [0, 1)).
DepthScan depth_scan(const geometry::TriangleMesh& mesh, const DepthCameraOptions& options,
                     geometry::Random& rng);

}  // namespace prehend::features
