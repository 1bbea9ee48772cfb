#include "io/csv_table.hpp"

#include <fmt/format.h>

#include "common/error.hpp"

namespace dkf::io {

std::size_t CsvTable::col(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw InputError(
      fmt::format("{}: missing column '{}' (header has: {})", file, name, fmt::join(columns, ",")));
}

bool CsvTable::has(const std::string& name) const {
  for (const auto& c : columns)
    if (c == name) return true;
  return false;
}

CsvTable parse_csv_table(std::string_view text, const std::string& source_name) {
  CsvTable t;
  t.file = source_name;
  const auto lines = split_lines(text);
  bool have_header = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    const Location loc{source_name, i + 1};
    if (!have_header) {
      for (auto f : split_fields(line, ',')) {
        if (f.empty()) fail(loc, "empty column name in the header row");
        t.columns.emplace_back(f);
      }
      have_header = true;
      continue;
    }
    t.rows.push_back(parse_numbers(line, ',', t.columns.size(), loc));
    t.line_of_row.push_back(i + 1);
  }
  if (!have_header) throw InputError(fmt::format("{}: empty file (no header row)", source_name));
  if (t.rows.empty()) throw InputError(fmt::format("{}: header row but no data rows", source_name));
  return t;
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  return parse_csv_table(read_file(path), path.string());
}

}  // namespace dkf::io
