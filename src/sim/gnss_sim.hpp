#pragma once
// GNSS position fixes from the truth: the antenna (lever arm l_b from the IMU, body frame) at the
// fix epochs, plus white noise of the stated sigma per NED axis, none during outages. The antenna
// offset and the noise are mapped to latitude, longitude and height with the radii of curvature at
// the IMU, the same curvilinear linearisation the filter's measurement model uses (error ~ (|l| /
// R)^2, far below a mm).
#include <cstdint>
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::sim {

struct Outage {
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct GnssSpec {
  bool enabled = true;
  double rate_hz = 1.0;
  Eigen::Vector3d sigma_ned_m = Eigen::Vector3d(0.5, 0.5, 1.0);
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
  std::vector<Outage> outages;  ///< no fix in [start, start + duration)
  /// A correlated error added to the white noise: a first-order Gauss-Markov process per NED axis
  /// with this steady-state sigma and time constant (what filter::GnssCorrelatedError models);
  /// sigma 0: none. It starts from its steady state and runs through outages.
  Eigen::Vector3d gm_sigma_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d gm_tau_s = Eigen::Vector3d::Constant(10.0);
};

/// True if t lies in one of the outages.
bool in_outage(const std::vector<Outage>& outages, double t_s);

/// Fixes at the truth epochs that fall on the GNSS rate's grid (t = k / rate_hz, within 1 us), from
/// t = 0.
std::vector<GnssFix> simulate_gnss(const std::vector<NavState>& truth, const GnssSpec& spec,
                                   std::uint64_t seed);

}  // namespace dkf::sim
