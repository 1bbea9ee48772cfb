#include "learn/sequence_model.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "learn/gemm.hpp"

namespace dkf::learn {

namespace {
// Portable uniform draws: std::uniform_real_distribution differs between standard libraries, and
// a seed must give the same model everywhere.
double uniform01(std::mt19937_64& rng) {
  return double(rng() >> 11) * 0x1.0p-53;
}
}  // namespace

template <class S>
SequenceModel<S>::SequenceModel(const ModelSpec& spec, std::uint64_t seed) : spec_(spec) {
  spec_.validate();
  Eigen::Index off = 0;
  int in = spec_.input_size;
  for (std::size_t l = 0; l < spec_.hidden_sizes.size(); ++l) {
    const int h = spec_.hidden_sizes[l];
    layers_.emplace_back(spec_.cell, in, h, off);
    layers_.back().append_slots(slots_, "rnn.", int(l));
    off += RecurrentLayer<S>::parameter_count(spec_.cell, in, h);
    in = h;
  }
  off_wout_ = off;
  off_bout_ = off + Eigen::Index(spec_.head_size()) * in;
  slots_.push_back({"linear.weight", off_wout_, spec_.head_size(), in});
  slots_.push_back({"linear.bias", off_bout_, spec_.head_size(), 1});
  params_.setZero(off_bout_ + spec_.head_size());
  grads_.setZero(params_.size());
  work_.resize(layers_.size());
  swork_.resize(layers_.size());
  init_parameters(seed);
  reset_state();
}

template <class S>
void SequenceModel<S>::init_parameters(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (const auto& s : slots_) {
    const bool head = s.name.rfind("linear.", 0) == 0;
    const Eigen::Index fan = head ? slots_[slots_.size() - 2].cols : 0;
    int hidden = 0;
    if (!head) hidden = int(s.rows / gate_count(spec_.cell));
    const double k = 1.0 / std::sqrt(double(head ? fan : hidden));
    for (Eigen::Index i = 0; i < s.size(); ++i)
      params_[s.offset + i] = S((2.0 * uniform01(rng) - 1.0) * k);
  }
}

template <class S>
const ParamSlot& SequenceModel<S>::slot(std::string_view name) const {
  for (const auto& s : slots_)
    if (s.name == name) return s;
  throw std::out_of_range("no parameter named " + std::string(name));
}

template <class S>
RowMatMap<S> SequenceModel<S>::parameter(std::string_view name) {
  const auto& s = slot(name);
  return RowMatMap<S>(params_.data() + s.offset, s.rows, s.cols);
}

template <class S>
RecurrentState<S> SequenceModel<S>::zero_state(int B) const {
  RecurrentState<S> st;
  for (const auto& l : layers_) {
    st.h.push_back(Mat<S>::Zero(l.hidden_size(), B));
    st.c.push_back(Mat<S>::Zero(l.hidden_size(), B));
  }
  return st;
}

template <class S>
const Mat<S>& SequenceModel<S>::forward(const Eigen::Ref<const Mat<S>>& X, int T, int B,
                                        const RecurrentState<S>* initial) {
  if (X.rows() != spec_.input_size || X.cols() != Eigen::Index(T) * B)
    throw std::invalid_argument("SequenceModel::forward: input must be input_size x (T*B)");
  if (initial) {
    bool ok = initial->h.size() == layers_.size() && initial->c.size() == layers_.size();
    for (std::size_t l = 0; ok && l < layers_.size(); ++l)
      ok = initial->h[l].rows() == layers_[l].hidden_size() && initial->h[l].cols() == B &&
           initial->c[l].rows() == layers_[l].hidden_size() && initial->c[l].cols() == B;
    if (!ok)
      throw std::invalid_argument("SequenceModel::forward: initial state of the wrong shape");
  } else {
    if (zeros_.h.empty() || zeros_.h[0].cols() != B) zeros_ = zero_state(B);
    initial = &zeros_;
  }
  x_ = X;
  const S* p = params_.data();
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const auto& in = l == 0 ? x_ : work_[l - 1].h;
    const Eigen::Index TB = Eigen::Index(T) * B;
    if (l == 0)
      layers_[l].forward(p, x_, T, B, initial->h[l], initial->c[l], work_[l]);
    else
      layers_[l].forward(p, in.rightCols(TB), T, B, initial->h[l], initial->c[l], work_[l]);
  }
  final_.h.resize(layers_.size());
  final_.c.resize(layers_.size());
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    final_.h[l] = work_[l].h.rightCols(B);
    if (spec_.cell == CellType::Lstm)
      final_.c[l] = work_[l].c.rightCols(B);
    else
      final_.c[l].setZero(layers_[l].hidden_size(), B);
  }
  const auto& top = work_.back().h;
  const Eigen::Index n =
      spec_.output_mode == OutputMode::Sequence ? Eigen::Index(T) * B : Eigen::Index(B);
  const Eigen::Map<const RowMat<S>> W(p + off_wout_, spec_.head_size(), top.rows());
  const Eigen::Map<const Vec<S>> b(p + off_bout_, spec_.head_size());
  y_.resize(spec_.head_size(), n);
  set_product<S>(y_, W, top.rightCols(n));  // Eq. 21, linear: the targets are not bounded
  y_.colwise() += b;
  return y_;
}

namespace {
constexpr double half_log_2pi = 0.91893853320467274178;

template <class S>
void check_targets(const Mat<S>& y, const Eigen::Ref<const Mat<S>>& t, int o) {
  if (t.rows() != o || t.cols() != y.cols())
    throw std::invalid_argument("SequenceModel: targets must be output_size x output columns");
}
}  // namespace

template <class S>
S SequenceModel<S>::loss(const Eigen::Ref<const Mat<S>>& t) const {
  const int o = spec_.output_size;
  check_targets(y_, t, o);
  const double n = double(t.size());
  if (spec_.loss == LossType::Mse) return S((y_ - t).squaredNorm() / n);
  const auto mu = y_.topRows(o).array();
  const auto ls = y_.bottomRows(o).array();
  const auto e = (t.array() - mu) * (-ls).exp();
  return S((ls + S(0.5) * e.square()).sum() / n + half_log_2pi);
}

template <class S>
S SequenceModel<S>::backward(const Eigen::Ref<const Mat<S>>& t) {
  const int o = spec_.output_size;
  const S L = loss(t);
  const S inv_n = S(1) / S(t.size());
  dy_.resize(y_.rows(), y_.cols());
  if (spec_.loss == LossType::Mse) {
    dy_ = (y_ - t) * (S(2) * inv_n);
  } else {
    const auto mu = y_.topRows(o).array();
    const auto ls = y_.bottomRows(o).array();
    const auto iv = (S(-2) * ls).exp();
    dy_.topRows(o) = (mu - t.array()) * iv * inv_n;
    dy_.bottomRows(o) = (S(1) - (t.array() - mu).square() * iv) * inv_n;
  }
  const S* p = params_.data();
  S* g = grads_.data();
  const auto& top = work_.back().h;
  const int T = work_.back().T, B = work_.back().B;
  const Eigen::Index TB = Eigen::Index(T) * B, n = y_.cols();
  const Eigen::Map<const RowMat<S>> W(p + off_wout_, spec_.head_size(), top.rows());
  RowMatMap<S> gW(g + off_wout_, spec_.head_size(), top.rows());
  VecMap<S> gb(g + off_bout_, spec_.head_size());
  add_product<S>(gW, dy_, top.rightCols(n).transpose());
  gb += dy_.rowwise().sum();
  // One gradient buffer per layer, so that every buffer keeps its shape from batch to batch.
  dh_.resize(layers_.size());
  auto& dtop = dh_.back();
  dtop.resize(top.rows(), TB);
  if (n == TB) {
    set_product<S>(dtop, W.transpose(), dy_);
  } else {
    dtop.leftCols(TB - n).setZero();
    set_product<S>(dtop.rightCols(n), W.transpose(), dy_);
  }
  for (std::size_t l = layers_.size(); l-- > 0;) {
    if (l == 0) {
      layers_[l].backward(p, g, x_, dh_[l], nullptr, work_[l]);
    } else {
      dh_[l - 1].resize(layers_[l].input_size(), TB);
      layers_[l].backward(p, g, work_[l - 1].h.rightCols(TB), dh_[l], &dh_[l - 1], work_[l]);
    }
  }
  return L;
}

template <class S>
void SequenceModel<S>::head_to_raw(Eigen::Ref<Mat<S>> y) const {
  const int o = spec_.output_size;
  if (spec_.loss == LossType::GaussianNll) y.bottomRows(o) = y.bottomRows(o).array().exp();
  if (output_normalizer.empty()) return;
  output_normalizer.denormalize(y.topRows(o));
  if (spec_.loss == LossType::GaussianNll)
    y.bottomRows(o) = y.bottomRows(o).array().colwise() * output_normalizer.std.array();
}

template <class S>
Mat<S> SequenceModel<S>::predict(const Eigen::Ref<const Mat<S>>& X, int T, int B) {
  Mat<S> xn = X;
  input_normalizer.normalize(xn);
  Mat<S> y = forward(xn, T, B);
  head_to_raw(y);
  return y;
}

template <class S>
void SequenceModel<S>::reset_state() {
  stream_ = zero_state(1);
  sx_.setZero(spec_.input_size, 1);
  sy_.setZero(spec_.head_size(), 1);
  sout_.setZero(spec_.head_size());
}

template <class S>
void SequenceModel<S>::set_stream_state(const RecurrentState<S>& s) {
  if (s.h.size() != layers_.size() || s.c.size() != layers_.size())
    throw std::invalid_argument("SequenceModel::set_stream_state: wrong number of layers");
  for (std::size_t l = 0; l < layers_.size(); ++l)
    if (s.h[l].rows() != layers_[l].hidden_size() || s.h[l].cols() != 1 ||
        s.c[l].rows() != layers_[l].hidden_size() || s.c[l].cols() != 1)
      throw std::invalid_argument("SequenceModel::set_stream_state: wrong state size");
  stream_ = s;
}

template <class S>
const Vec<S>& SequenceModel<S>::step(const Eigen::Ref<const Vec<S>>& x) {
  if (x.size() != spec_.input_size)
    throw std::invalid_argument("SequenceModel::step: input has the wrong size");
  sx_.col(0) = x;
  if (!input_normalizer.empty())
    sx_.col(0) = (x - input_normalizer.mean).cwiseQuotient(input_normalizer.std);
  const S* p = params_.data();
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    auto& w = swork_[l];
    if (l == 0)
      layers_[l].forward(p, sx_, 1, 1, stream_.h[l], stream_.c[l], w);
    else
      layers_[l].forward(p, swork_[l - 1].h.col(1), 1, 1, stream_.h[l], stream_.c[l], w);
    stream_.h[l] = w.h.col(1);
    if (spec_.cell == CellType::Lstm) stream_.c[l] = w.c.col(1);
  }
  const Eigen::Map<const RowMat<S>> W(p + off_wout_, spec_.head_size(),
                                      layers_.back().hidden_size());
  const Eigen::Map<const Vec<S>> b(p + off_bout_, spec_.head_size());
  sy_.noalias() = W * swork_.back().h.col(1);
  sy_ += b;
  head_to_raw(sy_);
  sout_ = sy_.col(0);
  return sout_;
}

template class SequenceModel<float>;
template class SequenceModel<double>;

}  // namespace dkf::learn
