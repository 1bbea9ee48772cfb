#pragma once
// Consistency of a filter's measurement model, from its normalised innovation squared (NIS,
// y^T S^-1 y): for a consistent filter the NIS of an m-row update is chi-square with m degrees of
// freedom, so its mean is m and 95 % of the values lie inside the two-sided band below
// (Bar-Shalom, Li & Kirubarajan 2001, section 5.4). Too large a mean: the filter trusts its
// prediction or the measurement more than the data allow.
#include <algorithm>
#include <cstddef>

namespace dkf::filter {

/// The two-sided 95 % band of a chi-square variable with 3 degrees of freedom (its 2.5 % and
/// 97.5 % quantiles).
inline constexpr double kChi2Dof3Lo95 = 0.2158;
inline constexpr double kChi2Dof3Hi95 = 9.3484;

/// Running NIS statistics of 3-row updates (GNSS position or velocity); a plain value.
struct InnovationStats {
  std::size_t count = 0;
  double sum_nis = 0.0;
  double max_nis = 0.0;
  std::size_t outside_95 = 0;  ///< outside [kChi2Dof3Lo95, kChi2Dof3Hi95]

  void add(double nis) {
    ++count;
    sum_nis += nis;
    max_nis = std::max(max_nis, nis);
    if (nis < kChi2Dof3Lo95 || nis > kChi2Dof3Hi95) ++outside_95;
  }
  double mean() const { return count ? sum_nis / static_cast<double>(count) : 0.0; }
  /// Mean NIS over its expected value (3): 1 for a consistent filter.
  double mean_ratio() const { return mean() / 3.0; }
  double share_outside_95() const {
    return count ? static_cast<double>(outside_95) / static_cast<double>(count) : 0.0;
  }
};

}  // namespace dkf::filter
