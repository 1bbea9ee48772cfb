#pragma once
// Drives the EKF through a data set one IMU epoch at a time: screened IMU records in, GNSS fixes
// applied at their epochs unless an outage hides them, data gaps bridged, numerical health checked.
// Copyable, so an outage study can branch the filter at any epoch.
#include <memory>
#include <vector>

#include "common/imu_sample.hpp"
#include "filter/ekf.hpp"
#include "filter/epoch_record.hpp"
#include "filter/modelling_step.hpp"
#include "filter/outages.hpp"
#include "filter/rts_smoother.hpp"
#include "ins/increments.hpp"

namespace dkf::filter {

struct RunOptions {
  EkfOptions ekf;
  OutageSchedule outages;
  /// A step between IMU records longer than this is a data gap: it is not integrated.
  double max_imu_gap_s = 0.25;
  /// Across a gap of rate data the IMU is interpolated linearly between the records on both sides
  /// (at the median sample interval) and the covariance grows as if an unknown acceleration and an
  /// unknown angular rate of these standard deviations acted during it. Increment data (whose
  /// missing increments cannot be interpolated) move on at the last velocity with the same growth.
  double gap_accel_sigma_mps2 = 1.0;
  double gap_rate_sigma_radps = 0.02;
  /// Drop runs of exactly collinear IMU records as synthetic (a resampler's interpolation across a
  /// dropout, as in KITTI's sync folders). Off by default: error-free simulated data is exactly
  /// collinear too.
  bool drop_interpolated_imu = false;
  /// Gyro lag behind its time tags, s (see ins/time_alignment.hpp); applied by make_runner.
  double gyro_lag_s = 0.0;
  /// Interval used to sub-step an interpolated gap (the data's median interval; set by
  /// make_runner).
  double nominal_dt_s = 0.01;
  /// Also update with the fix's velocity when it has one (the paper uses positions only, Eq. A3).
  bool gnss_velocity = false;
  /// Use the modelling step's prediction as the prior also when GNSS is available (the E step of
  /// the paper's expectation-maximisation, Eq. 22); otherwise only during outages.
  bool model_prior_with_gnss = false;
  /// Non-holonomic constraint (zero lateral and vertical body velocity) every nhc_interval_s, also
  /// during outages, with this standard deviation (m/s); 0 turns it off. For road vehicles whose
  /// IMU axes are the vehicle's.
  double nhc_sigma_mps = 0.0;
  double nhc_interval_s = 0.1;
  /// A fix is applied at the first IMU epoch at or after its time, if within this tolerance.
  double gnss_time_tolerance_s = 0.02;
  /// Log every update event for the RTS smoother (filter/rts_smoother.hpp); costs a 15x15 product
  /// per IMU epoch and three 15x15 matrices per event, so it is off except for training runs.
  bool record_smoother_nodes = false;
};

struct GapEvent {
  double t_s;
  double length_s;
};

struct RunStats {
  std::size_t epochs = 0;
  std::size_t gnss_due = 0;
  std::size_t gnss_used = 0;
  std::size_t gnss_rejected = 0;
  std::size_t gnss_hidden = 0;  ///< by simulated outages
  std::size_t gnss_stale =
      0;  ///< fixes with no IMU epoch within the tolerance after them (inside data gaps)
  std::vector<GapEvent> gaps;
};

class FilterRunner {
 public:
  /// imu must be strictly increasing in time (see screen_imu_times); gnss in time order. The filter
  /// starts at imu.front() with the given initial state.
  FilterRunner(std::shared_ptr<const std::vector<ImuSample>> imu,
               std::shared_ptr<const std::vector<GnssFix>> gnss, const NavState& initial,
               const RunOptions& options);
  FilterRunner(const FilterRunner& other);
  FilterRunner& operator=(const FilterRunner& other);
  FilterRunner(FilterRunner&&) = default;
  FilterRunner& operator=(FilterRunner&&) = default;

  bool done() const { return k_ >= imu_->size(); }
  /// Time of the next record to be processed (of the last one when done).
  double next_time() const { return (*imu_)[std::min(k_, imu_->size() - 1)].t_s; }
  /// Processes the next IMU record. Throws NumericalError naming the epoch if the solution stops
  /// being finite.
  const EpochRecord& step();
  const EpochRecord& last() const { return rec_; }

  void set_outages(const OutageSchedule& s) { opt_.outages = s; }
  void set_model_prior_with_gnss(bool on) { opt_.model_prior_with_gnss = on; }
  void set_modelling_step(std::unique_ptr<ModellingStep> m) { model_ = std::move(m); }
  ModellingStep* modelling_step() { return model_.get(); }
  const RunOptions& options() const { return opt_; }
  const RunStats& stats() const { return stats_; }
  /// The update events so far (empty unless RunOptions::record_smoother_nodes).
  const std::vector<SmootherNode>& smoother_nodes() const { return nodes_; }
  Ekf& ekf() { return ekf_; }
  const Ekf& ekf() const { return ekf_; }

 private:
  void bridge_gap(const ImuSample& prev, const ImuSample& s, double dt);
  void inflate_for_gap(double dt);
  void check_health() const;
  /// Starts / completes a smoother node around one update event.
  void begin_node();
  void end_node(bool gnss);

  std::shared_ptr<const std::vector<ImuSample>> imu_;
  std::shared_ptr<const std::vector<GnssFix>> gnss_;
  RunOptions opt_;
  Ekf ekf_;
  ins::IncrementBuilder builder_;
  std::unique_ptr<ModellingStep> model_;
  std::size_t k_ = 0;  ///< next IMU record
  std::size_t j_ = 0;  ///< next GNSS fix
  double last_nhc_t_ = -1e300;
  EpochRecord rec_;
  RunStats stats_;
  std::vector<SmootherNode> nodes_;
  SmootherNode pending_;
};

}  // namespace dkf::filter
