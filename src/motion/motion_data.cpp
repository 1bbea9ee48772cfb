#include "motion/motion_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "eval/reference_track.hpp"

namespace dkf::motion {

Channels imu_channels(const ImuSample& s, double dt_s) {
  Channels c;
  if (s.kind == ImuSample::Kind::kRate) {
    c << s.gyro_b, s.accel_b;
  } else {
    c << s.gyro_b / dt_s, s.accel_b / dt_s;
  }
  return c;
}

std::size_t MotionData::records() const {
  std::size_t n = 0;
  for (const auto& s : segments) n += s.y.size();
  return n;
}

std::size_t MotionData::valid_records() const {
  std::size_t n = 0;
  for (const auto& s : segments)
    n += static_cast<std::size_t>(std::count(s.valid.begin(), s.valid.end(), 1));
  return n;
}

MotionData build_motion_data(const Dataset& ds, const std::vector<ImuSample>& imu,
                             const filter::VehicleFrame& vf, const MotionDataOptions& opt) {
  if (!ds.reference_has_velocity || !ds.reference_has_attitude)
    throw InputError(ds.name +
                     ": the motion model learns from a reference with velocity and attitude; "
                     "this data set's reference lacks one of them");
  MotionData out;
  out.name = ds.name;
  if (imu.size() < 2) return out;
  std::vector<double> dts;
  dts.reserve(imu.size());
  for (std::size_t i = 1; i < imu.size(); ++i) dts.push_back(imu[i].t_s - imu[i - 1].t_s);
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  out.median_dt_s = dts[dts.size() / 2];

  const eval::ReferenceTrack ref(ds.reference);
  std::vector<Channels> xs;
  MotionSegment seg;
  auto close = [&]() {
    if (!seg.y.empty()) {
      seg.X.resize(kChannels, static_cast<Eigen::Index>(xs.size()));
      for (std::size_t i = 0; i < xs.size(); ++i)
        seg.X.col(static_cast<Eigen::Index>(i)) = xs[i].cast<float>();
      out.segments.push_back(std::move(seg));
    }
    seg = MotionSegment{};
    xs.clear();
  };
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const double dt = i > 0 ? imu[i].t_s - imu[i - 1].t_s : out.median_dt_s;
    if (i > 0 && dt > opt.max_gap_s) close();
    const Channels c = imu_channels(imu[i], dt > 0.0 ? dt : out.median_dt_s);
    HeadTarget t;
    bool ok = c.allFinite();
    const auto r = ref.at(imu[i].t_s);
    const auto att = opt.attitude_lead_s == 0.0 ? r : ref.at(imu[i].t_s - opt.attitude_lead_s);
    if (r && att && ok) {
      const Eigen::Vector3d omega_b = c.head<3>();
      const Eigen::Vector3d v_v =
          vf.C_bv * (att->C_bn().transpose() * r->v_n + omega_b.cross(vf.lever_b_m));
      t.v_fwd_mps = v_v.x();
      t.v_lat_mps = v_v.y();
      t.v_up_mps = v_v.z();
      t.stationary = r->v_n.norm() < opt.stationary_speed_mps ? 1.0 : 0.0;
    } else {
      ok = false;
    }
    xs.push_back(ok ? c : Channels::Zero());
    seg.y.push_back(t);
    seg.valid.push_back(ok ? 1 : 0);
  }
  close();
  return out;
}

Eigen::Matrix3d estimate_C_bv(const std::vector<const Dataset*>& sets, double min_speed_mps) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const Dataset* ds : sets) {
    if (!ds->reference_has_velocity || !ds->reference_has_attitude) continue;
    for (const NavState& s : ds->reference) {
      const Eigen::Vector3d v_b = s.C_bn().transpose() * s.v_n;
      if (v_b.x() < min_speed_mps) continue;  // forward driving only
      sum += v_b.normalized();
      ++n;
    }
  }
  if (n == 0)
    throw InputError(fmt::format(
        "no reference record faster than {} m/s forward: the vehicle frame cannot be estimated",
        min_speed_mps));
  const Eigen::Vector3d u = sum.normalized();
  // The smallest rotation taking u onto the forward axis (Rodrigues).
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d axis = u.cross(ex);
  const double s = axis.norm(), c = u.dot(ex);
  if (s < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(std::atan2(s, c), axis / s).toRotationMatrix();
}

double estimate_forward_lever_m(const std::vector<LeverDrive>& drives, const Eigen::Matrix3d& C_bv,
                                double min_speed_mps) {
  // Normal equation of the one unknown: d = -sum(v_y w_z - v_z w_y) / sum(w_z^2 + w_y^2).
  double num = 0.0, den = 0.0;
  std::size_t n = 0;
  for (const LeverDrive& d : drives) {
    if (!d.ds->reference_has_velocity || !d.ds->reference_has_attitude || d.imu->size() < 2)
      continue;
    const eval::ReferenceTrack ref(d.ds->reference);
    const std::vector<ImuSample>& imu = *d.imu;
    for (std::size_t i = 1; i < imu.size(); ++i) {
      const double dt = imu[i].t_s - imu[i - 1].t_s;
      if (!(dt > 0.0)) continue;
      const auto r = ref.at(imu[i].t_s);
      if (!r) continue;
      const Eigen::Vector3d v_v = C_bv * (r->C_bn().transpose() * r->v_n);
      const Eigen::Vector3d w_v = C_bv * imu_channels(imu[i], dt).head<3>();
      if (!(v_v.x() > min_speed_mps) || !v_v.allFinite() || !w_v.allFinite()) continue;
      num += v_v.y() * w_v.z() - v_v.z() * w_v.y();
      den += w_v.z() * w_v.z() + w_v.y() * w_v.y();
      ++n;
    }
  }
  if (n == 0 || !(den > 0.0))
    throw InputError(fmt::format(
        "no reference record faster than {} m/s forward with a turn rate: the lever arm of the "
        "vehicle frame cannot be estimated",
        min_speed_mps));
  return -num / den;
}

double estimate_attitude_lead_s(const std::vector<const Dataset*>& sets,
                                const Eigen::Matrix3d& C_bv, double max_s, double step_s,
                                double min_speed_mps) {
  const int n_steps = static_cast<int>(std::lround(max_s / step_s));
  std::vector<double> sum_sq(static_cast<std::size_t>(2 * n_steps + 1), 0.0);
  std::vector<double> lat(sum_sq.size());  // one epoch's lateral velocity at every shift
  std::size_t n = 0;
  for (const Dataset* ds : sets) {
    if (!ds->reference_has_velocity || !ds->reference_has_attitude || ds->reference.empty())
      continue;
    const eval::ReferenceTrack ref(ds->reference);
    const double t0 = ds->reference.front().t_s + max_s, t1 = ds->reference.back().t_s - max_s;
    for (const NavState& s : ds->reference) {
      if (s.t_s < t0 || s.t_s > t1) continue;  // every shift sees the same epochs
      if (!((C_bv * (s.C_bn().transpose() * s.v_n)).x() > min_speed_mps)) continue;
      bool all = true;
      for (int k = -n_steps; k <= n_steps; ++k) {
        const auto a = ref.at(s.t_s - k * step_s);
        if (!a) {
          all = false;
          break;
        }
        lat[static_cast<std::size_t>(k + n_steps)] = (C_bv * (a->C_bn().transpose() * s.v_n)).y();
      }
      if (!all) continue;
      for (std::size_t j = 0; j < lat.size(); ++j) sum_sq[j] += lat[j] * lat[j];
      ++n;
    }
  }
  if (n == 0)
    throw InputError(fmt::format(
        "no reference epoch faster than {} m/s forward: the reference's attitude lead cannot be "
        "estimated",
        min_speed_mps));
  const auto best = std::min_element(sum_sq.begin(), sum_sq.end()) - sum_sq.begin();
  return static_cast<double>(best - n_steps) * step_s;
}

}  // namespace dkf::motion
