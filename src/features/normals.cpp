#include "prehend/features/normals.h"

#include "prehend/error.h"
#include "prehend/geometry/knn.h"
#include "prehend/geometry/parallel.h"

#include <Eigen/Eigenvalues>

#include <numeric>

namespace prehend::features {

std::vector<geometry::Vec3> estimate_normals(const std::vector<geometry::Vec3>& points,
                                             const NormalOptions& options) {
  using geometry::Vec3;
  if (points.size() < 3) throw InputError("normals", "need at least 3 points to estimate normals");
  if (options.neighbours < 3) throw InputError("normals", "need at least 3 neighbours per normal");
  const Vec3 centroid = std::accumulate(points.begin(), points.end(), Vec3(Vec3::Zero())) /
                        static_cast<double>(points.size());
  const geometry::PointKdTree tree(points);
  std::vector<Vec3> normals(points.size());
  geometry::parallel_for(
      points.size(), options.threads, 256, [&](std::size_t begin, std::size_t end, unsigned) {
        for (std::size_t i = begin; i < end; ++i) {
          const auto nb = tree.knn(points[i], static_cast<std::size_t>(options.neighbours));
          Vec3 mean = Vec3::Zero();
          for (const auto& n : nb) mean += points[n.index];
          mean /= static_cast<double>(nb.size());
          Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
          for (const auto& n : nb) {
            const Vec3 d = points[n.index] - mean;
            cov.noalias() += d * d.transpose();
          }
          const Vec3 away = points[i] - centroid;
          Vec3 normal;
          if (cov.trace() > 0.0) {
            const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
            normal = solver.eigenvectors().col(0).normalized();
          } else {
            normal = away.norm() > 0 ? Vec3(away.normalized()) : Vec3(0, 0, 1);
          }
          if (normal.dot(away) < 0) normal = -normal;
          normals[i] = normal;
        }
      });
  return normals;
}

}  // namespace prehend::features
