#pragma once
// Recursive least squares with exponential forgetting (the exponentially weighted RLS of Haykin,
// Adaptive Filter Theory, chapter on RLS): y = theta^T x + e, fitted causally with old samples
// down-weighted by lambda per update, in O(n^2) per update and fixed memory. P is the inverse of
// the forgetting-weighted information matrix; with white residuals of variance r, the parameters'
// covariance is r P.
#include <Eigen/Core>
#include <cmath>

namespace dkf::motion {

template <int N>
class RecursiveLeastSquares {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;

  /// p0: the initial P's diagonal (a weak prior at theta = 0); p_max: the bound on trace(P) that
  /// stops the wind-up of forgetting while the features do not excite some direction.
  RecursiveLeastSquares(double p0, double p_max) : p_max_(p_max), P_(Mat::Identity() * p0) {}

  double predict(const Vec& x) const { return theta_.dot(x); }
  /// x^T P x: how far x lies outside what the fit has seen (its prediction variance over r).
  double leverage(const Vec& x) const { return x.dot(P_ * x); }

  /// One sample, the older ones weighted down by lambda in (0, 1]; returns the a-priori residual
  /// y - theta^T x.
  double update(const Vec& x, double y, double lambda) {
    const double e = y - predict(x);
    const Vec Px = P_ * x;
    const double denom = lambda + x.dot(Px);
    const Vec k = Px / denom;
    theta_ += k * e;
    P_ = (P_ - k * Px.transpose()) / lambda;
    P_ = 0.5 * (P_ + P_.transpose());
    const double tr = P_.trace();
    if (tr > p_max_) P_ *= p_max_ / tr;
    ++updates_;
    return e;
  }

  const Vec& theta() const { return theta_; }
  const Mat& P() const { return P_; }
  long updates() const { return updates_; }

 private:
  double p_max_;
  Vec theta_ = Vec::Zero();
  Mat P_;
  long updates_ = 0;
};

}  // namespace dkf::motion
