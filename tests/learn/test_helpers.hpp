#pragma once
#include <cmath>
#include <random>

#include "learn/trainer.hpp"

namespace dkf::learn::testing {

template <class S>
Mat<S> random_matrix(Eigen::Index r, Eigen::Index c, std::uint64_t seed, double scale = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, scale);
  Mat<S> m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = S(n(rng));
  return m;
}

/// A small, learnable sequence task: the target is a smoothed, delayed copy of the input sum.
template <class S>
void toy_task(int n, int T, std::uint64_t seed, SequenceSet<S>& in, SequenceSet<S>& out) {
  in.length = out.length = T;
  in.data = random_matrix<S>(2, Eigen::Index(n) * T, seed);
  out.data.resize(1, in.data.cols());
  for (int s = 0; s < n; ++s) {
    double acc = 0;
    for (int t = 0; t < T; ++t) {
      const Eigen::Index c = Eigen::Index(s) * T + t;
      acc = 0.7 * acc + 0.3 * double(in.data(0, c) - in.data(1, c));
      out.data(0, c) = S(3.0 + 2.0 * acc);
    }
  }
}

}  // namespace dkf::learn::testing
