#pragma once
// A numeric table in CSV: one row per time step, one column per feature, with or without a header
// line. What `dkf model eval` reads and writes.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace dkf::io {

struct MatrixCsv {
  std::vector<std::string> header;  ///< empty when the file has none
  Eigen::MatrixXd values;           ///< rows: time steps, columns: features
};

/// Blank lines and lines starting with '#' are skipped. The first line is a header when any of
/// its fields is not a number. Throws dkf::InputError naming the file, the line and the field.
MatrixCsv read_matrix_csv(const std::filesystem::path& path);

/// Writes atomically, with the header when it is not empty, values with 9 significant digits.
void write_matrix_csv(const std::filesystem::path& path, const MatrixCsv& table);

}  // namespace dkf::io
