#include "learn/conv1d.hpp"

#include "learn/gemm.hpp"

namespace dkf::learn {

template <class S>
Conv1dLayer<S>::Conv1dLayer(int in_channels, int out_channels, int kernel, int dilation,
                            Eigen::Index offset)
    : in_(in_channels),
      out_(out_channels),
      k_(kernel),
      d_(dilation),
      off_w_(offset),
      off_b_(offset + Eigen::Index(out_channels) * in_channels * kernel) {}

template <class S>
void Conv1dLayer<S>::append_slots(std::vector<ParamSlot>& slots, const std::string& prefix,
                                  int index) const {
  const std::string p = prefix + std::to_string(index) + ".";
  slots.push_back({p + "weight", off_w_, out_, Eigen::Index(in_) * k_});
  slots.push_back({p + "bias", off_b_, out_, 1});
}

template <class S>
void Conv1dLayer<S>::forward(const S* params, const Eigen::Ref<const Mat<S>>& X, int W, int B,
                             Conv1dWork<S>& w) const {
  const int L = W - span();
  const Eigen::Index n = Eigen::Index(B) * L;
  w.col.resize(Eigen::Index(k_) * in_, n);
  for (int b = 0; b < B; ++b)
    for (int t = 0; t < k_; ++t)
      w.col.block(Eigen::Index(t) * in_, Eigen::Index(b) * L, in_, L) =
          X.block(0, Eigen::Index(b) * W + Eigen::Index(t) * d_, in_, L);
  w.wperm.resize(out_, Eigen::Index(k_) * in_);
  const S* wt = params + off_w_;
  for (int o = 0; o < out_; ++o)
    for (int i = 0; i < in_; ++i)
      for (int t = 0; t < k_; ++t)
        w.wperm(o, Eigen::Index(t) * in_ + i) = wt[(Eigen::Index(o) * in_ + i) * k_ + t];
  w.out.resize(out_, n);
  set_product_plus_bias<S>(w.out, w.wperm, w.col, Eigen::Map<const Vec<S>>(params + off_b_, out_));
}

template <class S>
void Conv1dLayer<S>::backward(S* grads, const Eigen::Ref<const Mat<S>>& dZ, int W, int B,
                              Mat<S>* dX, Conv1dWork<S>& w) const {
  const int L = W - span();
  // dL/dw: one product over every position of every sequence.
  w.dwperm.resize(out_, Eigen::Index(k_) * in_);
  set_product<S>(w.dwperm, dZ, w.col.transpose());
  S* gw = grads + off_w_;
  for (int o = 0; o < out_; ++o)
    for (int i = 0; i < in_; ++i)
      for (int t = 0; t < k_; ++t)
        gw[(Eigen::Index(o) * in_ + i) * k_ + t] += w.dwperm(o, Eigen::Index(t) * in_ + i);
  Eigen::Map<Vec<S>>(grads + off_b_, out_) += dZ.rowwise().sum();
  if (!dX) return;
  w.dcol.resize(Eigen::Index(k_) * in_, Eigen::Index(B) * L);
  set_product<S>(w.dcol, w.wperm.transpose(), dZ);
  // col2im: tap 0 covers the first L columns of each sequence, so it assigns (no separate
  // zeroing pass over dX) and only the last span() columns start from zero.
  dX->resize(in_, Eigen::Index(B) * W);
  for (int b = 0; b < B; ++b) {
    const Eigen::Index x0 = Eigen::Index(b) * W, c0 = Eigen::Index(b) * L;
    dX->block(0, x0, in_, L) = w.dcol.block(0, c0, in_, L);
    dX->block(0, x0 + L, in_, span()).setZero();
    for (int t = 1; t < k_; ++t)
      dX->block(0, x0 + Eigen::Index(t) * d_, in_, L) +=
          w.dcol.block(Eigen::Index(t) * in_, c0, in_, L);
  }
}

template <class S>
void Conv1dLayer<S>::column(const S* params, const Mat<S>& ring, int newest, Vec<S>& gather,
                            Vec<S>& out) const {
  // The ring holds exactly span() + 1 columns, so tap t (input j + t d of the output at j) sits
  // t d columns after the oldest one, which follows the newest.
  const int R = span() + 1;
  for (int t = 0; t < k_; ++t) {
    const int c = (newest + 1 + t * d_) % R;
    for (int i = 0; i < in_; ++i) gather[Eigen::Index(i) * k_ + t] = ring(i, c);
  }
  const Eigen::Map<const RowMat<S>> Wt(params + off_w_, out_, Eigen::Index(in_) * k_);
  out.noalias() = Wt * gather;
  out += Eigen::Map<const Vec<S>>(params + off_b_, out_);
}

template class Conv1dLayer<float>;
template class Conv1dLayer<double>;

}  // namespace dkf::learn
