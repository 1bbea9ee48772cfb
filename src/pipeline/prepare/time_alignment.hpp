#pragma once
// Time alignment of the gyro against the rest of the data. KITTI's OXTS gyro rates lag the unit's
// own attitude by about 55-60 ms (data/kitti/extract_100hz/NOTES-consistency.md, item 2);
// integrating them as tagged turns every heading change into a transient heading error.
#include <vector>

#include "common/imu_sample.hpp"
#include "common/nav_state.hpp"

namespace dkf::pipeline {

/// Returns the records with the gyro re-timed: a gyro that lags its time tag by lag_s (its value at
/// tag t is the rate at t - lag_s) gets the value recorded at t + lag_s, interpolated linearly.
/// Rate records only; records whose t + lag_s falls outside the data keep their own value. imu must
/// increase in time.
std::vector<ImuSample> shift_gyro(const std::vector<ImuSample>& imu, double lag_s);

struct LagEstimate {
  double lag_s = 0.0;        ///< the lag with the smallest residual
  double rms_at_zero = 0.0;  ///< RMS gyro-minus-reference rate residual at zero lag, rad/s
  double rms_at_best = 0.0;  ///< ... at the best lag
};

/// Estimates the gyro lag against a reference attitude by a grid search over [-max_lag_s,
/// max_lag_s]: the body rate implied by consecutive reference attitudes against the re-timed gyro.
LagEstimate estimate_gyro_lag(const std::vector<ImuSample>& imu,
                              const std::vector<NavState>& reference, double max_lag_s = 0.2,
                              double step_s = 0.005);

}  // namespace dkf::pipeline
