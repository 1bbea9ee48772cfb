#pragma once
// Runs the project's error-state EKF on a simulated data set and scores it against the exact truth:
// estimation errors, their normalised squares (NEES) against the filter's own covariance, and
// position errors at the end of GNSS outages. This is what the simulator is for: real data have no
// exact truth. It lives in eval/, not sim/: the simulator makes data and knows no filter.
#include <vector>

#include "common/dataset.hpp"
#include "filter/ekf.hpp"
#include "sim/gnss_sim.hpp"
#include "sim/imu_errors.hpp"
#include "sim/rng.hpp"

namespace dkf::eval {

/// The filter model that matches the simulator's white noise and Gauss-Markov terms exactly.
filter::ImuErrorModel matching_filter_model(const sim::ImuErrorSpec& spec);

/// Estimate minus truth, in the filter's error convention (filter/error_state.hpp):
/// dp in NED metres, dv in m/s, dtheta with C_hat = (I - [dtheta x]) C.
struct NavError {
  Eigen::Vector3d dp_m, dv_mps, dtheta_rad;
};
NavError nav_error(const NavState& estimate, const NavState& truth);

struct FilterScore {
  std::vector<double> t_s;
  std::vector<NavError> error;
  std::vector<Eigen::Vector3d> nees;  ///< (position, velocity, attitude), 3 degrees of freedom each
  std::vector<double> nis_gnss;       ///< of every GNSS position update, 3 degrees of freedom
};

/// The EKF as the consistency checks run it: every fix used (no innovation gate: a gate would cut
/// the tails the NEES and NIS statistics measure), the product's other defaults.
inline filter::EkfOptions every_fix_ekf() {
  filter::EkfOptions o;
  o.innovation_gate_chi2 = 0.0;
  return o;
}

struct FilterCheckOptions {
  filter::EkfOptions ekf = every_fix_ekf();
  double score_every_s = 1.0;
  std::vector<sim::Outage>
      withheld;  ///< GNSS fixes in these intervals are not used (on top of the data's own gaps)
};

/// Runs the EKF from `initial` (at the reference's first epoch) over the data set; GNSS fixes are
/// used at the IMU epoch they fall on, followed by a feedback. Scores at every score_every_s of the
/// reference.
FilterScore run_filter_check(const Dataset& data, const NavState& initial,
                             const FilterCheckOptions& options);

/// The truth perturbed by a draw from the filter's initial covariance (what a consistent
/// initialisation is).
NavState perturbed_initial_state(const NavState& truth, const filter::InitialSigmas& sigmas,
                                 sim::Rng& rng);

/// Two-sided chi-square bounds for the average of n_runs NEES values of dof degrees of freedom at a
/// confidence (e.g. 0.95): chi2_inv((1 -+ c) / 2, n dof) / n, Wilson-Hilferty approximation
/// (accurate to better than 0.5 % for n dof >= 30).
struct Band {
  double lo, hi;
};
Band averaged_nees_band(int dof, int n_runs, double confidence);

/// Horizontal and 3-D position error at the end of each outage of a list, for one data set.
struct OutageCheck {
  double start_s, duration_s;
  Eigen::Vector3d dp_end_m;  ///< NED, estimate minus truth, at the last epoch of the outage
  Eigen::Matrix3d P_pos_m2;  ///< the filter's position covariance at that epoch
};
std::vector<OutageCheck> run_outage_check(const Dataset& data, const NavState& initial,
                                          const filter::EkfOptions& ekf,
                                          const std::vector<sim::Outage>& outages);

}  // namespace dkf::eval
