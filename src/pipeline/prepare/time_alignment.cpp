#include "pipeline/prepare/time_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dkf::pipeline {

namespace {
// Gyro value recorded at time t (linear interpolation), or false outside the data.
bool gyro_at(const std::vector<ImuSample>& imu, double t, Eigen::Vector3d& out) {
  if (imu.empty() || t < imu.front().t_s || t > imu.back().t_s) return false;
  auto it = std::lower_bound(imu.begin(), imu.end(), t,
                             [](const ImuSample& s, double v) { return s.t_s < v; });
  if (it == imu.begin()) {
    out = it->gyro_b;
    return true;
  }
  const ImuSample& b = *it;
  const ImuSample& a = *(it - 1);
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  out = (1.0 - w) * a.gyro_b + w * b.gyro_b;
  return true;
}
}  // namespace

std::vector<ImuSample> shift_gyro(const std::vector<ImuSample>& imu, double lag_s) {
  std::vector<ImuSample> out = imu;
  if (lag_s == 0.0) return out;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    if (imu[i].kind != ImuSample::Kind::kRate) continue;
    Eigen::Vector3d w;
    if (gyro_at(imu, imu[i].t_s + lag_s, w)) out[i].gyro_b = w;
  }
  return out;
}

LagEstimate estimate_gyro_lag(const std::vector<ImuSample>& imu, const std::vector<NavState>& ref,
                              double max_lag_s, double step_s) {
  // Reference body rate at the midpoint of consecutive reference records (earth rate, 7e-5 rad/s,
  // is below the resolution this needs and is left in).
  std::vector<double> t_mid;
  std::vector<Eigen::Vector3d> w_ref;
  for (std::size_t k = 1; k < ref.size(); ++k) {
    const double dt = ref[k].t_s - ref[k - 1].t_s;
    if (!(dt > 0.0) || dt > 0.2) continue;
    const Quaterniond dq = ref[k - 1].q_bn.conjugate() * ref[k].q_bn;
    t_mid.push_back(0.5 * (ref[k].t_s + ref[k - 1].t_s));
    w_ref.push_back(rotvec_from_quat(dq) / dt);
  }
  LagEstimate best;
  double best_cost = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(std::lround(max_lag_s / step_s));
  for (int i = -n; i <= n; ++i) {
    const double lag = i * step_s;
    double cost = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < t_mid.size(); ++k) {
      Eigen::Vector3d w;
      if (!gyro_at(imu, t_mid[k] + lag, w)) continue;
      cost += (w - w_ref[k]).squaredNorm();
      ++count;
    }
    if (count == 0) continue;
    const double rms = std::sqrt(cost / static_cast<double>(count));
    if (i == 0) best.rms_at_zero = rms;
    if (rms < best_cost) {
      best_cost = rms;
      best.lag_s = lag;
      best.rms_at_best = rms;
    }
  }
  return best;
}

}  // namespace dkf::pipeline
