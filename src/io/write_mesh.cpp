#include "prehend/io/write_mesh.h"

#include "prehend/error.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>

namespace prehend::io {
namespace {

std::ofstream open_for_writing(const std::string& path, std::ios::openmode mode) {
  std::ofstream out(path, mode);
  if (!out) throw InputError(path, "cannot open for writing");
  return out;
}

void put_float3(std::ofstream& out, const geometry::Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    const float f = static_cast<float>(v[i]);
    char bytes[4];
    std::memcpy(bytes, &f, 4);  // STL is little-endian, as is every platform we build for
    out.write(bytes, 4);
  }
}

}  // namespace

void write_stl_binary(const geometry::TriangleMesh& mesh, const std::string& path) {
  std::ofstream out = open_for_writing(path, std::ios::binary);
  char header[80] = {};
  std::strncpy(header, "binary STL written by prehend", sizeof header - 1);
  out.write(header, sizeof header);
  const std::uint32_t count = static_cast<std::uint32_t>(mesh.num_triangles());
  char count_bytes[4];
  std::memcpy(count_bytes, &count, 4);
  out.write(count_bytes, 4);
  const char attribute[2] = {0, 0};
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    put_float3(out, geometry::triangle_normal(mesh, t));
    for (int k = 0; k < 3; ++k) put_float3(out, mesh.vertices[mesh.triangles[t][k]]);
    out.write(attribute, 2);
  }
  if (!out) throw InputError(path, "write failed");
}

void write_stl_ascii(const geometry::TriangleMesh& mesh, const std::string& path,
                     const std::string& name) {
  std::ofstream out = open_for_writing(path, std::ios::out);
  out << std::setprecision(9);
  out << "solid " << name << "\n";
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const geometry::Vec3 n = geometry::triangle_normal(mesh, t);
    out << "  facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const geometry::Vec3& p = mesh.vertices[mesh.triangles[t][k]];
      out << "      vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << name << "\n";
  if (!out) throw InputError(path, "write failed");
}

void write_ply_points(const geometry::PointCloud& cloud, const std::vector<std::uint8_t>& rgb,
                      const std::string& path) {
  PREHEND_CHECK(rgb.size() == 3 * cloud.size(), "one RGB triple per point");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "cannot open for writing");
  const bool normals = cloud.has_normals();
  out << "ply\nformat ascii 1.0\ncomment written by prehend\nelement vertex " << cloud.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out << "property float nx\nproperty float ny\nproperty float nz\n";
  out << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  out << std::setprecision(9);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    out << p.x() << ' ' << p.y() << ' ' << p.z();
    if (normals) out << ' ' << cloud.normals[i].x() << ' ' << cloud.normals[i].y() << ' ' << cloud.normals[i].z();
    out << ' ' << int(rgb[3 * i]) << ' ' << int(rgb[3 * i + 1]) << ' ' << int(rgb[3 * i + 2]) << '\n';
  }
  if (!out) throw InputError(path, "write failed");
}

}  // namespace prehend::io
