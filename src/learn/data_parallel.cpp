#include "learn/data_parallel.hpp"

#include <stdexcept>

namespace dkf::learn {

template <class S>
DataParallel<S>::DataParallel(SequenceModel<S>& model, int shards) : model_(model) {
  if (shards < 1) shards = 1;
  for (int s = 0; s < shards; ++s) replicas_.emplace_back(model.spec());
  xs_.resize(shards);
  ys_.resize(shards);
  carry_.resize(shards);
  losses_.resize(shards);
  first_.resize(shards);
  count_.resize(shards);
}

template <class S>
void DataParallel<S>::forward(const Eigen::Ref<const Mat<S>>& X, int T, int B, bool carry) {
  const int n = shards();
  if (B < n) throw std::invalid_argument("DataParallel: fewer sequences than shards");
  if (carry && B != B_) throw std::invalid_argument("DataParallel: carried state, new batch size");
  T_ = T, B_ = B;
  for (int s = 0; s < n; ++s) {
    first_[s] = int(std::int64_t(B) * s / n);
    count_[s] = int(std::int64_t(B) * (s + 1) / n) - first_[s];
  }
#pragma omp parallel for num_threads(n) schedule(static, 1)
  for (int s = 0; s < n; ++s) {
    auto& r = replicas_[s];
    r.parameters() = model_.parameters();
    const int b0 = first_[s], bs = count_[s];
    xs_[s].resize(X.rows(), Eigen::Index(T) * bs);
    for (int t = 0; t < T; ++t)
      xs_[s].middleCols(Eigen::Index(t) * bs, bs) = X.middleCols(Eigen::Index(t) * B + b0, bs);
    r.forward(xs_[s], T, bs, carry ? &carry_[s] : nullptr);
    carry_[s] = r.final_state();
  }
}

template <class S>
S DataParallel<S>::backward(const Eigen::Ref<const Mat<S>>& Y) {
  const int n = shards(), T = Y.cols() == Eigen::Index(T_) * B_ ? T_ : 1;
#pragma omp parallel for num_threads(n) schedule(static, 1)
  for (int s = 0; s < n; ++s) {
    auto& r = replicas_[s];
    const int b0 = first_[s], bs = count_[s];
    ys_[s].resize(Y.rows(), Eigen::Index(T) * bs);
    for (int t = 0; t < T; ++t)
      ys_[s].middleCols(Eigen::Index(t) * bs, bs) = Y.middleCols(Eigen::Index(t) * B_ + b0, bs);
    r.zero_grad();
    losses_[s] = r.backward(ys_[s]);
  }
  // Each shard's loss is a mean over its share; weight by the share, in a fixed order.
  S loss = 0;
  for (int s = 0; s < n; ++s) {
    const S w = S(count_[s]) / S(B_);
    model_.gradients() += w * replicas_[s].gradients();
    loss += w * losses_[s];
  }
  return loss;
}

template class DataParallel<float>;
template class DataParallel<double>;

}  // namespace dkf::learn
