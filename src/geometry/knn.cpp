#include "prehend/geometry/knn.h"

#include <nanoflann.hpp>

#include <cmath>
#include <limits>

namespace prehend::geometry {

namespace {

// nanoflann's dataset adaptor over our own points.
struct PointsAdaptor {
  const std::vector<Vec3>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                        PointsAdaptor, 3, std::uint32_t>;

// A radius result set that keeps distances <= radius (nanoflann's own keeps < radius). The
// tree adds a point only when its distance is below worstDist(), so that returns the next
// double above the squared radius.
class InclusiveRadiusResult {
 public:
  InclusiveRadiusResult(double sq_radius, std::vector<Neighbor>& out)
      : sq_radius_(sq_radius),
        worst_(std::nextafter(sq_radius, std::numeric_limits<double>::infinity())),
        out_(out) {}
  void init() { out_.clear(); }
  std::size_t size() const { return out_.size(); }
  bool full() const { return true; }
  bool addPoint(double sq_dist, std::uint32_t index) {
    if (sq_dist <= sq_radius_) out_.push_back({index, sq_dist});
    return true;
  }
  double worstDist() const { return worst_; }

 private:
  double sq_radius_;
  double worst_;
  std::vector<Neighbor>& out_;
};

}  // namespace

struct PointKdTree::Impl {
  explicit Impl(std::vector<Vec3> p)
      : points(std::move(p)), adaptor{&points}, tree(3, adaptor, {10}) {}
  std::vector<Vec3> points;
  PointsAdaptor adaptor;
  Tree tree;
};

PointKdTree::PointKdTree(std::vector<Vec3> points)
    : impl_(std::make_unique<Impl>(std::move(points))) {}
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;

std::vector<Neighbor> PointKdTree::knn(const Vec3& query, std::size_t k) const {
  std::vector<Neighbor> result;
  k = std::min(k, impl_->points.size());
  if (k == 0) return result;
  std::vector<std::uint32_t> indices(k);
  std::vector<double> sq_dists(k);
  const std::size_t found = impl_->tree.knnSearch(query.data(), k, indices.data(), sq_dists.data());
  result.reserve(found);
  for (std::size_t i = 0; i < found; ++i) result.push_back({indices[i], sq_dists[i]});
  return result;
}

std::vector<Neighbor> PointKdTree::radius(const Vec3& query, double radius_m) const {
  std::vector<Neighbor> result;
  if (impl_->points.empty() || !(radius_m >= 0.0)) return result;
  InclusiveRadiusResult set(radius_m * radius_m, result);
  impl_->tree.findNeighbors(set, query.data(), nanoflann::SearchParams(32, 0.0f, false));
  std::sort(result.begin(), result.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.sq_dist < b.sq_dist || (a.sq_dist == b.sq_dist && a.index < b.index);
  });
  return result;
}

std::size_t PointKdTree::size() const {
  return impl_->points.size();
}
const std::vector<Vec3>& PointKdTree::points() const {
  return impl_->points;
}

}  // namespace prehend::geometry
