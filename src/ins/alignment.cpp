#include "ins/alignment.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "geodesy/wgs84.hpp"

namespace dkf::ins {

namespace {

/// NED displacement (m) from fix a to fix b, on the local radii of a.
Vector3d ned_between(const GnssFix& a, const GnssFix& b) {
  const geodesy::Radii R = geodesy::radii(a.lat_rad);
  return Vector3d((b.lat_rad - a.lat_rad) * (R.R_M_m + a.h_m),
                  wrap_pi(b.lon_rad - a.lon_rad) * (R.R_N_m + a.h_m) * std::cos(a.lat_rad),
                  -(b.h_m - a.h_m));
}

/// C_vn of a road vehicle moving along v_n: yaw = course, pitch = track pitch, no roll.
Matrix3d track_frame(const Vector3d& v_n) {
  const double vh = std::hypot(v_n.x(), v_n.y());
  return dcm_from_euler(Vector3d(0.0, std::atan2(-v_n.z(), vh), std::atan2(v_n.y(), v_n.x())));
}

double course(const Vector3d& v_n) {
  return std::atan2(v_n.y(), v_n.x());
}
double speed(const Vector3d& v_n) {
  return std::hypot(v_n.x(), v_n.y());
}

/// The epochs whose neighbours are valid and fast: the central differences there are meaningful.
bool usable(const GnssKinematics& k, std::size_t i, double min_speed) {
  return i > 0 && i + 1 < k.t_s.size() && k.valid[i] && k.valid[i - 1] && k.valid[i + 1] &&
         speed(k.v_n[i - 1]) > min_speed && speed(k.v_n[i]) > min_speed &&
         speed(k.v_n[i + 1]) > min_speed;
}

}  // namespace

GnssKinematics gnss_kinematics(const std::vector<GnssFix>& gnss, double max_step_s) {
  GnssKinematics k;
  const std::size_t n = gnss.size();
  k.t_s.resize(n);
  k.v_n.assign(n, Vector3d::Zero());
  k.a_n.assign(n, Vector3d::Zero());
  k.valid.assign(n, false);
  const bool own_velocity = n > 0 && std::all_of(gnss.begin(), gnss.end(),
                                                 [](const GnssFix& f) { return f.has_velocity(); });
  std::vector<bool> v_ok(n, own_velocity);
  for (std::size_t i = 0; i < n; ++i) {
    k.t_s[i] = gnss[i].t_s;
    if (own_velocity) k.v_n[i] = gnss[i].v_n;
  }
  auto close = [&](std::size_t i) {
    return i > 0 && i + 1 < n && gnss[i].t_s - gnss[i - 1].t_s <= max_step_s &&
           gnss[i + 1].t_s - gnss[i].t_s <= max_step_s && gnss[i + 1].t_s > gnss[i - 1].t_s;
  };
  if (!own_velocity)
    for (std::size_t i = 1; i + 1 < n; ++i) {
      if (!close(i)) continue;
      k.v_n[i] = ned_between(gnss[i - 1], gnss[i + 1]) / (gnss[i + 1].t_s - gnss[i - 1].t_s);
      v_ok[i] = true;
    }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!close(i) || !v_ok[i - 1] || !v_ok[i] || !v_ok[i + 1]) continue;
    k.a_n[i] = (k.v_n[i + 1] - k.v_n[i - 1]) / (gnss[i + 1].t_s - gnss[i - 1].t_s);
    k.valid[i] = true;
  }
  return k;
}

ImuIntegral::ImuIntegral(const std::vector<ImuSample>& imu) {
  t_.reserve(imu.size());
  iw_.reserve(imu.size());
  if_.reserve(imu.size());
  Vector3d w = Vector3d::Zero(), f = Vector3d::Zero();
  for (std::size_t k = 0; k < imu.size(); ++k) {
    const ImuSample& s = imu[k];
    if (k > 0) {
      const double dt = s.t_s - imu[k - 1].t_s;
      if (!(dt > 0.0)) continue;  // duplicates and backward steps add nothing
      if (s.kind == ImuSample::Kind::kIncrement) {
        w += s.gyro_b;
        f += s.accel_b;
      } else {
        w += 0.5 * (s.gyro_b + imu[k - 1].gyro_b) * dt;
        f += 0.5 * (s.accel_b + imu[k - 1].accel_b) * dt;
      }
    }
    t_.push_back(s.t_s);
    iw_.push_back(w);
    if_.push_back(f);
  }
}

void ImuIntegral::at(double t, Vector3d& w, Vector3d& f) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t j = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - t_.begin(), 1));
  const std::size_t i = j - 1, k = std::min(j, t_.size() - 1);
  const double u = k > i ? (t - t_[i]) / (t_[k] - t_[i]) : 0.0;
  w = iw_[i] + u * (iw_[k] - iw_[i]);
  f = if_[i] + u * (if_[k] - if_[i]);
}

bool ImuIntegral::mean(double a, double b, Vector3d& omega_b, Vector3d& f_b) const {
  if (t_.size() < 2 || !(b > a) || a < t_.front() || b > t_.back()) return false;
  Vector3d wa, fa, wb, fb;
  at(a, wa, fa);
  at(b, wb, fb);
  omega_b = (wb - wa) / (b - a);
  f_b = (fb - fa) / (b - a);
  return true;
}

std::optional<StaticInterval> initial_static_interval(const std::vector<ImuSample>& imu,
                                                      const GnssKinematics& kin,
                                                      double max_speed_mps, double min_length_s,
                                                      double margin_s) {
  if (imu.size() < 2 || kin.t_s.empty()) return std::nullopt;
  // GNSS speeds of the fixes (velocity from differences exists at interior fixes only).
  double t_move = kin.t_s.back();
  for (std::size_t i = 1; i < kin.t_s.size(); ++i)
    if (kin.v_n[i].norm() > max_speed_mps) {
      t_move = kin.t_s[i - 1];
      break;
    }
  StaticInterval s;
  s.t_begin_s = std::max(imu.front().t_s, kin.t_s.front());
  s.t_end_s = t_move - margin_s;
  if (s.t_end_s - s.t_begin_s < min_length_s) return std::nullopt;
  const ImuIntegral I(imu);
  if (!I.mean(s.t_begin_s, s.t_end_s, s.mean_omega_b, s.mean_f_b)) return std::nullopt;
  return s;
}

Eigen::Vector2d level_from_specific_force(const Vector3d& f_b) {
  // At rest f_b = C_nb (0, 0, -g): f = g (sin(pitch), -sin(roll) cos(pitch), -cos(roll)
  // cos(pitch)).
  return Eigen::Vector2d(std::atan2(-f_b.y(), -f_b.z()),
                         std::atan2(f_b.x(), std::hypot(f_b.y(), f_b.z())));
}

MountingEstimate estimate_mounting(const std::vector<ImuSample>& imu, const GnssKinematics& kin,
                                   const MountingOptions& opt) {
  const ImuIntegral I(imu);
  Matrix3d B = Matrix3d::Zero();  // attitude profile matrix, sum of w r b^T
  struct Pair {
    Vector3d f_v, f_b, w_v, w_b;
  };
  std::vector<Pair> pairs;
  const double wf = 1.0 / (opt.sigma_f_mps2 * opt.sigma_f_mps2);
  const double ww = 1.0 / (opt.sigma_w_radps * opt.sigma_w_radps);
  for (std::size_t i = 0; i < kin.t_s.size(); ++i) {
    if (!usable(kin, i, opt.min_speed_mps)) continue;
    Pair p;
    if (!I.mean(kin.t_s[i - 1] - opt.imu_time_offset_s, kin.t_s[i + 1] - opt.imu_time_offset_s,
                p.w_b, p.f_b))
      continue;
    p.w_b -= opt.gyro_bias_b;
    const Matrix3d C_vn = track_frame(kin.v_n[i]);
    // Gravity of a mid-latitude site is close enough for a rotation fit (the magnitude cancels).
    const Vector3d g_n(0.0, 0.0, 9.80);
    p.f_v = C_vn.transpose() * (kin.a_n[i] - g_n);
    const double yaw_rate = wrap_pi(course(kin.v_n[i + 1]) - course(kin.v_n[i - 1])) /
                            (kin.t_s[i + 1] - kin.t_s[i - 1]);
    p.w_v = C_vn.transpose() * Vector3d(0.0, 0.0, yaw_rate);
    B += wf * p.f_v * p.f_b.transpose() + ww * p.w_v * p.w_b.transpose();
    pairs.push_back(p);
  }
  if (pairs.size() < 20)
    throw InputError(fmt::format(
        "mounting estimation: only {} GNSS epochs faster than {} m/s with IMU data around them "
        "(need 20): the vehicle must drive, and IMU and GNSS times must overlap",
        pairs.size(), opt.min_speed_mps));
  const Eigen::JacobiSVD<Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double d = svd.matrixU().determinant() * svd.matrixV().determinant();
  MountingEstimate m;
  m.C_bv = svd.matrixU() * Eigen::Vector3d(1.0, 1.0, d).asDiagonal() * svd.matrixV().transpose();
  m.rpy_rad = euler_from_dcm(m.C_bv);
  m.epochs = pairs.size();
  double sf = 0.0, sw = 0.0;
  for (const Pair& p : pairs) {
    sf += (p.f_v - m.C_bv * p.f_b).squaredNorm();
    sw += (p.w_v - m.C_bv * p.w_b).squaredNorm();
  }
  m.rms_f_mps2 = std::sqrt(sf / static_cast<double>(pairs.size()));
  m.rms_w_radps = std::sqrt(sw / static_cast<double>(pairs.size()));
  return m;
}

TimeOffsetEstimate estimate_imu_time_offset(const std::vector<ImuSample>& imu,
                                            const GnssKinematics& kin, const Matrix3d& C_bv,
                                            double max_s, double step_s, double min_speed_mps) {
  const ImuIntegral I(imu);
  std::vector<std::size_t> epochs;
  for (std::size_t i = 0; i < kin.t_s.size(); ++i)
    if (usable(kin, i, min_speed_mps) && kin.t_s[i - 1] - max_s > imu.front().t_s &&
        kin.t_s[i + 1] + max_s < imu.back().t_s)
      epochs.push_back(i);
  if (epochs.size() < 20)
    throw InputError(fmt::format(
        "IMU time-offset estimation: only {} moving GNSS epochs overlap the IMU data (need 20)",
        epochs.size()));
  auto rms = [&](double offset) {
    double s = 0.0;
    for (std::size_t i : epochs) {
      Vector3d w, f;
      I.mean(kin.t_s[i - 1] - offset, kin.t_s[i + 1] - offset, w, f);
      const double yaw_rate = wrap_pi(course(kin.v_n[i + 1]) - course(kin.v_n[i - 1])) /
                              (kin.t_s[i + 1] - kin.t_s[i - 1]);
      const Vector3d w_v = C_bv * w;
      // The turn rate about the local vertical, resolved in the vehicle frame.
      const Vector3d w_track = track_frame(kin.v_n[i]).transpose() * Vector3d(0, 0, yaw_rate);
      s += (w_v - w_track).squaredNorm();
    }
    return std::sqrt(s / static_cast<double>(epochs.size()));
  };
  TimeOffsetEstimate e;
  e.epochs = epochs.size();
  e.rms_at_zero_radps = rms(0.0);
  e.rms_at_best_radps = e.rms_at_zero_radps;
  const int n = static_cast<int>(std::floor(max_s / step_s));
  for (int k = -n; k <= n; ++k) {
    const double r = rms(k * step_s);
    if (r < e.rms_at_best_radps) {
      e.rms_at_best_radps = r;
      e.offset_s = k * step_s;
    }
  }
  return e;
}

std::vector<ImuSample> to_vehicle_frame(const std::vector<ImuSample>& imu, const Matrix3d& C_bv,
                                        double offset_s) {
  std::vector<ImuSample> out = imu;
  for (ImuSample& s : out) {
    s.t_s += offset_s;
    s.gyro_b = C_bv * s.gyro_b;
    s.accel_b = C_bv * s.accel_b;
  }
  return out;
}

Alignment align_on_track(const std::vector<ImuSample>& imu_v, const std::vector<GnssFix>& gnss,
                         const GnssKinematics& kin, const Vector3d& lever_arm_b_m,
                         double min_speed_mps) {
  Alignment a;
  a.rest = initial_static_interval(imu_v, kin);
  if (a.rest) a.bias.b_gyro_b = a.rest->mean_omega_b;
  const double t_after = a.rest ? a.rest->t_end_s : -1e300;
  for (std::size_t i = 0; i < kin.t_s.size(); ++i) {
    if (kin.t_s[i] < t_after || !kin.valid[i] || speed(kin.v_n[i]) <= min_speed_mps) continue;
    if (kin.t_s[i] < imu_v.front().t_s || kin.t_s[i] > imu_v.back().t_s) continue;
    NavState& s = a.state;
    s.t_s = kin.t_s[i];
    const Matrix3d C_bn = track_frame(kin.v_n[i]);
    s.q_bn = Quaterniond(C_bn).normalized();
    s.v_n = kin.v_n[i];
    // The fix is the antenna's; the state is the IMU's.
    const Vector3d l_n = C_bn * lever_arm_b_m;
    const geodesy::Radii R = geodesy::radii(gnss[i].lat_rad);
    s.lat_rad = gnss[i].lat_rad - l_n.x() / (R.R_M_m + gnss[i].h_m);
    s.lon_rad = gnss[i].lon_rad - l_n.y() / ((R.R_N_m + gnss[i].h_m) * std::cos(gnss[i].lat_rad));
    s.h_m = gnss[i].h_m + l_n.z();
    return a;
  }
  throw InputError(fmt::format(
      "alignment: the GNSS track never moves faster than {} m/s inside the IMU data: no heading",
      min_speed_mps));
}

}  // namespace dkf::ins
