#pragma once
// A numeric CSV file read record by record, in chunks (no whole-file table in memory): a header row
// naming the columns, '#' comment lines and blank lines skipped, every record as many numbers as
// the header. Errors name the file and line.
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/common/text_reader.hpp"

namespace dkf::io {

/// Lines of a file (read 64 KiB at a time) or of text in memory; \n and \r\n endings, a last line
/// without a newline.
class LineSource {
 public:
  /// Throws InputError naming the path when it is missing, a folder or unreadable.
  explicit LineSource(const std::filesystem::path& path);
  LineSource(std::string_view text, std::string source_name);
  ~LineSource();
  LineSource(const LineSource&) = delete;
  LineSource& operator=(const LineSource&) = delete;

  /// The next line (valid until the next call); false at the end.
  bool next(std::string_view& line);
  /// 1-based number of the line next() returned last.
  std::size_t line_number() const { return line_no_; }
  const std::string& name() const { return name_; }

 private:
  bool refill();
  std::string name_;
  std::FILE* f_ = nullptr;
  std::string buf_;
  std::string_view mem_;  // memory mode: the whole text
  std::size_t pos_ = 0;   // next unread byte in buf_ (file) or mem_ (memory)
  bool eof_ = false;
  std::size_t line_no_ = 0;
};

class CsvRecordSource {
 public:
  /// Reads up to and including the first record: a file without a header row or without records
  /// is an error here (naming the file).
  explicit CsvRecordSource(const std::filesystem::path& path);
  CsvRecordSource(std::string_view text, std::string source_name);

  const std::string& file() const { return lines_.name(); }
  const std::vector<std::string>& columns() const { return columns_; }
  /// Index of a column; throws InputError naming the file and the missing column.
  std::size_t col(const std::string& name) const;
  bool has(const std::string& name) const;

  /// From the next record on, parse only this column (the others read as 0 and are not checked):
  /// a planning pass that needs only the time tags.
  void parse_only(std::size_t column) { only_ = column; }

  /// Moves to the next record; false after the last. The first call gives the first record.
  bool next();
  /// The current record's numbers, one per column (valid until the next call).
  const std::vector<double>& values() const { return values_; }
  double operator[](std::size_t column) const { return values_[column]; }
  std::size_t line() const { return loc_.line; }
  /// The current record's file and line (valid until the next call).
  const Location& loc() const { return loc_; }

 private:
  void start();
  bool read_record();
  void parse_column(std::string_view line, std::size_t column);
  LineSource lines_;
  std::vector<std::string> columns_;
  std::vector<double> values_;
  Location loc_;
  bool first_pending_ = false;
  std::size_t only_ = static_cast<std::size_t>(-1);
};

/// Parses exactly `expected` numbers separated by `delimiter` into out (reused: no allocation per
/// line); the same messages as parse_numbers.
void parse_numbers_into(std::string_view line, char delimiter, std::size_t expected,
                        const Location& loc, std::vector<double>& out);

}  // namespace dkf::io
