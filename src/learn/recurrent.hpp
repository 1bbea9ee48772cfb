#pragma once
// One recurrent layer (simple RNN, LSTM or GRU) over a batch of sequences, with backpropagation
// through time. The layer owns no parameters: it reads them from, and adds gradients into, the flat
// buffers of the SequenceModel, at a fixed offset, in PyTorch's order and layout.
#include <string>
#include <vector>

#include "learn/gemm.hpp"
#include "learn/types.hpp"

namespace dkf::learn {

/// A named tensor inside the flat parameter buffer, row-major, as PyTorch stores it.
struct ParamSlot {
  std::string name;  ///< PyTorch's state_dict key, e.g. "rnn.weight_ih_l0", "linear.bias"
  Eigen::Index offset = 0, rows = 0, cols = 1;
  Eigen::Index size() const { return rows * cols; }
};

/// Buffers of one layer for one batch shape. Sized on the first call with a shape; the time loop
/// only writes into them.
template <class S>
struct LayerWork {
  int T = 0, B = 0;
  bool zero_h0 = false;  ///< the initial state was zero: its recurrent products are skipped
  Vec<S> bias;           ///< b_ih + b_hh (RNN, LSTM), b_ih (GRU): where the gates start
  Mat<S>
      gates;  ///< (G*H) x (T*B), PyTorch's gate order: LSTM, GRU activations; RNN pre-activations
  Mat<S> h;   ///< H x ((T+1)*B): the initial state, then the output at each step
  Mat<S> c;   ///< LSTM: H x ((T+1)*B), cell states with the initial one first
  Mat<S> tanh_c;  ///< LSTM: H x (T*B)
  Mat<S> ghn;     ///< GRU: H x (T*B), W_hn h + b_hn, which the reset gate multiplies
  Mat<S> gh;      ///< GRU: (3H) x B scratch for the recurrent product of one step
  Mat<S> dgx;     ///< backward: gradient of the input-side pre-activations, (G*H) x (T*B)
  Mat<S> dgh;     ///< GRU backward: gradient of the recurrent-side pre-activations
  Mat<S> dc;      ///< LSTM backward: H x B, gradient carried along the cell state
  Vec<S> dbias;   ///< RNN, LSTM backward: gradient of the summed bias, G
  Mat<S> xh;      ///< RNN, LSTM backward: (in+H) x (T*B), each step's input over its previous state
  RowMat<S>
      dw;  ///< RNN, LSTM backward: G x (in+H), the gradient of [W_ih W_hh], row-major as they are
  PackedLhs whh;  ///< float: W_hh (forward) or its transpose (backward), packed for every step
};

template <class S>
class RecurrentLayer {
 public:
  RecurrentLayer(CellType cell, int input_size, int hidden_size, Eigen::Index offset);

  static Eigen::Index parameter_count(CellType cell, int input_size, int hidden_size);
  /// Appends this layer's four tensors, named as torch.nn.{RNN,LSTM,GRU} names them.
  void append_slots(std::vector<ParamSlot>& slots, const std::string& prefix, int index) const;

  CellType cell() const { return cell_; }
  int input_size() const { return in_; }
  int hidden_size() const { return hid_; }

  /// X: input_size x (T*B), time-major (column t*B + b is sequence b at step t). h0, c0: H x B
  /// initial state (c0 is ignored unless LSTM). Outputs land in w.h.rightCols(T*B).
  void forward(const S* params, const Eigen::Ref<const Mat<S>>& X, int T, int B,
               const Eigen::Ref<const Mat<S>>& h0, const Eigen::Ref<const Mat<S>>& c0,
               LayerWork<S>& w) const;

  /// dH: gradient of the loss with respect to the outputs (H x T*B); overwritten (it carries the
  /// recurrent gradient). Adds parameter gradients into grads. When dX is given, it receives the
  /// gradient with respect to X. The initial state is treated as a constant (truncated BPTT).
  void backward(const S* params, S* grads, const Eigen::Ref<const Mat<S>>& X, Mat<S>& dH,
                Mat<S>* dX, LayerWork<S>& w) const;

 private:
  CellType cell_;
  int in_, hid_;
  Eigen::Index off_wih_, off_whh_, off_bih_, off_bhh_;
};

}  // namespace dkf::learn
