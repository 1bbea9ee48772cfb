#include "sim/kinematic_truth.hpp"

#include <array>
#include <cmath>

#include "geodesy/wgs84.hpp"

namespace dkf::sim {

namespace g = dkf::geodesy;

namespace {

struct Position {
  double lat, lon, h;
};

Position position_rate(const Position& p, const Vector3d& v_n) {
  const g::Radii R = g::radii(p.lat);
  return {v_n.x() / (R.R_M_m + p.h), v_n.y() / ((R.R_N_m + p.h) * std::cos(p.lat)), -v_n.z()};
}

/// One classical Runge-Kutta step of the position ODE from t to t + dt.
Position rk4(const KinematicsFn& kin, const Position& p, double t, double dt) {
  auto add = [](const Position& a, const Position& d, double s) {
    return Position{a.lat + s * d.lat, a.lon + s * d.lon, a.h + s * d.h};
  };
  const Position k1 = position_rate(p, kin(t).v_n);
  const Position k2 = position_rate(add(p, k1, 0.5 * dt), kin(t + 0.5 * dt).v_n);
  const Position k3 = position_rate(add(p, k2, 0.5 * dt), kin(t + 0.5 * dt).v_n);
  const Position k4 = position_rate(add(p, k3, dt), kin(t + dt).v_n);
  return {p.lat + dt / 6.0 * (k1.lat + 2.0 * k2.lat + 2.0 * k3.lat + k4.lat),
          p.lon + dt / 6.0 * (k1.lon + 2.0 * k2.lon + 2.0 * k3.lon + k4.lon),
          p.h + dt / 6.0 * (k1.h + 2.0 * k2.h + 2.0 * k3.h + k4.h)};
}

NavState make_state(double t, const Position& p, const Kinematics& k) {
  NavState s;
  s.t_s = t;
  s.lat_rad = p.lat;
  s.lon_rad = p.lon;
  s.h_m = p.h;
  s.v_n = k.v_n;
  s.q_bn = Quaterniond(dcm_from_euler(k.rpy));
  return s;
}

}  // namespace

ImuTruth imu_from_kinematics(double lat_rad, double h_m, const Kinematics& k) {
  const g::Radii R = g::radii(lat_rad);
  const Vector3d w_ie = g::omega_ie_n(lat_rad);
  const Vector3d w_en = g::omega_en_n(lat_rad, h_m, k.v_n, R);
  const Matrix3d C_nb = dcm_from_euler(k.rpy).transpose();
  const double sr = std::sin(k.rpy.x()), cr = std::cos(k.rpy.x());
  const double sp = std::sin(k.rpy.y()), cp = std::cos(k.rpy.y());
  const Vector3d& d = k.rpy_rate;
  // Body rate from Euler-angle rates (Titterton & Weston Eq. 3.52, inverted).
  const Vector3d omega_nb_b(d.x() - d.z() * sp, d.y() * cr + d.z() * sr * cp,
                            -d.y() * sr + d.z() * cr * cp);
  const Vector3d g_n = g::gravity_n(lat_rad, h_m);
  return {omega_nb_b + C_nb * (w_ie + w_en),
          C_nb * (k.a_n - g_n + (2.0 * w_ie + w_en).cross(k.v_n))};
}

TruthRun generate_truth(const KinematicsFn& kin, double lat0_rad, double lon0_rad, double h0_m,
                        double duration_s, double rate_hz) {
  const double dt = 1.0 / rate_hz;
  const auto n = static_cast<std::size_t>(std::llround(duration_s * rate_hz));
  // Gauss-Legendre 3-point nodes and weights on [0, 1].
  const std::array<double, 3> c{0.5 - std::sqrt(15.0) / 10.0, 0.5, 0.5 + std::sqrt(15.0) / 10.0};
  const std::array<double, 3> w{5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

  TruthRun run;
  run.truth.reserve(n + 1);
  run.increments.reserve(n);
  run.rates.reserve(n + 1);
  Position p{lat0_rad, lon0_rad, h0_m};
  auto push_rate = [&](double t, const Position& pos, const Kinematics& k) {
    const ImuTruth imu = imu_from_kinematics(pos.lat, pos.h, k);
    run.rates.push_back({t, ImuSample::Kind::kRate, imu.omega_ib_b, imu.f_b});
  };
  Kinematics k0 = kin(0.0);
  run.truth.push_back(make_state(0.0, p, k0));
  push_rate(0.0, p, k0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t0 = static_cast<double>(i) * dt;
    ImuSample inc{t0 + dt, ImuSample::Kind::kIncrement, Vector3d::Zero(), Vector3d::Zero()};
    double t_prev = t0;
    Position q = p;
    for (int j = 0; j < 3; ++j) {
      const double tj = t0 + c[j] * dt;
      q = rk4(kin, q, t_prev, tj - t_prev);
      t_prev = tj;
      const ImuTruth imu = imu_from_kinematics(q.lat, q.h, kin(tj));
      inc.gyro_b += w[j] * dt * imu.omega_ib_b;
      inc.accel_b += w[j] * dt * imu.f_b;
    }
    p = rk4(kin, q, t_prev, t0 + dt - t_prev);
    const Kinematics k1 = kin(t0 + dt);
    run.truth.push_back(make_state(t0 + dt, p, k1));
    run.increments.push_back(inc);
    push_rate(t0 + dt, p, k1);
  }
  return run;
}

}  // namespace dkf::sim
