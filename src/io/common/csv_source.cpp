#include "io/common/csv_source.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "common/error.hpp"

namespace dkf::io {

namespace {
// 16 KB a read (a source holds two: a line may straddle a chunk): a data set in several files has
// each open at once (docs/results/memory.md).
constexpr std::size_t kChunkBytes = 1 << 14;
}  // namespace

LineSource::LineSource(const std::filesystem::path& path) : name_(path.string()) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{}: no such file", name_));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, expected a file", name_));
  f_ = std::fopen(path.c_str(), "rb");
  if (!f_) throw InputError(fmt::format("{}: cannot be opened for reading", name_));
  buf_.reserve(kChunkBytes * 2);
}

LineSource::LineSource(std::string_view text, std::string source_name)
    : name_(std::move(source_name)), mem_(text), eof_(true) {}

LineSource::~LineSource() {
  if (f_) std::fclose(f_);
}

// Keeps the unread tail and appends the next chunk; false when nothing more is left to read.
bool LineSource::refill() {
  if (eof_) return false;
  buf_.erase(0, pos_);
  pos_ = 0;
  const std::size_t old = buf_.size();
  buf_.resize(old + kChunkBytes);
  const std::size_t n = std::fread(buf_.data() + old, 1, kChunkBytes, f_);
  buf_.resize(old + n);
  if (n < kChunkBytes) {
    if (std::ferror(f_)) throw InputError(fmt::format("{}: read error", name_));
    eof_ = true;
  }
  return n > 0;
}

bool LineSource::next(std::string_view& line) {
  std::string_view data = f_ ? std::string_view(buf_) : mem_;
  std::size_t end = data.find('\n', pos_);
  while (end == std::string_view::npos && f_ && !eof_) {
    const std::size_t scanned = buf_.size() - pos_;
    refill();
    data = buf_;
    end = data.find('\n', pos_ + scanned);
  }
  if (pos_ >= data.size()) return false;
  if (end == std::string_view::npos) end = data.size();
  line = data.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++line_no_;
  return true;
}

namespace {

// Field by field with the messages of parse_numbers (a column name formatted per field): only
// for a line the fast path refused, to say what is wrong with it.
void parse_numbers_checked(std::string_view line, char delimiter, std::size_t expected,
                           const Location& loc, std::vector<double>& out) {
  out.clear();
  line = trim(line);
  std::size_t found = 0;
  // Counts the fields first when they are too many or too few, for the same message as
  // parse_numbers; the common case parses in one pass.
  const auto count = [&]() { return split_fields(line, delimiter).size(); };
  std::size_t i = 0;
  while (true) {
    std::size_t j;
    if (delimiter == ' ') {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
      j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    } else {
      if (line.empty()) break;
      j = line.find(delimiter, i);
      if (j == std::string_view::npos) j = line.size();
    }
    if (found == expected) {
      const std::size_t n = count();
      fail(loc, fmt::format("expected {} values, found {}", expected, n));
    }
    out.push_back(parse_double(line.substr(i, j - i), loc, fmt::format("#{}", found + 1)));
    ++found;
    if (j >= line.size()) break;
    i = j + 1;
  }
  if (found != expected)
    fail(loc, fmt::format("expected {} values, found {}{}", expected, count(),
                          count() < expected ? " (truncated line?)" : ""));
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// One field as parse_double reads it (blanks around it, a leading '+'), if it is a finite number.
bool parse_field(const char* b, const char* e, double& v) {
  while (b < e && is_blank(*b)) ++b;
  while (e > b && is_blank(e[-1])) --e;
  if (b < e && *b == '+') ++b;
  if (b == e) return false;
  const auto [ptr, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && ptr == e && std::isfinite(v);
}

// The common case, a comma-separated line of exactly `expected` numbers, in one pass without
// formatting anything; false for anything else.
bool parse_comma_line(std::string_view line, std::size_t expected, std::vector<double>& out) {
  out.resize(expected);
  const char* p = line.data();
  const char* const end = p + line.size();
  for (std::size_t k = 0; k < expected; ++k) {
    const char* q =
        static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
    if ((q == nullptr) != (k + 1 == expected)) return false;
    if (!q) q = end;
    if (!parse_field(p, q, out[k])) return false;
    p = q + 1;
  }
  return true;
}

}  // namespace

void parse_numbers_into(std::string_view line, char delimiter, std::size_t expected,
                        const Location& loc, std::vector<double>& out) {
  if (delimiter == ',' && expected > 0 && parse_comma_line(trim(line), expected, out)) return;
  parse_numbers_checked(line, delimiter, expected, loc, out);
}

CsvRecordSource::CsvRecordSource(const std::filesystem::path& path)
    : lines_(path), loc_{lines_.name(), 0} {
  start();
}

CsvRecordSource::CsvRecordSource(std::string_view text, std::string source_name)
    : lines_(text, std::move(source_name)), loc_{lines_.name(), 0} {
  start();
}

void CsvRecordSource::start() {
  std::string_view raw;
  while (lines_.next(raw)) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    for (auto f : split_fields(line, ',')) {
      if (f.empty())
        fail({lines_.name(), lines_.line_number()}, "empty column name in the header row");
      columns_.emplace_back(f);
    }
    break;
  }
  if (columns_.empty())
    throw InputError(fmt::format("{}: empty file (no header row)", lines_.name()));
  if (!read_record())
    throw InputError(fmt::format("{}: header row but no data rows", lines_.name()));
  first_pending_ = true;
}

bool CsvRecordSource::read_record() {
  std::string_view raw;
  while (lines_.next(raw)) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    loc_.line = lines_.line_number();
    if (only_ < columns_.size()) {
      parse_column(line, only_);
      return true;
    }
    parse_numbers_into(line, ',', columns_.size(), loc(), values_);
    return true;
  }
  return false;
}

void CsvRecordSource::parse_column(std::string_view line, std::size_t column) {
  values_.assign(columns_.size(), 0.0);
  std::size_t i = 0;
  for (std::size_t c = 0; c < column; ++c) {
    i = line.find(',', i);
    if (i == std::string_view::npos)
      fail(loc(), fmt::format("expected {} values", columns_.size()));
    ++i;
  }
  const std::size_t j = std::min(line.find(',', i), line.size());
  values_[column] = parse_double(line.substr(i, j - i), loc(), columns_[column]);
}

bool CsvRecordSource::next() {
  if (first_pending_) {
    first_pending_ = false;
    return true;
  }
  return read_record();
}

std::size_t CsvRecordSource::col(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw InputError(fmt::format("{}: missing column '{}' (header has: {})", file(), name,
                               fmt::join(columns_, ",")));
}

bool CsvRecordSource::has(const std::string& name) const {
  for (const auto& c : columns_)
    if (c == name) return true;
  return false;
}

}  // namespace dkf::io
