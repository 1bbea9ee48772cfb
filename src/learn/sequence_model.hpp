#pragma once
// A stack of recurrent layers (Eq. 20 or Eqs. 33-37) followed by a linear head (Eq. 21), trained on
// batches of sequences and run one step at a time inside a filter.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "learn/normalizer.hpp"
#include "learn/recurrent.hpp"
#include "learn/types.hpp"

namespace dkf::learn {

/// Recurrent state of every layer: h[l] (and c[l] for the LSTM) are hidden_sizes[l] x batch.
template <class S>
struct RecurrentState {
  std::vector<Mat<S>> h, c;
};

/// Model metadata: free-form key/value pairs kept in the model file. Keys the library knows:
/// "inputs" and "outputs" (comma-separated names), "sequence_length", "training_data".
using Metadata = std::map<std::string, std::string>;

template <class S>
class SequenceModel {
 public:
  /// Parameters drawn as PyTorch draws them, U(-1/sqrt(H), 1/sqrt(H)) (torch.nn.LSTM and
  /// torch.nn.Linear docs), from a portable generator seeded with `seed`.
  explicit SequenceModel(const ModelSpec& spec = {}, std::uint64_t seed = 1);

  const ModelSpec& spec() const { return spec_; }
  Eigen::Index parameter_count() const { return params_.size(); }
  /// All parameters in one buffer: the tensors of parameter_slots(), each row-major, in order.
  Vec<S>& parameters() { return params_; }
  const Vec<S>& parameters() const { return params_; }
  Vec<S>& gradients() { return grads_; }
  const Vec<S>& gradients() const { return grads_; }
  /// Named as in PyTorch's state_dict of an nn.RNN/LSTM/GRU called "rnn" and an nn.Linear "linear".
  const std::vector<ParamSlot>& parameter_slots() const { return slots_; }
  /// Throws std::out_of_range for an unknown name.
  const ParamSlot& slot(std::string_view name) const;
  RowMatMap<S> parameter(std::string_view name);
  void init_parameters(std::uint64_t seed);

  // ---- Batched, in normalized units (what training sees) ----
  /// X: input_size x (T*B), time-major: column t*B + b holds sequence b at step t. Starts from
  /// `initial` or from zeros. Returns the head output: head_size x (T*B) for OutputMode::Sequence,
  /// head_size x B for LastStep. For the Gaussian NLL, rows [0, O) are means, [O, 2O) log std.
  const Mat<S>& forward(const Eigen::Ref<const Mat<S>>& X, int T, int B,
                        const RecurrentState<S>* initial = nullptr);
  /// Loss of the last forward against targets (output_size x columns of the output): the mean
  /// over all elements of the squared error (Eq. 27, averaged as torch.nn.MSELoss does), or of
  /// the Gaussian negative log-likelihood 0.5 log(2 pi) + log(std) + 0.5 ((y - mean) / std)^2.
  S loss(const Eigen::Ref<const Mat<S>>& targets) const;
  /// Backpropagation through time of the last forward; adds into gradients(), returns the loss.
  S backward(const Eigen::Ref<const Mat<S>>& targets);
  void zero_grad() { grads_.setZero(); }
  /// The state after the last step of the last forward (to carry across truncated-BPTT chunks).
  const RecurrentState<S>& final_state() const { return final_; }

  // ---- In the units of the data (normalizers applied) ----
  /// Raw inputs as for forward(); returns means and, for the Gaussian NLL, standard deviations.
  Mat<S> predict(const Eigen::Ref<const Mat<S>>& X, int T, int B);
  /// One step of streaming inference with the carried state; returns head_size values (mean, then
  /// std for the Gaussian NLL), valid until the next call. Does not allocate once warmed up.
  const Vec<S>& step(const Eigen::Ref<const Vec<S>>& x);
  void reset_state();
  const RecurrentState<S>& stream_state() const { return stream_; }
  void set_stream_state(const RecurrentState<S>& s);

  Normalizer<S> input_normalizer;   ///< empty means identity
  Normalizer<S> output_normalizer;  ///< applies to the means; stds are scaled by its std
  Metadata metadata;

  /// The same model in another scalar type (float for deployment, double for gradient checks).
  template <class T>
  SequenceModel<T> cast() const;

 private:
  RecurrentState<S> zero_state(int B) const;
  void head_to_raw(Eigen::Ref<Mat<S>> y) const;

  ModelSpec spec_;
  std::vector<RecurrentLayer<S>> layers_;
  std::vector<ParamSlot> slots_;
  Eigen::Index off_wout_ = 0, off_bout_ = 0;
  Vec<S> params_, grads_;

  // Training workspace: sized on the first batch of a shape, reused afterwards.
  std::vector<LayerWork<S>> work_;
  Mat<S> x_, y_, dy_;
  std::vector<Mat<S>> dh_;
  RecurrentState<S> zeros_, final_;
  // Streaming workspace.
  std::vector<LayerWork<S>> swork_;
  RecurrentState<S> stream_;
  Mat<S> sx_, sy_;
  Vec<S> sout_;
};

template <class S>
template <class T>
SequenceModel<T> SequenceModel<S>::cast() const {
  SequenceModel<T> m(spec_);
  m.parameters() = params_.template cast<T>();
  auto conv = [](const Normalizer<S>& n) {
    Normalizer<T> o;
    o.mean = n.mean.template cast<T>();
    o.std = n.std.template cast<T>();
    return o;
  };
  m.input_normalizer = conv(input_normalizer);
  m.output_normalizer = conv(output_normalizer);
  m.metadata = metadata;
  return m;
}

}  // namespace dkf::learn
