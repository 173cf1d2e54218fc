// Internal to io: small helpers the hand-written readers share (reading a file, splitting
// lines, parsing numbers, quoting file content in error messages).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace prehend::io::detail {

/// The whole file as bytes; throws InputError(path, ...) when it cannot be read.
std::string read_file_bytes(const std::string& path);

/// Splits `text` into lines (LF or CRLF), numbering them from 1. Reading stops at `end`.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  /// The next line without its terminator; false at the end of the text.
  bool next(std::string_view& line);
  std::size_t line_number() const { return line_number_; }  // of the line last returned
  std::size_t offset() const { return pos_; }               // bytes consumed so far

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

std::string_view trim(std::string_view s);
/// Whitespace-separated tokens of `s` (appended to `out` after clearing it).
void split_ws(std::string_view s, std::vector<std::string_view>& out);
bool iequals(std::string_view a, std::string_view b);
bool istarts_with(std::string_view s, std::string_view prefix);

/// Parses a whole token as a double: decimal or exponent form, optional sign, "nan", "inf".
[[nodiscard]] bool parse_double(std::string_view token, double& value);
/// Parses a whole token as a signed 64-bit integer.
[[nodiscard]] bool parse_int(std::string_view token, std::int64_t& value);
/// Parses a whole token as an unsigned 64-bit integer.
[[nodiscard]] bool parse_uint(std::string_view token, std::uint64_t& value);

/// `token` in single quotes, cut to 24 characters, non-printable bytes shown as '?': safe to
/// put into a one-line error message.
std::string quoted(std::string_view token);

}  // namespace prehend::io::detail
