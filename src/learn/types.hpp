#pragma once
// Shared vocabulary of the learn layer: scalar-templated Eigen aliases and the model's
// architecture.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dkf::learn {

template <class S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
// Weights are stored row-major so that the flat parameter buffer is, byte for byte, the
// concatenation of PyTorch's contiguous tensors (torch.nn.LSTM docs: weight_ih_l0 has shape
// (4*hidden, input)).
template <class S>
using RowMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class S>
using RowMatMap = Eigen::Map<RowMat<S>>;
template <class S>
using VecMap = Eigen::Map<Vec<S>>;

enum class CellType { Rnn, Lstm, Gru };
enum class LossType { Mse, GaussianNll };
/// Sequence: one output per time step (the paper's Figure 4). LastStep: one output per sequence.
enum class OutputMode { Sequence, LastStep };

/// Gates per cell, in PyTorch's order: LSTM i, f, g, o; GRU r, z, n (torch.nn.LSTM / torch.nn.GRU
/// docs).
constexpr int gate_count(CellType c) {
  return c == CellType::Lstm ? 4 : c == CellType::Gru ? 3 : 1;
}

std::string_view to_string(CellType c);
std::string_view to_string(LossType l);
std::string_view to_string(OutputMode m);
/// Throws dkf::InputError naming `what` when the text is not a known name.
CellType parse_cell(std::string_view s, std::string_view what);
LossType parse_loss(std::string_view s, std::string_view what);
OutputMode parse_output_mode(std::string_view s, std::string_view what);

struct ModelSpec {
  CellType cell = CellType::Lstm;
  int input_size = 1;
  std::vector<int> hidden_sizes{16};  ///< one entry per stacked recurrent layer
  int output_size = 1;
  LossType loss = LossType::Mse;
  OutputMode output_mode = OutputMode::Sequence;

  /// Rows of the linear head: the mean, and for the Gaussian NLL also log(std), per output.
  int head_size() const { return loss == LossType::GaussianNll ? 2 * output_size : output_size; }
  /// Throws dkf::InputError when a size is not positive.
  void validate() const;
};

/// Set the number of threads Eigen's matrix products may use (1 gives bit-for-bit reproducible
/// results). The library starts single-threaded.
void set_num_threads(int n);
int num_threads();

}  // namespace dkf::learn
