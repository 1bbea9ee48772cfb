#pragma once
// What one run of the pipeline gives (pipeline/run.hpp), and the run over an in-memory data set
// with every epoch kept: the run with the configured outages (the navigation solution a user gets)
// and, optionally, the outage study against the reference.
#include <functional>
#include <memory>
#include <vector>

#include "common/dataset.hpp"
#include "eval/odometry.hpp"
#include "eval/outage_study.hpp"
#include "eval/study_plan.hpp"
#include "filter/epoch_record.hpp"
#include "filter/rts_smoother.hpp"
#include "filter/time_screen.hpp"
#include "pipeline/options.hpp"

namespace dkf::pipeline {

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
  std::vector<eval::OutageResult> study;
  std::vector<eval::OutageSummary> study_summary;
  double run_seconds = 0.0;  ///< wall time of the main run (no output)
  /// The KITTI odometry relative error of the run against the reference (when it has attitude).
  std::optional<eval::OdometryEvaluation> odometry;
  /// The main run's update events for the RTS smoother (Options::filter.record_smoother_nodes).
  std::vector<filter::SmootherNode> smoother_nodes;
};

/// The IMU's rate from the median interval between increasing records (0 with fewer than two).
double imu_rate_hz(const Dataset& ds);

/// The IMU records the filter is fed: time-screened (filter/time_screen.hpp), the gyro re-timed by
/// opt.prepare.gyro_lag_s, and those before an alignment's start dropped.
std::vector<ImuSample> prepare_imu(const Dataset& ds, const Options& opt,
                                   filter::TimeReport& report);

/// pipeline::run over ds, its epochs and their errors kept in the result. make_step (may be empty):
/// the modelling step attached to the run and the study's branches (the deep EKF); empty: the EKF.
/// make_motion (may be empty): the motion source (learned measurements) replacing the fixed
/// non-holonomic constraint.
JobResult run_in_memory(const Dataset& ds, const Options& opt, const eval::StudyPlan& plan,
                        const StepFactory& make_step = {}, const MotionFactory& make_motion = {});

}  // namespace dkf::pipeline
