#include "io/formats/matrix_csv.hpp"

#include <charconv>
#include <cstdio>

#include "common/error.hpp"
#include "io/common/atomic_file.hpp"
#include "io/common/text_reader.hpp"
#include "io/model/model_file.hpp"

namespace dkf::io {

namespace {
bool is_number(std::string_view f) {
  double v = 0;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return r.ec == std::errc{} && r.ptr == f.data() + f.size();
}
}  // namespace

MatrixCsv read_matrix_csv(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  const auto lines = split_lines(text);
  MatrixCsv out;
  std::vector<std::vector<double>> rows;
  std::size_t width = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto line = trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    const Location loc{path.string(), i + 1};
    const auto fields = split_fields(line, ',');
    if (rows.empty() && out.header.empty()) {
      bool header = false;
      for (auto f : fields) header = header || !is_number(f);
      if (header) {
        for (auto f : fields) out.header.emplace_back(f);
        width = fields.size();
        continue;
      }
    }
    if (width == 0) width = fields.size();
    std::vector<double> r;
    r.reserve(width);
    if (fields.size() != width)
      fail(loc, "has " + std::to_string(fields.size()) + " fields, expected " +
                    std::to_string(width) +
                    (out.header.empty() ? " (as the first row)" : " (as the header)"));
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const std::string col =
          out.header.empty() ? "column " + std::to_string(k + 1) : out.header[k];
      r.push_back(parse_double(fields[k], loc, col));
    }
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw InputError(path.string() + ": no data rows");
  out.values.resize(Eigen::Index(rows.size()), Eigen::Index(width));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < width; ++k)
      out.values(Eigen::Index(i), Eigen::Index(k)) = rows[i][k];
  return out;
}

void write_matrix_csv(const std::filesystem::path& path, const MatrixCsv& t) {
  std::string s;
  for (std::size_t k = 0; k < t.header.size(); ++k) s += (k ? "," : "") + t.header[k];
  if (!t.header.empty()) s += "\n";
  char buf[32];
  for (Eigen::Index i = 0; i < t.values.rows(); ++i) {
    for (Eigen::Index k = 0; k < t.values.cols(); ++k) {
      std::snprintf(buf, sizeof buf, "%.9g", t.values(i, k));
      if (k) s += ',';
      s += buf;
    }
    s += '\n';
  }
  write_file_atomic(path, s);
}

}  // namespace dkf::io
