#pragma once
// The streaming filter: IMU records and GNSS fixes are pushed in as they arrive, and each IMU
// record closes one epoch whose result is returned (and handed to the sink, when one is set). A fix
// is applied at the first IMU epoch at or after its time, within a tolerance; older ones are stale.
// Data gaps are bridged, vehicle-motion pseudo-measurements (motion_source.hpp) and the deep
// filter's modelling step (modelling_step.hpp) plug in, and numerical health is checked.
//
// A Filter is a plain value: its members copy themselves (plug-ins are cloned), so a copy taken at
// any epoch continues exactly as the original would; the outage study branches this way.
#include <array>
#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include "common/imu_sample.hpp"
#include "filter/cloned.hpp"
#include "filter/ekf.hpp"
#include "filter/epoch_record.hpp"
#include "filter/gnss_noise_adapter.hpp"
#include "filter/innovation_stats.hpp"
#include "filter/modelling_step.hpp"
#include "filter/motion_source.hpp"
#include "filter/outages.hpp"
#include "filter/rts_smoother.hpp"
#include "ins/increments.hpp"

namespace dkf::filter {

/// IMU white noise for navigation without GNSS: once the last accepted GNSS position fix is older
/// than after_s, the covariance is propagated with these angle and velocity random walks instead of
/// EkfOptions::imu's, and with those again from the first accepted fix on. The white noise of a
/// data sheet describes the sensor over the fraction of a second between fixes; errors the 15
/// states leave out (scale factor, misalignment, vibration, temperature: Groves 2013, Principles
/// of GNSS, Inertial, and Multisensor Integrated Navigation Systems, 2nd ed.: section 4.4 for the
/// sensor errors, chapter 14 for system noise increased to cover unmodelled states) show only over
/// longer free-inertial horizons. Without measurements inside the outage the propagated state does
/// not depend on Q: only the gains of in-outage updates (the non-holonomic constraint) and the
/// covariance GNSS resumes with change (docs/gnss-integrity.md, section 6).
struct UnaidedImuNoise {
  double after_s = 0.0;             ///< 0: off
  double arw_rad_per_sqrt_s = 0.0;  ///< 0: EkfOptions::imu's
  double vrw_mps_per_sqrt_s = 0.0;  ///< 0: EkfOptions::imu's
  bool enabled() const { return after_s > 0.0; }
};

struct FilterOptions {
  EkfOptions ekf;
  /// Off by default.
  UnaidedImuNoise unaided_imu;
  OutageSchedule outages;
  /// A step between IMU records longer than this is a data gap: it is not integrated.
  double max_imu_gap_s = 0.25;
  /// Across a gap of rate data the IMU is interpolated linearly between the records on both sides
  /// (at gap_substep_s) and the covariance grows as if an unknown acceleration and an unknown
  /// angular rate of these standard deviations acted during it. Increment data (whose missing
  /// increments cannot be interpolated) move on at the last velocity with the same growth.
  double gap_accel_sigma_mps2 = 1.0;
  double gap_rate_sigma_radps = 0.02;
  /// Interval used to sub-step an interpolated gap (the data's median interval).
  double gap_substep_s = 0.01;
  /// Also update with the fix's velocity when it has one (the paper uses positions only, Eq. A3).
  bool gnss_velocity = false;
  /// Use the modelling step's prediction as the prior also when GNSS is available (the E step of
  /// the paper's expectation-maximisation, Eq. 22); otherwise only during outages.
  bool model_prior_with_gnss = false;
  /// Non-holonomic constraint (zero lateral and vertical body velocity) every motion_interval_s,
  /// also during outages, with this standard deviation (m/s); 0 turns it off. For road vehicles
  /// whose IMU axes are the vehicle's. A motion source set on the filter replaces it.
  double nhc_sigma_mps = 0.0;
  /// false: the motion pseudo-measurements (the constraint, a learned speed; not a stop's zero
  /// velocity) correct velocity, attitude and biases but not the position (a consider update,
  /// Ekf::update_vehicle_velocity). Their errors are correlated over seconds, and the position
  /// corrections they make through the velocity-position covariance can accumulate them
  /// (docs/motion.md).
  bool motion_corrects_position = true;
  /// false: nor do they correct the heading (the yaw error and the z gyro bias): only GNSS moves it
  /// (filter/consider_states.hpp). Their lateral velocity observes the yaw only through the
  /// vehicle's turns and with the constraint's own correlated errors (docs/motion.md).
  bool motion_corrects_heading = true;
  /// Cadence of the motion pseudo-measurements (the fixed constraint or a motion source), s.
  double motion_interval_s = 0.1;
  /// A fix is applied at the first IMU epoch at or after its time, if within this tolerance.
  double gnss_time_tolerance_s = 0.02;
  /// Re-acquisition behind the innovation gate (EkfOptions::innovation_gate_chi2). A fix the gate
  /// rejects is applied after all (its position variances widened by the squared innovation first)
  /// when the last gnss_reacquire_fixes rejected fixes tell that the INS drifted rather than GNSS
  /// jumped, by either test:
  ///  - drift: each lies within gnss_reacquire_spread_m + gnss_reacquire_drift_mps * (time since
  ///    the last accepted fix) of the last accepted fix's innovation: the innovation grew as a
  ///    drifting INS makes it grow, where a jump or a step in GNSS moves it at once;
  ///  - lock-out: every fix has been rejected for gnss_reacquire_after_s (after a long outage whose
  ///    covariance is too small for the drift, or a fault the drift test let in, such as a slow
  ///    ramp, whose end then looks like a step).
  /// Without it a covariance too small for the data (correlated GNSS errors, an optimistic IMU
  /// model) locks GNSS out and the solution diverges. 0 / 0: the test is off; on by default.
  double gnss_reacquire_after_s = 10.0;
  double gnss_reacquire_drift_mps = 0.5;
  /// Down-weighting between the gate and a hard limit (a robust, Huber-type update instead of a
  /// hard cut: Chang 2014, "Robust Kalman filtering based on Mahalanobis distance as outlier
  /// judging criterion", J. Geodesy 88): a position fix whose NIS exceeds the gate but not this is
  /// applied with its R scaled by the factor that brings its NIS down to the gate, so it pulls the
  /// solution by no more than a fix on the gate would; above this, or while a run of rejected fixes
  /// lasts (a step, a jump's aftermath), it is rejected as before. Why:
  /// KITTI's OXTS fixes wander in episodes of 0.3-1 m (docs/gnss-integrity.md, section 1), genuine
  /// but beyond a white R; a hard gate drops them, the INS departs from what the following fixes
  /// say, and the outages that start then begin further off. 0: off (every fix beyond the gate is
  /// rejected). On by default below a NIS of 100 (a 10-sigma innovation; KITTI's OXTS episodes
  /// reach 0.3-1 m against an S of about 0.1 m; docs/gnss-integrity.md, section 9).
  double gnss_downweight_below_chi2 = 100.0;
  int gnss_reacquire_fixes = 3;
  double gnss_reacquire_spread_m = 1.0;
  /// GNSS noise adapted from the innovations (filter/gnss_noise_adapter.hpp), for positions (m)
  /// and velocities (m/s).
  GnssNoiseAdaptation gnss_pos_adapt;
  GnssNoiseAdaptation gnss_vel_adapt{0.0, 2.0, 0.5, 1.0};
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
  std::size_t gnss_reacquired = 0;    ///< fixes applied by re-acquisition after a run of rejections
  std::size_t gnss_downweighted = 0;  ///< beyond the gate, applied with R scaled (counted as used)
  std::size_t gnss_vel_used = 0;
  std::size_t gnss_vel_rejected = 0;
  std::size_t gnss_hidden = 0;  ///< by simulated outages
  /// Fixes with no IMU epoch within the tolerance after them (inside data gaps).
  std::size_t gnss_stale = 0;
  std::size_t motion_updates = 0;  ///< epochs with a motion pseudo-measurement applied
  std::size_t motion_silent = 0;   ///< epochs at which the motion source had nothing (or NaN)
  std::size_t zero_velocity_updates = 0;
  std::size_t motion_speed_rejected = 0;  ///< learned speeds the gate rejected
  /// IMU intervals propagated with the unaided noise (FilterOptions::unaided_imu).
  std::size_t unaided_imu_epochs = 0;
  std::vector<GapEvent> gaps;
  /// NIS of every GNSS update tried (accepted or rejected), before the gate's decision.
  InnovationStats nis_pos, nis_vel;
  /// The position NIS of the fixes within 10 s after GNSS resumed from at least 5 s without a
  /// fix (an outage or a data gap), where a covariance grown by free inertial navigation is tested.
  InnovationStats nis_pos_resumed;
  /// GNSS position updates tried and rejected, by the fix's quality flag (GnssFix::quality, 0-7).
  std::array<std::size_t, 8> gnss_tried_by_quality{}, gnss_rejected_by_quality{};
};

using EpochSink = std::function<void(const EpochRecord&)>;

class Filter {
 public:
  /// Throws InputError when an initial variance is not positive and finite.
  Filter(const NavState& initial, const FilterOptions& options);

  /// Queues a fix (fixes in time order; one older than the last IMU epoch minus the tolerance is
  /// stale when its epoch comes).
  void feed(const GnssFix& fix) { pending_.push_back(fix); }
  /// Processes one IMU record (strictly after the previous one; throws InputError otherwise) and
  /// returns the epoch it closes. Throws NumericalError naming the epoch if the solution stops
  /// being finite.
  const EpochRecord& feed(const ImuSample& s);

  /// Called with every closed epoch (in addition to feed's return value); empty: none.
  void set_sink(EpochSink sink) { sink_ = std::move(sink); }
  void set_outages(const OutageSchedule& s) { opt_.outages = s; }
  void set_model_prior_with_gnss(bool on) { opt_.model_prior_with_gnss = on; }
  void set_modelling_step(std::unique_ptr<ModellingStep> m) { model_ = std::move(m); }
  ModellingStep* modelling_step() { return model_.get(); }
  /// Replaces the fixed non-holonomic constraint; nullptr restores it.
  void set_motion_source(std::unique_ptr<MotionSource> m);
  MotionSource* motion_source() { return motion_.get(); }
  /// For a copy that will be fed no usable fix (an outage-study branch, fed up to its outage's
  /// end): navigate without propagating the covariance (Ekf::set_navigation_only) when nothing
  /// else updates the filter either (no motion measurements, no modelling step, no smoother
  /// nodes). The navigation solution is then bit-for-bit the same; the sigmas stop changing.
  /// Returns whether it took effect.
  bool navigate_without_covariance();

  const FilterOptions& options() const { return opt_; }
  const RunStats& stats() const { return stats_; }
  const EpochRecord& last() const { return rec_; }
  /// Time of the last IMU record fed (none before the first).
  std::optional<double> last_imu_time() const {
    return prev_ ? std::optional<double>(prev_->t_s) : std::nullopt;
  }
  std::size_t pending_fixes() const { return pending_.size(); }
  /// The update events so far (empty unless FilterOptions::record_smoother_nodes).
  const std::vector<SmootherNode>& smoother_nodes() const { return nodes_; }
  Ekf& ekf() { return ekf_; }
  const Ekf& ekf() const { return ekf_; }

 private:
  void bridge_gap(const ImuSample& prev, const ImuSample& s, double dt);
  void inflate_for_gap(double dt);
  void apply_motion(double t_s);
  void apply_gnss(const ImuSample& s);
  /// The position update of one fix with the gate, re-acquisition and noise adaptation.
  UpdateResult update_gnss_position(const GnssFix& fix, double dt_since_fix_s);
  void update_gnss_velocity(const GnssFix& fix);
  bool should_reacquire(double t_s) const;
  /// The IMU white noise for the interval starting at t_s (FilterOptions::unaided_imu).
  void select_imu_noise(double t_s);
  void check_health() const;
  /// Starts / completes a smoother node around one update event.
  void begin_node();
  void end_node(bool gnss);

  FilterOptions opt_;
  Ekf ekf_;
  ins::IncrementBuilder builder_;
  Cloned<ModellingStep> model_;
  Cloned<MotionSource> motion_;
  std::deque<GnssFix> pending_;
  std::optional<ImuSample> prev_;
  std::size_t k_ = 0;  ///< epochs closed
  double last_motion_t_ = -1e300;
  GnssNoiseAdapter pos_noise_, vel_noise_;
  double last_fix_tried_t_ = -1e300;   ///< the last fix given to an update (accepted or not)
  double resumed_t_ = -1e300;          ///< when GNSS last resumed after >= 5 s without a fix
  double rejecting_since_t_ = -1e300;  ///< first fix of the current run of rejections
  double last_accepted_t_ = -1e300;    ///< the last accepted position fix, and its innovation
  Eigen::Vector3d last_accepted_innov_ = Eigen::Vector3d::Zero();
  std::size_t rejected_run_ = 0;  ///< length of that run
  bool unaided_ = false;          ///< the unaided IMU noise is in use
  /// The last rejected position innovations (ring of kReacquireMax), for the consistency test.
  static constexpr int kReacquireMax = 16;
  std::array<Eigen::Vector3d, kReacquireMax> rejected_innov_{};
  EpochRecord rec_;
  RunStats stats_;
  std::vector<SmootherNode> nodes_;
  SmootherNode pending_node_;
  EpochSink sink_;
};

}  // namespace dkf::filter
