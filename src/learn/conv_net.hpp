#pragma once
// A stack of dilated causal 1-D convolutions, each followed by ReLU and (in training) dropout, and
// a linear head: the network AI-IMU dead reckoning uses to map a window of raw IMU samples to the
// noise of vehicle pseudo-measurements (Brossard, Barrau, Bonnabel, "AI-IMU Dead-Reckoning", IEEE
// T-IV 2020: Conv1d 6->32 kernel 5, Conv1d 32->32 kernel 5 dilation 3, Linear 32->k). Trained on
// batches of windows; run inside a filter one sample at a time.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "learn/conv1d.hpp"
#include "learn/normalizer.hpp"
#include "learn/types.hpp"

namespace dkf::learn {

struct ConvLayerSpec {
  int channels = 32;
  int kernel = 5;
  int dilation = 1;
};

struct ConvNetSpec {
  int input_channels = 6;
  std::vector<ConvLayerSpec> layers{{32, 5, 1}, {32, 5, 3}};  ///< each followed by ReLU
  int head_size = 2;     ///< linear head on the last conv layer's features, no activation
  double dropout = 0.0;  ///< after each ReLU, training forward only (inverted dropout, seeded)

  /// Input samples each output depends on: 1 + sum (kernel - 1) dilation.
  int receptive_field() const;
  /// Throws dkf::InputError naming the bad field.
  void validate() const;
};

template <class S>
class ConvNet {
 public:
  /// Parameters drawn as torch.nn.Conv1d and torch.nn.Linear draw them by default,
  /// U(-1/sqrt(fan_in), 1/sqrt(fan_in)) with fan_in = in kernel (Conv1d) or in (Linear), from a
  /// portable generator seeded with `seed`, which also seeds the dropout masks.
  explicit ConvNet(const ConvNetSpec& spec = {}, std::uint64_t seed = 1);

  const ConvNetSpec& spec() const { return spec_; }
  int receptive_field() const { return rf_; }
  Eigen::Index parameter_count() const { return params_.size(); }
  /// All parameters in one buffer: the tensors of parameter_slots(), each row-major, in order.
  Vec<S>& parameters() { return params_; }
  const Vec<S>& parameters() const { return params_; }
  Vec<S>& gradients() { return grads_; }
  const Vec<S>& gradients() const { return grads_; }
  void zero_grad() { grads_.setZero(); }
  /// Named as the state_dict of a module with an nn.ModuleList "conv" of nn.Conv1d and an
  /// nn.Linear "head": "conv.<l>.weight" (out x in*kernel, the (out, in, kernel) tensor
  /// row-major), "conv.<l>.bias", "head.weight" (head x channels), "head.bias".
  const std::vector<ParamSlot>& parameter_slots() const { return slots_; }
  /// Throws std::out_of_range for an unknown name.
  const ParamSlot& slot(std::string_view name) const;
  RowMatMap<S> parameter(std::string_view name);
  void init_parameters(std::uint64_t seed);
  /// Restarts the dropout masks' generator: the next training forwards draw the same masks as
  /// after any other call with the same seed.
  void seed_dropout(std::uint64_t seed);

  // ---- Batched, in normalized units (what training sees) ----
  /// X: input_channels x (B W), sequence b in columns [b W, (b+1) W), time along columns. Returns
  /// head_size x (B L), L = W - receptive_field() + 1; column b L + j is the head at input time
  /// j + receptive_field() - 1 of sequence b and depends on its inputs j .. j + RF - 1 only.
  /// training = true applies dropout (when spec().dropout > 0).
  const Mat<S>& forward(const Eigen::Ref<const Mat<S>>& X, int W, int B, bool training = false);
  /// dY: gradient of the loss w.r.t. the last forward's output. Adds into gradients().
  void backward(const Eigen::Ref<const Mat<S>>& dY);
  /// Output length of a window of W samples.
  int output_length(int W) const { return W - rf_ + 1; }

  // ---- Streaming, in the units of the data ----
  /// One raw sample (input_channels values; input_normalizer applied here). Returns nullptr until
  /// receptive_field() samples were pushed, then the head output, valid until the next call. One
  /// new column per layer per call; allocates nothing.
  const Vec<S>* push(const S* raw_sample);
  void reset_stream();

  Normalizer<S> input_normalizer;  ///< empty means identity
  /// Free-form key/value pairs kept in the model file ("inputs", "outputs", "training_data", ...).
  std::map<std::string, std::string> metadata;

  /// The same network in another scalar type (float for deployment, double for gradient checks).
  template <class T>
  ConvNet<T> cast() const;

 private:
  ConvNetSpec spec_;
  int rf_ = 1;
  std::vector<Conv1dLayer<S>> layers_;
  std::vector<ParamSlot> slots_;
  Eigen::Index off_wh_ = 0, off_bh_ = 0;
  Vec<S> params_, grads_;
  std::uint64_t dropout_state_ = 0;

  // Training workspace, sized on the first batch of a shape. With several threads the batch is
  // split into contiguous runs of sequences, one per thread, each with its own buffers.
  struct Chunk {
    int b0 = 0, nb = 0;               ///< sequences [b0, b0 + nb)
    std::vector<Conv1dWork<S>> work;  ///< per layer
    std::vector<Mat<S>> dact;         ///< gradient w.r.t. each layer's activated output
    Vec<S> grads;                     ///< this chunk's gradient (unused with one chunk)
  };
  void forward_chunk(const Eigen::Ref<const Mat<S>>& X, int W, Chunk& c, bool drop,
                     std::uint64_t mask_key);
  void backward_chunk(const Eigen::Ref<const Mat<S>>& dY, Chunk& c, S* grads);
  std::vector<Chunk> chunks_;
  std::vector<int> widths_;  ///< input width of each layer in the last forward
  int B_ = 0;
  S scale_ = S(1);  ///< 1 / keep probability of the last forward's dropout, 1 without
  std::uint64_t threshold_ = 0;
  Mat<S> y_;

  // Streaming state: ring_[l] holds the last span + 1 inputs of layer l.
  std::vector<Mat<S>> ring_;
  std::vector<int> newest_, filled_;
  std::vector<Vec<S>> gather_, sout_;
  Vec<S> head_out_;
};

template <class S>
template <class T>
ConvNet<T> ConvNet<S>::cast() const {
  ConvNet<T> m(spec_);
  m.parameters() = params_.template cast<T>();
  m.input_normalizer.mean = input_normalizer.mean.template cast<T>();
  m.input_normalizer.std = input_normalizer.std.template cast<T>();
  m.metadata = metadata;
  return m;
}

}  // namespace dkf::learn
