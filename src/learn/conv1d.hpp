#pragma once
// One valid (unpadded), causal, dilated 1-D convolution over a batch of sequences, as
// torch.nn.Conv1d(in, out, kernel, dilation=d) with padding 0 computes it:
//   z[o, j] = b[o] + sum_{i, t} w[o, i, t] x[i, j + t d],   j = 0 .. W - (k-1) d - 1
// (PyTorch's Conv1d documentation, cross-correlation form). The layer owns no parameters: it reads
// them from, and adds gradients into, the flat buffers of the network at a fixed offset, in
// PyTorch's (out, in, kernel) row-major layout.
//
// Batched passes are one matrix product each (im2col): the k shifted copies of the input are
// stacked into a (k in) x (B L) matrix, kernel tap t in rows [t in, (t+1) in), so that every copy
// is a block copy of whole columns. The weights are permuted once per forward to match.
#include <string>
#include <vector>

#include "learn/recurrent.hpp"  // ParamSlot
#include "learn/types.hpp"

namespace dkf::learn {

/// Buffers of one layer for one batch shape; resized only when the shape changes.
template <class S>
struct Conv1dWork {
  Mat<S> col;     ///< (k in) x (B L): the stacked, shifted inputs
  Mat<S> wperm;   ///< out x (k in): the weights with column t in + i = w[:, i, t]
  Mat<S> out;     ///< out x (B L): the convolution's output (the network applies ReLU in place)
  Mat<S> dwperm;  ///< backward: out x (k in)
  Mat<S> dcol;    ///< backward: (k in) x (B L), gradient of col
};

template <class S>
class Conv1dLayer {
 public:
  Conv1dLayer(int in_channels, int out_channels, int kernel, int dilation, Eigen::Index offset);

  static Eigen::Index parameter_count(int in_channels, int out_channels, int kernel) {
    return Eigen::Index(out_channels) * in_channels * kernel + out_channels;
  }
  /// "<prefix><index>.weight" as out x (in kernel), the (out, in, kernel) tensor row-major, and
  /// "<prefix><index>.bias".
  void append_slots(std::vector<ParamSlot>& slots, const std::string& prefix, int index) const;

  int in_channels() const { return in_; }
  int out_channels() const { return out_; }
  int kernel() const { return k_; }
  int dilation() const { return d_; }
  /// Input samples one output looks back over, less one: (k - 1) d.
  int span() const { return (k_ - 1) * d_; }
  Eigen::Index weight_offset() const { return off_w_; }
  Eigen::Index bias_offset() const { return off_b_; }

  /// X: in x (B W), sequence b in columns [b W, (b+1) W). Output in w.out: out x (B L),
  /// L = W - span(), sequence b in columns [b L, (b+1) L).
  void forward(const S* params, const Eigen::Ref<const Mat<S>>& X, int W, int B,
               Conv1dWork<S>& w) const;
  /// dZ: gradient w.r.t. the last forward's output (out x B L). Adds the weight and bias gradients
  /// into grads; when dX is given it is overwritten with the gradient w.r.t. X (in x B W).
  void backward(S* grads, const Eigen::Ref<const Mat<S>>& dZ, int W, int B, Mat<S>* dX,
                Conv1dWork<S>& w) const;

  /// Streaming: one output column from a ring buffer of the last span() + 1 inputs (in x
  /// (span()+1)), whose newest column is at index `newest`. `gather` must hold in k values.
  void column(const S* params, const Mat<S>& ring, int newest, Vec<S>& gather, Vec<S>& out) const;

 private:
  int in_, out_, k_, d_;
  Eigen::Index off_w_, off_b_;
};

}  // namespace dkf::learn
