#include "prehend/data/model_file.h"

#include "prehend/data/sha256.h"
#include "prehend/geometry/mass_properties.h"

#include <filesystem>
#include <numeric>

namespace prehend::data {

ModelFile read_model_file(const std::string& path, const ModelFileOptions& options) {
  ModelFile out;
  out.record.content_sha256 = sha256_file(path);
  out.model = io::read_model(path, options.read);
  const io::Model& model = out.model;
  const std::vector<geometry::Vec3>& points =
      model.kind == io::ModelKind::Mesh ? model.mesh.vertices : model.cloud.points;
  const geometry::CanonicalTransform to_canonical =
      geometry::canonical_transform(options.frame, geometry::bounding_box(points));

  ModelRecord& record = out.record;
  record.name = options.name.empty() ? std::filesystem::path(path).stem().string() : options.name;
  record.file = std::filesystem::path(path).filename().string();
  record.unit = model.unit;
  record.family = options.family;
  record.synthetic = options.synthetic;
  record.added_at = options.added_at;
  // The stored transform takes file coordinates (in the file's unit) to canonical metres.
  const Eigen::Affine3d T = to_canonical.T_canonical_input * Eigen::Scaling(model.metres_per_unit);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      record.T_canonical_input[static_cast<std::size_t>(4 * r + c)] = T.matrix()(r, c);
  if (model.kind == io::ModelKind::Mesh) {
    out.canonical_mesh = geometry::transformed(model.mesh, to_canonical);
    const bool closed = model.repair && model.repair->closed;
    record.centroid_m = geometry::mass_properties(out.canonical_mesh, closed).centroid_m;
    record.size_m = geometry::bounding_box(out.canonical_mesh.vertices).diagonal();
    if (!closed)
      out.warnings.push_back(
          "the mesh is not closed; its surface centroid stands in for the centre of mass");
  } else {
    out.canonical_cloud = geometry::transformed(model.cloud, to_canonical);
    const auto& pts = out.canonical_cloud.points;
    record.centroid_m =
        std::accumulate(pts.begin(), pts.end(), geometry::Vec3(geometry::Vec3::Zero())) /
        static_cast<double>(pts.size());
    record.size_m = geometry::bounding_box(pts).diagonal();
  }
  return out;
}

geometry::TriangleMesh canonical_mesh(const io::Model& model, const ModelRecord& record) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      M(r, c) = record.T_canonical_input[static_cast<std::size_t>(4 * r + c)];
  const Eigen::Affine3d T(M);
  const double unit_per_metre = 1.0 / model.metres_per_unit;
  geometry::TriangleMesh out;
  out.triangles = model.mesh.triangles;
  out.vertices.reserve(model.mesh.vertices.size());
  for (const geometry::Vec3& v : model.mesh.vertices)
    out.vertices.push_back(T * (v * unit_per_metre));
  // A reflection in the stored transform would turn the triangles inside out: keep them outward.
  if (T.linear().determinant() < 0.0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

AddModelFileResult add_model_file(GraspDatabase& db, const std::string& path,
                                  const ModelFileOptions& options) {
  AddModelFileResult result;
  if (const auto known = db.find_model_by_hash(sha256_file(path))) {
    result.id = known->id;
    result.name = known->name;
    return result;
  }
  ModelFile file = read_model_file(path, options);
  result.id = db.add_model(file.record);
  result.added = true;
  result.name = file.record.name;
  result.warnings = std::move(file.warnings);
  return result;
}

}  // namespace prehend::data
