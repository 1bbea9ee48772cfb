#pragma once
// Line-oriented reading of numeric text files with errors that name the file and line.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace dkf::io {

/// The whole content of a file; throws InputError naming the path when it is missing or unreadable.
std::string read_file(const std::filesystem::path& path);

/// Splits text into lines, accepting \n and \r\n endings and a last line without a newline.
std::vector<std::string_view> split_lines(std::string_view text);

/// Splits a line on a delimiter (',' or ' '; ' ' means any run of spaces/tabs). Surrounding blanks
/// are trimmed.
std::vector<std::string_view> split_fields(std::string_view line, char delimiter);

std::string_view trim(std::string_view s);

/// Where a value came from, for error messages: "file:line" and optionally the column's name.
struct Location {
  std::string file;
  std::size_t line = 0;  ///< 1-based
  std::string where() const;
};

/// Parses a finite double (rejects text, empty fields, NaN and Inf) or throws InputError at loc.
double parse_double(std::string_view field, const Location& loc, std::string_view column);

/// Parses a whole line of exactly `expected` numbers; throws with the count found when it differs.
std::vector<double> parse_numbers(std::string_view line, char delimiter, std::size_t expected,
                                  const Location& loc);

/// Throws InputError "file:line: message".
[[noreturn]] void fail(const Location& loc, std::string_view message);

}  // namespace dkf::io
