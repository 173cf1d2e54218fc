#include "request_checks.h"

#include "prehend/utf8.h"

#include <algorithm>
#include <cmath>

namespace prehend::serve {

using json = nlohmann::json;

[[noreturn]] void fail(int status, std::string message) {
  throw HttpError{status, std::move(message)};
}


// ---- reading the JSON a client sends ----

json parse_body(const std::string& text) {
  if (text.empty()) fail(400, "the request has no body (expected a JSON object)");
  json body = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (body.is_discarded()) fail(400, "the body is not well-formed JSON");
  if (!body.is_object()) fail(400, "the body must be a JSON object");
  return body;
}

const json& field(const json& obj, const char* name) {
  const auto it = obj.find(name);
  if (it == obj.end() || it->is_null()) fail(400, std::string("missing field '") + name + "'");
  return *it;
}

std::string string_field(const json& obj, const char* name, std::size_t max_len) {
  const json& v = field(obj, name);
  if (!v.is_string()) fail(400, std::string("'") + name + "' must be a string");
  const std::string s = v.get<std::string>();
  if (s.empty() || s.size() > max_len)
    fail(400, std::string("'") + name + "' must be 1-" + std::to_string(max_len) + " characters");
  for (const char c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      fail(400, std::string("'") + name + "' holds a control character");
  return s;
}

std::int64_t id_field(const json& obj, const char* name) {
  const json& v = field(obj, name);
  if (!v.is_number_integer() || v.get<std::int64_t>() <= 0)
    fail(400, std::string("'") + name + "' must be a positive integer");
  return v.get<std::int64_t>();
}

double finite_number(const json& v, const std::string& what) {
  if (!v.is_number()) fail(400, what + " must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(400, what + " must be finite");
  return x;
}

// A palm as {"position": [x, y, z]} (or the bare array), canonical frame, metres.
geometry::Vec3 point_field(const json& obj, const char* name) {
  const json* v = &field(obj, name);
  if (v->is_object()) v = &field(*v, "position");
  if (!v->is_array() || v->size() != 3)
    fail(400, std::string("'") + name + "' must be {\"position\": [x, y, z]}");
  geometry::Vec3 p;
  for (int k = 0; k < 3; ++k) p[k] = finite_number((*v)[static_cast<std::size_t>(k)], name);
  return p;
}

int label_field(const json& obj, const char* name) {
  const json& v = field(obj, name);
  if (!v.is_number_integer() || (v.get<std::int64_t>() != 0 && v.get<std::int64_t>() != 1))
    fail(422, std::string("'") + name + "' must be 0 (bad) or 1 (good)");
  return static_cast<int>(v.get<std::int64_t>());
}

// True when a (decoded) URL path could leave the folder it is resolved in: "..", ".", empty
// segments ("//x" is absolute on some resolvers), backslashes, NUL or other control bytes.
bool unsafe_path(const std::string& path) {
  if (path.empty() || path[0] != '/') return true;
  for (const char c : path)
    if (c == '\\' || static_cast<unsigned char>(c) < 0x20) return true;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string seg = path.substr(start, end - start);
    if (seg == ".." || seg == ".") return true;
    if (seg.empty() && end != path.size()) return true;   // "//" inside the path
    if (seg.find(':') != std::string::npos) return true;  // "C:" and scheme-like segments
    start = end + 1;
  }
  return false;
}

// `text` with every byte that is not part of a well-formed UTF-8 sequence replaced by '?'
// (issue 17: a model file named in Latin-1 stopped every start of the server).
std::string valid_utf8(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0) {
      out.push_back('?');
      ++i;
      continue;
    }
    out.append(text, i, n);
    i += n;
  }
  return out;
}

}  // namespace prehend::serve
