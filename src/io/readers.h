// Internal to io: the format readers behind read_model(). Each returns coordinates as the file
// gives them plus the factor to metres it knows of; read_model() applies units, checks finite
// coordinates and repairs meshes in one place.
#pragma once

#include "prehend/io/model.h"
#include "prehend/io/read_model.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace prehend::io::detail {

struct RawModel {
  ModelKind kind = ModelKind::Mesh;
  std::string format;           // as in Model::format
  geometry::TriangleMesh mesh;  // kind == Mesh: triangle soup or indexed, not yet repaired
  geometry::PointCloud cloud;   // kind == PointCloud
  // When the file declares its unit (STEP, IGES): the unit's name and the factor from the
  // coordinates returned here to metres (OCCT returns millimetres whatever the file's unit).
  std::optional<std::string> file_unit;
  std::optional<double> metres_per_coordinate;
  std::size_t solids = 0;
  std::vector<std::string> warnings;
};

/// The format by extension and, where the extension is missing or lies, by the first bytes.
/// Returns one of Model::format's names; throws InputError when none fits.
std::string detect_format(const std::string& path);

RawModel read_stl(const std::string& path);
/// True when a file of `file_size` bytes whose header counts `facets` is a binary STL
/// (exactly 84 + 50 x facets bytes), whatever its header text says.
bool is_binary_stl_size(std::uint64_t file_size, std::uint32_t facets);
RawModel read_with_assimp(const std::string& path, const std::string& format);  // obj, gltf
RawModel read_off(const std::string& path);
RawModel read_ply(const std::string& path);  // faces -> mesh; vertices only -> point cloud
RawModel read_pcd(const std::string& path);
RawModel read_xyz(const std::string& path);
RawModel read_cad(const std::string& path, const std::string& format,
                  const ReadOptions& options);  // step, iges, brep

}  // namespace prehend::io::detail
