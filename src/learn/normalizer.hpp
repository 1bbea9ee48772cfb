#pragma once
// Per-feature standardisation. Fit on the training data only, then stored with the model so that
// inference applies exactly the same transform.
#include "learn/types.hpp"

namespace dkf::learn {

template <class S>
struct Normalizer {
  Vec<S> mean;  ///< empty: identity
  Vec<S> std;

  bool empty() const { return mean.size() == 0; }
  Eigen::Index size() const { return mean.size(); }
  /// data: features x samples. A feature with (near) zero spread gets std 1, so it passes unscaled.
  void fit(const Eigen::Ref<const Mat<S>>& data);
  void set_identity(Eigen::Index features);
  /// In place, columns are samples.
  void normalize(Eigen::Ref<Mat<S>> data) const;
  void denormalize(Eigen::Ref<Mat<S>> data) const;
};

template <class S>
void Normalizer<S>::fit(const Eigen::Ref<const Mat<S>>& data) {
  const Eigen::Index n = data.cols();
  // Accumulate in double: float sums over millions of samples lose the low digits.
  const Mat<double> d = data.template cast<double>();
  Vec<double> m = n > 0 ? Vec<double>(d.rowwise().mean()) : Vec<double>::Zero(d.rows());
  Vec<double> v = n > 0
                      ? Vec<double>((d.colwise() - m).array().square().rowwise().sum() / double(n))
                      : Vec<double>::Ones(d.rows());
  mean = m.cast<S>();
  std = v.cwiseSqrt().cast<S>();
  for (Eigen::Index i = 0; i < std.size(); ++i)
    if (!(std[i] > S(1e-12) * (S(1) + std::abs(mean[i])))) std[i] = S(1);
}

template <class S>
void Normalizer<S>::set_identity(Eigen::Index features) {
  mean = Vec<S>::Zero(features);
  std = Vec<S>::Ones(features);
}

template <class S>
void Normalizer<S>::normalize(Eigen::Ref<Mat<S>> data) const {
  if (empty()) return;
  data = (data.colwise() - mean).array().colwise() / std.array();
}

template <class S>
void Normalizer<S>::denormalize(Eigen::Ref<Mat<S>> data) const {
  if (empty()) return;
  data = (data.array().colwise() * std.array()).matrix().colwise() + mean;
}

}  // namespace dkf::learn
