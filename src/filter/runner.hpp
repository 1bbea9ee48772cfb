#pragma once
// Drives the streaming Filter through a recorded data set: before each IMU record it feeds the
// GNSS fixes taken by then, as a live system would have received them. Copyable (the compiler's
// copy: the Filter is a value), so an outage study can branch the run at any epoch.
#include <memory>
#include <vector>

#include "common/imu_sample.hpp"
#include "filter/filter.hpp"

namespace dkf::filter {

/// A run over a recorded data set: the filter's options, and how the records are prepared in front
/// of it (eval::make_runner applies these; the filter never sees them).
struct RunOptions : FilterOptions {
  /// Gyro lag behind its time tags, s (see ins/time_alignment.hpp).
  double gyro_lag_s = 0.0;
  /// Drop runs of exactly collinear IMU records as synthetic (a resampler's interpolation across a
  /// dropout, as in KITTI's sync folders). Off by default: error-free simulated data is exactly
  /// collinear too.
  bool drop_interpolated_imu = false;
  /// Dead reckoning: no GNSS fix is fed (the filter starts from the reference and runs on the IMU
  /// and the motion measurements alone).
  bool imu_only = false;
};

class FilterRunner {
 public:
  /// imu must be strictly increasing in time (see screen_imu_times); gnss in time order. The filter
  /// starts at imu.front() with the given initial state.
  FilterRunner(std::shared_ptr<const std::vector<ImuSample>> imu,
               std::shared_ptr<const std::vector<GnssFix>> gnss, const NavState& initial,
               const RunOptions& options);

  bool done() const { return k_ >= imu_->size(); }
  /// Time of the next record to be processed (of the last one when done).
  double next_time() const { return (*imu_)[std::min(k_, imu_->size() - 1)].t_s; }
  /// Feeds the fixes due by the next IMU record, then the record; returns the epoch it closes.
  const EpochRecord& step();
  const EpochRecord& last() const { return filter_.last(); }

  void set_outages(const OutageSchedule& s) { filter_.set_outages(s); }
  void set_model_prior_with_gnss(bool on) { filter_.set_model_prior_with_gnss(on); }
  void set_modelling_step(std::unique_ptr<ModellingStep> m) {
    filter_.set_modelling_step(std::move(m));
  }
  ModellingStep* modelling_step() { return filter_.modelling_step(); }
  void set_motion_source(std::unique_ptr<MotionSource> m) {
    filter_.set_motion_source(std::move(m));
  }
  const FilterOptions& options() const { return filter_.options(); }
  const RunStats& stats() const { return filter_.stats(); }
  const std::vector<SmootherNode>& smoother_nodes() const { return filter_.smoother_nodes(); }
  Filter& filter() { return filter_; }
  const Filter& filter() const { return filter_; }
  Ekf& ekf() { return filter_.ekf(); }
  const Ekf& ekf() const { return filter_.ekf(); }

 private:
  std::shared_ptr<const std::vector<ImuSample>> imu_;
  std::shared_ptr<const std::vector<GnssFix>> gnss_;
  Filter filter_;
  std::size_t k_ = 0;  ///< next IMU record
  std::size_t j_ = 0;  ///< next GNSS fix to feed
};

}  // namespace dkf::filter
