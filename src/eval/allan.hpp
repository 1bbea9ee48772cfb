#pragma once
// Overlapping Allan variance of an inertial sensor's static record, and the noise terms read off it
// (IEEE Std 952-1997, Annex C: Eq. C.9 for the estimator, Table C.2 and Figure C.10 for the terms).
//
// With theta_k the sum of the first k increments (for a gyro, the angle), tau0 the sample interval
// and tau = m tau0, the overlapping estimator is
//   sigma^2(tau) = 1 / (2 tau^2 (N - 2m)) sum_{k=0}^{N-2m-1} (theta_{k+2m} - 2 theta_{k+m} +
//   theta_k)^2.
// The terms, in the units of the rate (rad/s or m/s^2) with tau in s:
//   white noise N (ARW / VRW):     sigma(tau) = N / sqrt(tau)        read at tau = 1 s on the slope
//   -1/2 line bias instability B:            sigma(tau) = 0.664 B              at the flat minimum
//   rate random walk K:            sigma(tau) = K sqrt(tau / 3)      read at tau = 3 s on the slope
//   +1/2 line
#include <cstddef>
#include <span>
#include <vector>

namespace dkf::eval {

struct AllanPoint {
  double tau_s = 0.0;
  double adev = 0.0;      ///< Allan deviation, in the unit of increment / s
  std::size_t terms = 0;  ///< number of squared differences averaged (N - 2m)
  std::size_t m = 0;      ///< cluster size
};

/// Overlapping Allan deviation of one axis given as increments (angle or velocity per sample
/// interval, tau0_s apart). For sampled rates, pass rate * tau0. Cluster sizes m are spaced
/// points_per_decade per decade from 1 to (N - 1) / 2. The record's mean is removed first, which
/// leaves sigma unchanged and keeps the sums small (a gyro sees the earth rate, an accelerometer
/// gravity).
std::vector<AllanPoint> overlapping_allan_deviation(std::span<const double> increments,
                                                    double tau0_s, int points_per_decade = 10);

struct AllanFit {
  // Joint least-squares fit of sigma^2(tau) = N^2 / tau + (0.664 B)^2 + K^2 tau / 3 (the sum of the
  // terms' Allan variances, IEEE 952 Eq. C.2 with the quantisation and drift terms left out),
  // weighted by the estimator's equivalent degrees of freedom: unbiased when the terms overlap.
  double white = 0.0;             ///< N, unit/s * sqrt(s) (rad/sqrt(s), m/s/sqrt(s))
  double bias_instability = 0.0;  ///< B, unit/s
  double rate_random_walk = 0.0;  ///< K, unit/s/sqrt(s)
  // The graphical readings of IEEE 952 Fig. C.10, which are biased where a neighbouring term is not
  // negligible: N from the -1/2 line over tau <= white_tau_max_s read at 1 s; B = minimum / 0.664.
  double white_slope = 0.0;
  double bias_instability_min = 0.0;
  double bias_instability_tau_s = 0.0;  ///< where the minimum is
};

/// Uses the points whose cluster count (N - 2m) / m is at least min_clusters (fewer give a sigma
/// known to worse than about 1 / sqrt(2 min_clusters)), and tau <= fit_tau_max_s when that is
/// positive (beyond the band a model term describes, e.g. past the correlation times of a real
/// bias).
AllanFit fit_allan(const std::vector<AllanPoint>& curve, double white_tau_max_s = 1.0,
                   double min_clusters = 10.0, double fit_tau_max_s = 0.0);

}  // namespace dkf::eval
