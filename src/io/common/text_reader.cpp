#include "io/common/text_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.hpp"

namespace dkf::io {

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(fmt::format("{}: no such file", path.string()));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, expected a file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot be opened for reading", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read error", path.string()));
  return ss.str();
}

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line, char delimiter) {
  std::vector<std::string_view> out;
  line = trim(line);
  if (line.empty()) return out;
  if (delimiter == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) out.push_back(line.substr(i, j - i));
      i = j;
    }
    return out;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(delimiter, start);
    out.push_back(trim(
        line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

std::string Location::where() const {
  return line ? fmt::format("{}:{}", file, line) : file;
}

void fail(const Location& loc, std::string_view message) {
  throw InputError(fmt::format("{}: {}", loc.where(), message));
}

double parse_double(std::string_view field, const Location& loc, std::string_view column) {
  field = trim(field);
  if (field.empty()) fail(loc, fmt::format("column '{}' is empty", column));
  if (field.front() == '+') field.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec == std::errc::result_out_of_range)
    fail(loc, fmt::format("column '{}': '{}' is out of range", column, field));
  if (ec != std::errc() || ptr != field.data() + field.size())
    fail(loc, fmt::format("column '{}': '{}' is not a number", column, field));
  if (!std::isfinite(v)) fail(loc, fmt::format("column '{}': '{}' is not finite", column, field));
  return v;
}

std::vector<double> parse_numbers(std::string_view line, char delimiter, std::size_t expected,
                                  const Location& loc) {
  const auto fields = split_fields(line, delimiter);
  if (fields.size() != expected)
    fail(loc, fmt::format("expected {} values, found {}{}", expected, fields.size(),
                          fields.size() < expected ? " (truncated line?)" : ""));
  std::vector<double> out(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i)
    out[i] = parse_double(fields[i], loc, fmt::format("#{}", i + 1));
  return out;
}

}  // namespace dkf::io
