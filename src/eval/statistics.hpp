#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace dkf::eval {

/// Percentile by linear interpolation between order statistics (p in [0, 100]); NaN for no data.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}
inline double median(std::vector<double> v) {
  return percentile(std::move(v), 50.0);
}
inline double mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
/// The sum of squares with one rounding per term (std::fma): the same number whether the values
/// come as a vector or one at a time (RunningRms), whatever the compiler contracts or vectorises.
inline double rms(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0.0;
  for (double x : v) s = std::fma(x, x, s);
  return std::sqrt(s / static_cast<double>(v.size()));
}

/// rms() of a sequence as it comes.
struct RunningRms {
  double sum_sq = 0.0;
  std::size_t n = 0;
  void add(double x) {
    sum_sq = std::fma(x, x, sum_sq);
    ++n;
  }
  double value() const { return n ? std::sqrt(sum_sq / static_cast<double>(n)) : std::nan(""); }
};

}  // namespace dkf::eval
