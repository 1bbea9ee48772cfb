#include "learn/conv_net.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "common/error.hpp"
#include "learn/gemm.hpp"

namespace dkf::learn {

namespace {
// Portable uniform draws (std::uniform_real_distribution differs between standard libraries).
double uniform01(std::mt19937_64& rng) {
  return double(rng() >> 11) * 0x1.0p-53;
}
// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014):
// one 64-bit state, so the generator is a plain value member and a copy is an exact clone.
std::uint64_t splitmix64(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
}  // namespace

int ConvNetSpec::receptive_field() const {
  int rf = 1;
  for (const auto& l : layers) rf += (l.kernel - 1) * l.dilation;
  return rf;
}

void ConvNetSpec::validate() const {
  auto bad = [](const std::string& m) { throw InputError("conv net specification: " + m); };
  // Bounded so that the size arithmetic cannot overflow an int.
  constexpr int kMax = 1 << 16;
  auto check = [&](int v, const std::string& field, int lo) {
    if (v < lo || v > kMax)
      bad(field + " must be in [" + std::to_string(lo) + ", " + std::to_string(kMax) + "], got " +
          std::to_string(v));
  };
  check(input_channels, "input_channels", 1);
  if (layers.empty()) bad("layers: at least one convolution layer is needed");
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string f = "layers[" + std::to_string(l) + "].";
    check(layers[l].channels, f + "channels", 1);
    check(layers[l].kernel, f + "kernel", 1);
    check(layers[l].dilation, f + "dilation", 1);
  }
  check(head_size, "head_size", 1);
  if (!(dropout >= 0.0 && dropout < 1.0))
    bad("dropout must be in [0, 1), got " + std::to_string(dropout));
  long long rf = 1;
  for (const auto& l : layers) rf += (long long)(l.kernel - 1) * l.dilation;
  if (rf > kMax)
    bad("the receptive field " + std::to_string(rf) + " is larger than " + std::to_string(kMax) +
        " samples");
}

template <class S>
ConvNet<S>::ConvNet(const ConvNetSpec& spec, std::uint64_t seed) : spec_(spec) {
  spec_.validate();
  rf_ = spec_.receptive_field();
  Eigen::Index off = 0;
  int in = spec_.input_channels;
  for (std::size_t l = 0; l < spec_.layers.size(); ++l) {
    const auto& s = spec_.layers[l];
    layers_.emplace_back(in, s.channels, s.kernel, s.dilation, off);
    layers_.back().append_slots(slots_, "conv.", int(l));
    off += Conv1dLayer<S>::parameter_count(in, s.channels, s.kernel);
    in = s.channels;
  }
  off_wh_ = off;
  off_bh_ = off + Eigen::Index(spec_.head_size) * in;
  slots_.push_back({"head.weight", off_wh_, spec_.head_size, in});
  slots_.push_back({"head.bias", off_bh_, spec_.head_size, 1});
  params_.setZero(off_bh_ + spec_.head_size);
  grads_.setZero(params_.size());
  widths_.resize(layers_.size());
  init_parameters(seed);
  seed_dropout(seed);
  // Streaming buffers, sized once here so that push() never allocates.
  ring_.resize(layers_.size());
  gather_.resize(layers_.size());
  sout_.resize(layers_.size());
  newest_.assign(layers_.size(), 0);
  filled_.assign(layers_.size(), 0);
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const auto& c = layers_[l];
    ring_[l].setZero(c.in_channels(), c.span() + 1);
    gather_[l].setZero(Eigen::Index(c.in_channels()) * c.kernel());
    sout_[l].setZero(c.out_channels());
  }
  head_out_.setZero(spec_.head_size);
  reset_stream();
}

template <class S>
void ConvNet<S>::init_parameters(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  // torch.nn.Conv1d and Linear reset_parameters(): kaiming_uniform_(a = sqrt(5)) for the weight,
  // which is U(-1/sqrt(fan_in), 1/sqrt(fan_in)), and the same bound for the bias. Slots come in
  // (weight, bias) pairs; fan_in is the weight's column count (in * kernel, or in for the head).
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const auto& s = slots_[k];
    const double bound = 1.0 / std::sqrt(double(slots_[k - k % 2].cols));
    for (Eigen::Index i = 0; i < s.size(); ++i)
      params_[s.offset + i] = S((2.0 * uniform01(rng) - 1.0) * bound);
  }
}

template <class S>
void ConvNet<S>::seed_dropout(std::uint64_t seed) {
  dropout_state_ = seed ^ 0xD1B54A32D192ED03ull;
}

template <class S>
const ParamSlot& ConvNet<S>::slot(std::string_view name) const {
  for (const auto& s : slots_)
    if (s.name == name) return s;
  throw std::out_of_range("no parameter named " + std::string(name));
}

template <class S>
RowMatMap<S> ConvNet<S>::parameter(std::string_view name) {
  const auto& s = slot(name);
  return RowMatMap<S>(params_.data() + s.offset, s.rows, s.cols);
}

template <class S>
const Mat<S>& ConvNet<S>::forward(const Eigen::Ref<const Mat<S>>& X, int W, int B, bool training) {
  if (B < 1 || W < rf_)
    throw std::invalid_argument("ConvNet::forward: need B >= 1 and W >= the receptive field " +
                                std::to_string(rf_) + ", got B " + std::to_string(B) + ", W " +
                                std::to_string(W));
  if (X.rows() != spec_.input_channels || X.cols() != Eigen::Index(W) * B)
    throw std::invalid_argument("ConvNet::forward: input must be input_channels x (B*W)");
  const bool drop = training && spec_.dropout > 0;
  const double keep = 1.0 - spec_.dropout;
  scale_ = drop ? S(1.0 / keep) : S(1);
  // A draw keeps an activation when its top 53 bits, as a fraction, are below keep.
  threshold_ = std::uint64_t(std::ldexp(keep, 53));
  // Each forward with dropout takes one key from the generator; a unit's mask is a hash of the key
  // and the unit's position, so it does not depend on how the batch is split across threads.
  const std::uint64_t key = drop ? splitmix64(dropout_state_) : 0;
  int w = W;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    widths_[l] = w;
    w -= layers_[l].span();
  }
  // One chunk per thread (the threads of set_num_threads), never more than the batch has.
  const int n = std::max(1, std::min(num_threads(), B));
  if (int(chunks_.size()) != n) chunks_.resize(std::size_t(n));
  for (int c = 0; c < n; ++c) {
    chunks_[c].b0 = int(std::int64_t(B) * c / n);
    chunks_[c].nb = int(std::int64_t(B) * (c + 1) / n) - chunks_[c].b0;
    chunks_[c].work.resize(layers_.size());
    chunks_[c].dact.resize(layers_.size());
  }
  B_ = B;
  y_.resize(spec_.head_size, Eigen::Index(B) * output_length(W));
  if (n == 1) {
    forward_chunk(X, W, chunks_[0], drop, key);
  } else {
    // Inside the parallel region Eigen's products run single-threaded (it checks
    // omp_get_num_threads()), so the threads do not oversubscribe the cores.
#pragma omp parallel for num_threads(n) schedule(static, 1)
    for (int c = 0; c < n; ++c) forward_chunk(X, W, chunks_[c], drop, key);
  }
  return y_;
}

template <class S>
void ConvNet<S>::forward_chunk(const Eigen::Ref<const Mat<S>>& X, int W, Chunk& ch, bool drop,
                               std::uint64_t key) {
  const S* p = params_.data();
  const auto Xc = X.middleCols(Eigen::Index(ch.b0) * W, Eigen::Index(ch.nb) * W);
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const int w = widths_[l];
    if (l == 0)
      layers_[l].forward(p, Xc, w, ch.nb, ch.work[l]);
    else
      layers_[l].forward(p, ch.work[l - 1].out, w, ch.nb, ch.work[l]);
    // ReLU, then inverted dropout (Srivastava et al., JMLR 2014; scaled at training time so that
    // inference needs no change), in place.
    auto& a = ch.work[l].out;
    if (!drop) {
      a = a.cwiseMax(S(0));
      continue;
    }
    // The unit's position in the whole batch (layer l, row r, column b0 L + j) picks its draw, in
    // SplitMix64's counter form: state = key + position * gamma.
    const Eigen::Index L = w - layers_[l].span();
    const std::uint64_t base = key ^ (0x632BE59BD9B4E019ull * (l + 1));
    const std::uint64_t first = std::uint64_t(Eigen::Index(ch.b0) * L * a.rows());
    S* v = a.data();
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      std::uint64_t state = base + (first + std::uint64_t(i)) * 0x9E3779B97F4A7C15ull;
      const bool kept = (splitmix64(state) >> 11) < threshold_;
      v[i] = (kept && v[i] > S(0)) ? v[i] * scale_ : S(0);
    }
  }
  const auto& top = ch.work.back().out;
  const Eigen::Map<const RowMat<S>> Wh(p + off_wh_, spec_.head_size, top.rows());
  auto y = y_.middleCols(Eigen::Index(ch.b0) * output_length(widths_[0]), top.cols());
  set_product_plus_bias<S>(y, Wh, top, Eigen::Map<const Vec<S>>(p + off_bh_, spec_.head_size));
}

template <class S>
void ConvNet<S>::backward(const Eigen::Ref<const Mat<S>>& dY) {
  if (B_ == 0) throw std::logic_error("ConvNet::backward before forward");
  if (dY.rows() != y_.rows() || dY.cols() != y_.cols())
    throw std::invalid_argument("ConvNet::backward: dY must be head_size x (B*L) of the forward");
  const int n = int(chunks_.size());
  if (n == 1) {
    backward_chunk(dY, chunks_[0], grads_.data());
    return;
  }
#pragma omp parallel for num_threads(n) schedule(static, 1)
  for (int c = 0; c < n; ++c) {
    chunks_[c].grads.setZero(grads_.size());
    backward_chunk(dY, chunks_[c], chunks_[c].grads.data());
  }
  for (const auto& c : chunks_) grads_ += c.grads;  // a fixed order: reproducible per thread count
}

template <class S>
void ConvNet<S>::backward_chunk(const Eigen::Ref<const Mat<S>>& dY, Chunk& ch, S* g) {
  const S* p = params_.data();
  const auto& top = ch.work.back().out;
  const auto dYc = dY.middleCols(Eigen::Index(ch.b0) * output_length(widths_[0]), top.cols());
  const Eigen::Map<const RowMat<S>> Wh(p + off_wh_, spec_.head_size, top.rows());
  add_product<S>(Eigen::Map<RowMat<S>>(g + off_wh_, spec_.head_size, top.rows()), dYc,
                 top.transpose());
  Eigen::Map<Vec<S>>(g + off_bh_, spec_.head_size) += dYc.rowwise().sum();
  const std::size_t n = layers_.size();
  ch.dact[n - 1].resize(top.rows(), top.cols());
  set_product<S>(ch.dact[n - 1], Wh.transpose(), dYc);
  for (std::size_t l = n; l-- > 0;) {
    // Through dropout and ReLU: an activation is positive exactly where the unit was kept and its
    // input positive, and there its derivative is the dropout scale (0 at 0, as PyTorch's ReLU).
    // Branch-free (the ReLU pattern is unpredictable): multiply by the 0/1 indicator.
    auto& d = ch.dact[l];
    d.array() *= (ch.work[l].out.array() > S(0)).template cast<S>() * scale_;
    layers_[l].backward(g, d, widths_[l], ch.nb, l > 0 ? &ch.dact[l - 1] : nullptr, ch.work[l]);
  }
}

template <class S>
void ConvNet<S>::reset_stream() {
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    ring_[l].setZero();
    newest_[l] = ring_[l].cols() - 1;
    filled_[l] = 0;
  }
}

template <class S>
const Vec<S>* ConvNet<S>::push(const S* raw) {
  if (!input_normalizer.empty() && input_normalizer.size() != spec_.input_channels)
    throw std::logic_error("ConvNet::push: the input normalizer does not match input_channels");
  const S* p = params_.data();
  // Layer l's newest input goes into its ring; once the ring is full the layer yields a column,
  // which is the next layer's newest input.
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    auto& ring = ring_[l];
    const int R = int(ring.cols());
    newest_[l] = (newest_[l] + 1) % R;
    if (l == 0) {
      for (int i = 0; i < spec_.input_channels; ++i)
        ring(i, newest_[0]) = input_normalizer.empty()
                                  ? raw[i]
                                  : (raw[i] - input_normalizer.mean[i]) / input_normalizer.std[i];
    } else {
      ring.col(newest_[l]) = sout_[l - 1];
    }
    if (filled_[l] < R) ++filled_[l];
    if (filled_[l] < R) return nullptr;
    layers_[l].column(p, ring, newest_[l], gather_[l], sout_[l]);
    sout_[l] = sout_[l].cwiseMax(S(0));
  }
  const auto& top = sout_.back();
  const Eigen::Map<const RowMat<S>> Wh(p + off_wh_, spec_.head_size, top.size());
  head_out_.noalias() = Wh * top;
  head_out_ += Eigen::Map<const Vec<S>>(p + off_bh_, spec_.head_size);
  return &head_out_;
}

template class ConvNet<float>;
template class ConvNet<double>;

}  // namespace dkf::learn
