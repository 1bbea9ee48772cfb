#pragma once
// One complete filter evaluation on a data set: the run with the configured outages (the navigation
// solution a user gets) and, optionally, the outage study against the reference.
#include <functional>
#include <memory>
#include <vector>

#include "common/dataset.hpp"
#include "eval/odometry.hpp"
#include "eval/outage_study.hpp"
#include "eval/study_plan.hpp"
#include "filter/runner.hpp"
#include "filter/time_screen.hpp"

namespace dkf::eval {

struct EpochError {
  bool valid = false;
  Eigen::Vector3d pos_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d att_rad = Eigen::Vector3d::Zero();
};

struct WindowMetric {
  filter::Outage window;
  double horiz_end_m = 0.0, err3d_end_m = 0.0, rmse_horiz_m = 0.0;
};

struct JobResult {
  filter::TimeReport time_report;
  filter::RunStats stats;
  std::vector<filter::EpochRecord> records;
  std::vector<EpochError> errors;  ///< per record, against the reference
  double rmse_horiz_with_gnss_m = 0.0;
  double rmse_3d_with_gnss_m = 0.0;
  std::vector<WindowMetric> configured_outages;
  std::vector<OutageResult> study;
  std::vector<OutageSummary> study_summary;
  double run_seconds = 0.0;  ///< wall time of the main run (no output)
  /// The KITTI odometry relative error of the run against the reference (when it has attitude).
  std::optional<OdometryEvaluation> odometry;
};

/// The initial state: the reference at the first IMU record (KITTI: the first OXTS record).
NavState initial_state(const Dataset& ds, const std::vector<ImuSample>& screened_imu);

/// The IMU's rate from the median interval between increasing records (0 with fewer than two).
double imu_rate_hz(const Dataset& ds);

/// The IMU records the filter is fed: time-screened (filter/time_screen.hpp), the gyro re-timed by
/// opt.gyro_lag_s, and those before an alignment's start dropped.
std::vector<ImuSample> prepare_imu(const Dataset& ds, const filter::RunOptions& opt,
                                   filter::TimeReport& report);

/// A fresh runner on the screened data, starting from initial_state (with no GNSS when
/// opt.imu_only).
filter::FilterRunner make_runner(const Dataset& ds, const filter::RunOptions& opt,
                                 filter::TimeReport& report);

/// make_step (may be empty): the modelling step to attach to every run (the deep EKF); empty: the
/// EKF. make_motion (may be empty): the motion source (learned measurements) replacing the fixed
/// non-holonomic constraint.
JobResult run_ekf_job(
    const Dataset& ds, const filter::RunOptions& opt, const StudyPlan& plan,
    const std::function<std::unique_ptr<filter::ModellingStep>()>& make_step = {},
    const std::function<std::unique_ptr<filter::MotionSource>()>& make_motion = {});

}  // namespace dkf::eval
