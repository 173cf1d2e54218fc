// SHA-256 (FIPS 180-4) of bytes or of a file, as 64 lower-case hex digits: the content hash the
// models table keeps to recognise a file it already holds.
#pragma once

#include <string>
#include <string_view>

namespace prehend::data {

std::string sha256_hex(std::string_view bytes);
/// Throws prehend::InputError naming `path` when the file cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace prehend::data
