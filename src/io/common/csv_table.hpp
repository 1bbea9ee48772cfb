#pragma once
// A numeric CSV table with a header row: comment lines ('#') skipped, columns found by name.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/common/text_reader.hpp"

namespace dkf::io {

struct CsvTable {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> line_of_row;  ///< 1-based line number of each row, for messages

  /// Index of a column; throws InputError naming the file and the missing column.
  std::size_t col(const std::string& name) const;
  bool has(const std::string& name) const;
  Location loc(std::size_t row) const { return {file, line_of_row[row]}; }
};

/// Reads the table; every row must have as many numeric fields as the header. An empty table (no
/// rows) is an error, as is a missing header.
CsvTable read_csv_table(const std::filesystem::path& path);

/// Same, from text already in memory (source_name is used in messages).
CsvTable parse_csv_table(std::string_view text, const std::string& source_name);

}  // namespace dkf::io
