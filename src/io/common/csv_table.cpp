#include "io/common/csv_table.hpp"

#include <fmt/format.h>

#include "common/error.hpp"
#include "io/common/csv_source.hpp"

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

namespace {
// The table is the record source's records kept (one implementation of the CSV rules).
CsvTable collect(CsvRecordSource& src) {
  CsvTable t;
  t.file = src.file();
  t.columns = src.columns();
  while (src.next()) {
    t.rows.push_back(src.values());
    t.line_of_row.push_back(src.line());
  }
  return t;
}
}  // namespace

CsvTable parse_csv_table(std::string_view text, const std::string& source_name) {
  CsvRecordSource src(text, source_name);
  return collect(src);
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  CsvRecordSource src(path);
  return collect(src);
}

}  // namespace dkf::io
