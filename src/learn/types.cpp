#include "learn/types.hpp"

#include <string>

#include "common/error.hpp"

namespace dkf::learn {

namespace {
// Eigen reads its thread count at every product; a single thread keeps the summation order, and
// therefore training, identical from run to run.
[[maybe_unused]] const bool single_threaded_at_start = [] {
  Eigen::setNbThreads(1);
  return true;
}();
}  // namespace

void set_num_threads(int n) {
  Eigen::setNbThreads(n < 1 ? 1 : n);
}
int num_threads() {
  return Eigen::nbThreads();
}

std::string_view to_string(CellType c) {
  switch (c) {
    case CellType::Rnn:
      return "rnn";
    case CellType::Lstm:
      return "lstm";
    case CellType::Gru:
      return "gru";
  }
  return "?";
}
std::string_view to_string(LossType l) {
  return l == LossType::Mse ? "mse" : "gaussian_nll";
}
std::string_view to_string(OutputMode m) {
  return m == OutputMode::Sequence ? "sequence" : "last_step";
}

CellType parse_cell(std::string_view s, std::string_view what) {
  if (s == "rnn") return CellType::Rnn;
  if (s == "lstm") return CellType::Lstm;
  if (s == "gru") return CellType::Gru;
  throw InputError(std::string(what) + ": unknown cell type '" + std::string(s) +
                   "' (expected rnn, lstm or gru)");
}
LossType parse_loss(std::string_view s, std::string_view what) {
  if (s == "mse") return LossType::Mse;
  if (s == "gaussian_nll") return LossType::GaussianNll;
  throw InputError(std::string(what) + ": unknown loss '" + std::string(s) +
                   "' (expected mse or gaussian_nll)");
}
OutputMode parse_output_mode(std::string_view s, std::string_view what) {
  if (s == "sequence") return OutputMode::Sequence;
  if (s == "last_step") return OutputMode::LastStep;
  throw InputError(std::string(what) + ": unknown output mode '" + std::string(s) +
                   "' (expected sequence or last_step)");
}

void ModelSpec::validate() const {
  auto bad = [](const std::string& m) { throw InputError("model specification: " + m); };
  if (input_size < 1) bad("input size must be positive, got " + std::to_string(input_size));
  if (output_size < 1) bad("output size must be positive, got " + std::to_string(output_size));
  if (hidden_sizes.empty()) bad("at least one recurrent layer is needed");
  for (int h : hidden_sizes)
    if (h < 1) bad("hidden sizes must be positive, got " + std::to_string(h));
}

}  // namespace dkf::learn
