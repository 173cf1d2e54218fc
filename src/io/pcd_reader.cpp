// PCD (the Point Cloud Library's format), ascii and binary. Assimp does not read PCD.
// Points whose x, y or z is NaN are dropped with a warning: PCL writes them for the invalid
// pixels of an organised (depth camera) cloud and marks such clouds "is_dense false".
#include "readers.h"
#include "text.h"

#include "prehend/error.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>

namespace prehend::io::detail {
namespace {

using geometry::Vec3;

struct Field {
  std::string name;
  std::size_t size = 4;    // bytes per value
  char type = 'F';         // F float, I signed, U unsigned
  std::size_t count = 1;   // values per point
  std::size_t offset = 0;  // byte offset in a binary point, value offset in an ascii line
};

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw InputError(path, problem);
}

double binary_value(const char* p, const Field& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'I':
      switch (f.size) {
        case 1: {
          std::int8_t v;
          std::memcpy(&v, p, 1);
          return v;
        }
        case 2: {
          std::int16_t v;
          std::memcpy(&v, p, 2);
          return v;
        }
        case 4: {
          std::int32_t v;
          std::memcpy(&v, p, 4);
          return v;
        }
        default: {
          std::int64_t v;
          std::memcpy(&v, p, 8);
          return static_cast<double>(v);
        }
      }
    default:
      switch (f.size) {
        case 1: {
          std::uint8_t v;
          std::memcpy(&v, p, 1);
          return v;
        }
        case 2: {
          std::uint16_t v;
          std::memcpy(&v, p, 2);
          return v;
        }
        case 4: {
          std::uint32_t v;
          std::memcpy(&v, p, 4);
          return v;
        }
        default: {
          std::uint64_t v;
          std::memcpy(&v, p, 8);
          return static_cast<double>(v);
        }
      }
  }
}

}  // namespace

RawModel read_pcd(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.empty()) fail(path, "empty file");
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> t;
  std::vector<Field> fields;
  bool have_size = false, have_type = false;
  std::optional<std::uint64_t> width, height, points;
  std::string data;
  auto header_error = [&](const std::string& problem) {
    return InputError(path,
                      "PCD header line " + std::to_string(lines.line_number()) + ": " + problem);
  };
  while (data.empty()) {
    if (!lines.next(line)) fail(path, "PCD header has no 'DATA' line");
    split_ws(line, t);
    if (t.empty() || t[0].front() == '#') continue;
    const std::string_view key = t[0];
    const std::size_t n = t.size() - 1;
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      if (n == 0) throw header_error("FIELDS names no field");
      fields.assign(n, Field{});
      for (std::size_t i = 0; i < n; ++i) fields[i].name = std::string(t[i + 1]);
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (fields.empty()) throw header_error(std::string(key) + " before FIELDS");
      if (n != fields.size())
        throw header_error(std::string(key) + " has " + std::to_string(n) + " entries for " +
                           std::to_string(fields.size()) + " fields");
      for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t v = 0;
        if (key == "TYPE") {
          if (t[i + 1].size() != 1 ||
              std::string_view("FIU").find(t[i + 1][0]) == std::string_view::npos)
            throw header_error("TYPE must be F, I or U, found " + quoted(t[i + 1]));
          fields[i].type = t[i + 1][0];
        } else if (!parse_uint(t[i + 1], v) || v == 0 || (key == "COUNT" && v > 100000)) {
          throw header_error("bad " + std::string(key) + " " + quoted(t[i + 1]));
        } else if (key == "SIZE") {
          if (v != 1 && v != 2 && v != 4 && v != 8) throw header_error("SIZE must be 1, 2, 4 or 8");
          fields[i].size = v;
        } else {
          fields[i].count = v;
        }
      }
      have_size |= key == "SIZE";
      have_type |= key == "TYPE";
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::uint64_t v = 0;
      if (n != 1 || !parse_uint(t[1], v))
        throw header_error("expected '" + std::string(key) + " N'");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
    } else if (key == "DATA") {
      if (n != 1) throw header_error("expected 'DATA ascii|binary'");
      data = std::string(t[1]);
    } else {
      throw header_error("unknown keyword " + quoted(key));
    }
  }
  if (data == "binary_compressed")
    fail(path, "binary_compressed PCD is not supported (save it as ascii or binary)");
  if (data != "ascii" && data != "binary")
    fail(path, "unknown PCD DATA kind " + quoted(data) + " (expected ascii or binary)");
  if (fields.empty()) fail(path, "PCD header has no FIELDS line");
  if (data == "binary" && (!have_size || !have_type))
    fail(path, "binary PCD header needs SIZE and TYPE lines");
  if (!width) fail(path, "PCD header has no WIDTH line");
  const std::uint64_t h = height.value_or(1);
  if (*width != 0 && h > UINT64_MAX / *width) fail(path, "PCD WIDTH x HEIGHT is too large");
  if (points && *points != *width * h)
    fail(path, "PCD POINTS " + std::to_string(*points) + " disagrees with WIDTH x HEIGHT = " +
                   std::to_string(*width) + " x " + std::to_string(h));
  const std::uint64_t num_points = points.value_or(*width * h);

  std::size_t point_bytes = 0, point_values = 0;
  std::optional<std::size_t> ix, iy, iz, inx, iny, inz;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      fail(path, "PCD field '" + f.name.substr(0, 24) + "' has TYPE F with SIZE " +
                     std::to_string(f.size));
    f.offset = data == "binary" ? point_bytes : point_values;
    point_bytes += f.size * f.count;
    point_values += f.count;
    auto pick = [&](std::optional<std::size_t>& slot) {
      if (f.count != 1) fail(path, "PCD field '" + f.name + "' must have COUNT 1");
      slot = i;
    };
    if (f.name == "x")
      pick(ix);
    else if (f.name == "y")
      pick(iy);
    else if (f.name == "z")
      pick(iz);
    else if (f.name == "normal_x")
      pick(inx);
    else if (f.name == "normal_y")
      pick(iny);
    else if (f.name == "normal_z")
      pick(inz);
  }
  if (!ix || !iy || !iz) fail(path, "PCD FIELDS lack x, y or z");
  const bool has_normals = inx && iny && inz;

  RawModel raw;
  raw.kind = ModelKind::PointCloud;
  raw.format = "pcd";
  std::vector<Vec3>& out_points = raw.cloud.points;
  std::vector<Vec3>& out_normals = raw.cloud.normals;
  std::size_t dropped = 0;
  auto add = [&](const Vec3& p, const Vec3& n) {
    if (!p.allFinite()) {
      ++dropped;
      return;
    }
    out_points.push_back(p);
    if (has_normals) out_normals.push_back(n);
  };

  const std::string_view body = std::string_view(bytes).substr(lines.offset());
  if (data == "binary") {
    if (point_bytes == 0 || body.size() / point_bytes < num_points ||
        body.size() % point_bytes != 0 || body.size() / point_bytes != num_points)
      fail(path, "PCD header says " + std::to_string(num_points) + " points of " +
                     std::to_string(point_bytes) + " bytes, but the binary data has " +
                     std::to_string(body.size()) + " bytes");
    out_points.reserve(num_points);
    for (std::uint64_t i = 0; i < num_points; ++i) {
      const char* p = body.data() + i * point_bytes;
      auto v = [&](std::size_t f) { return binary_value(p + fields[f].offset, fields[f]); };
      add(Vec3(v(*ix), v(*iy), v(*iz)),
          has_normals ? Vec3(v(*inx), v(*iny), v(*inz)) : Vec3::Zero());
    }
  } else {
    if (num_points > body.size() / 2 + 1)
      fail(path, "PCD header says " + std::to_string(num_points) +
                     " points but the file is too short for them");
    out_points.reserve(num_points);
    std::uint64_t read = 0;
    std::vector<double> values(point_values);
    const std::size_t header_lines = lines.line_number();
    LineReader rows(body);
    while (rows.next(line)) {
      split_ws(line, t);
      if (t.empty()) continue;
      const std::size_t line_no = header_lines + rows.line_number();
      if (read == num_points)
        fail(path, "PCD header says " + std::to_string(num_points) +
                       " points but the data has more (line " + std::to_string(line_no) + ")");
      if (t.size() != point_values)
        fail(path, "line " + std::to_string(line_no) + ": " + std::to_string(t.size()) +
                       " values, the PCD FIELDS call for " + std::to_string(point_values));
      for (std::size_t k = 0; k < t.size(); ++k)
        if (!parse_double(t[k], values[k]))
          fail(path, "line " + std::to_string(line_no) + ": not a number: " + quoted(t[k]));
      auto v = [&](std::size_t f) { return values[fields[f].offset]; };
      add(Vec3(v(*ix), v(*iy), v(*iz)),
          has_normals ? Vec3(v(*inx), v(*iny), v(*inz)) : Vec3::Zero());
      ++read;
    }
    if (read != num_points)
      fail(path, "PCD header says " + std::to_string(num_points) + " points but the data has " +
                     std::to_string(read));
  }
  if (dropped > 0)
    raw.warnings.push_back(
        std::to_string(dropped) + " of " + std::to_string(num_points) +
        " points have a NaN or infinite coordinate (invalid pixels) and were dropped.");
  return raw;
}

}  // namespace prehend::io::detail
