#include "prehend/geometry/frame.h"

#include "prehend/error.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace prehend::geometry {

namespace {

std::string trimmed_lower(const std::string& text) {
  std::size_t b = 0, e = text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
  std::string out = text.substr(b, e - b);
  for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

bool parse_double(std::string_view s, double& value) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(value);
}

}  // namespace

Vec3 parse_axis(const std::string& text, const std::string& option) {
  const std::string s = trimmed_lower(text);
  const std::string expected =
      "expected x, y, z with an optional sign (\"-z\") or three numbers "
      "\"a,b,c\", got \"" +
      text + "\"";
  if (s.find(',') == std::string::npos) {
    double sign = 1.0;
    std::string_view name = s;
    if (!name.empty() && (name.front() == '+' || name.front() == '-')) {
      sign = name.front() == '-' ? -1.0 : 1.0;
      name.remove_prefix(1);
    }
    if (name == "x") return sign * Vec3::UnitX();
    if (name == "y") return sign * Vec3::UnitY();
    if (name == "z") return sign * Vec3::UnitZ();
    throw InputError(option, expected);
  }
  Vec3 v;
  std::string_view rest = s;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = rest.find(',');
    if ((i < 2) != (comma != std::string_view::npos)) throw InputError(option, expected);
    if (!parse_double(rest.substr(0, comma), v[i])) throw InputError(option, expected);
    rest = i < 2 ? rest.substr(comma + 1) : std::string_view();
  }
  if (v.squaredNorm() == 0.0) throw InputError(option, "the axis \"" + text + "\" is zero");
  return v;
}

Frame make_frame(const Vec3& up, const Vec3& front) {
  const double up_norm = up.norm();
  const double front_norm = front.norm();
  if (!(up_norm > 0.0) || !std::isfinite(up_norm)) throw InputError("up", "the up axis is zero");
  if (!(front_norm > 0.0) || !std::isfinite(front_norm))
    throw InputError("front", "the front axis is zero");
  Frame frame{up / up_norm, front / front_norm};
  const double cosine = frame.up.dot(frame.front);
  if (std::abs(cosine) > 1e-6)
    throw InputError("front", "the up and front axes are not orthogonal (cosine " +
                                  std::to_string(cosine) + ")");
  return frame;
}

CanonicalTransform canonical_transform(const Frame& frame, const BoundingBox& input_box,
                                       const CanonicalOptions& options) {
  // Rows of R are the input directions that become canonical x, y, z: R up = +y, R front = +z and
  // x = y cross z keeps it right-handed (det R = 1). Front is re-orthogonalised against up so the
  // 1e-6 slack that make_frame allows does not leave R slightly non-orthogonal.
  const Vec3 up = frame.up.normalized();
  const Vec3 front = (frame.front - frame.front.dot(up) * up).normalized();
  Eigen::Matrix3d R;
  R.row(0) = up.cross(front).transpose();
  R.row(1) = up.transpose();
  R.row(2) = front.transpose();

  CanonicalTransform out;
  double scale = 1.0;
  Vec3 center_input = Vec3::Zero();
  if ((options.fit_to_box || options.center) && !input_box.empty()) {
    center_input = 0.5 * (input_box.min + input_box.max);
    // The rotated box's size: |R| applied to the half extents (exact for axis-aligned frames,
    // conservative for oblique ones).
    const Vec3 canonical_size = R.cwiseAbs() * input_box.size();
    const double largest = canonical_size.maxCoeff();
    if (options.fit_to_box) {
      if (!(largest > 0.0) || !std::isfinite(largest))
        throw InputError("fit_to_box", "the model has zero size and cannot be scaled to a box");
      if (!(options.box_side_m > 0.0))
        throw InputError("box_side_m", "the box side must be positive");
      scale = options.box_side_m / largest;
    }
  } else if (options.fit_to_box) {
    throw InputError("fit_to_box", "the model is empty and cannot be scaled to a box");
  }
  out.scale = scale;
  out.T_canonical_input.linear() = scale * R;
  // p_c = s R (p - c) when centering, else s R p.
  out.T_canonical_input.translation() =
      options.center ? Vec3(-(scale * R * center_input)) : Vec3::Zero();
  return out;
}

TriangleMesh transformed(const TriangleMesh& mesh, const CanonicalTransform& transform) {
  TriangleMesh out;
  out.triangles = mesh.triangles;
  out.vertices.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) out.vertices.push_back(transform.point_to_canonical(p));
  return out;
}

PointCloud transformed(const PointCloud& cloud, const CanonicalTransform& transform) {
  PointCloud out;
  out.points.reserve(cloud.points.size());
  for (const Vec3& p : cloud.points) out.points.push_back(transform.point_to_canonical(p));
  out.normals.reserve(cloud.normals.size());
  for (const Vec3& n : cloud.normals) out.normals.push_back(transform.normal_to_canonical(n));
  return out;
}

}  // namespace prehend::geometry
