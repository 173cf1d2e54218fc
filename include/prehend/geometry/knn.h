// A k-d tree over 3-D points (nanoflann behind our own type). Distances are Euclidean; every
// function says whether it returns squared distances.
#pragma once

#include "prehend/geometry/mesh.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace prehend::geometry {

struct Neighbor {
  std::uint32_t index;  // into the points the tree was built on
  double sq_dist;       // squared distance, m^2
};

class PointKdTree {
 public:
  /// Builds over `points`; the tree keeps its own copy. A moved-from tree may only be destroyed
  /// or assigned to.
  explicit PointKdTree(std::vector<Vec3> points);
  ~PointKdTree();
  PointKdTree(PointKdTree&&) noexcept;
  PointKdTree& operator=(PointKdTree&&) noexcept;

  /// The k nearest points to `query`, nearest first (fewer if the tree holds fewer).
  std::vector<Neighbor> knn(const Vec3& query, std::size_t k) const;
  /// All points within `radius_m` of `query` (distance <= radius), nearest first.
  std::vector<Neighbor> radius(const Vec3& query, double radius_m) const;
  std::size_t size() const;
  const std::vector<Vec3>& points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prehend::geometry
