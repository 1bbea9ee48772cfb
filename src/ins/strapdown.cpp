#include "ins/strapdown.hpp"

#include "geodesy/wgs84.hpp"

namespace dkf::ins {

namespace g = dkf::geodesy;

void Strapdown::set_state(const NavState& s) {
  prev_.lat_rad += s.lat_rad - cur_.lat_rad;
  prev_.lon_rad += s.lon_rad - cur_.lon_rad;
  prev_.h_m += s.h_m - cur_.h_m;
  prev_.v_n += s.v_n - cur_.v_n;
  cur_ = s;
}

void Strapdown::reset_history() {
  prev_ = cur_;
  have_prev_inc_ = false;
  prev_dt_s_ = 0.0;
}

void Strapdown::propagate(const ImuIncrement& inc) {
  const double dt = inc.dt_s;
  const Vector3d& dth = inc.dtheta_b;
  const Vector3d& dv = inc.dv_b;
  const Vector3d dth_prev = have_prev_inc_ ? prev_inc_.dtheta_b : dth;
  const Vector3d dv_prev = have_prev_inc_ ? prev_inc_.dv_b : dv;

  // Mid-epoch quantities by linear extrapolation from the last two epochs (exact for uniform
  // motion).
  const double ext = prev_dt_s_ > 0.0 ? 0.5 * dt / prev_dt_s_ : 0.0;
  const double lat_mid = cur_.lat_rad + ext * (cur_.lat_rad - prev_.lat_rad);
  const double h_mid = cur_.h_m + ext * (cur_.h_m - prev_.h_m);
  const Vector3d v_mid = cur_.v_n + ext * (cur_.v_n - prev_.v_n);

  // --- Velocity (Shin 2001, Eqs. 2.48-2.52) ---
  // One sine and cosine per latitude (mid-epoch here, interval average below) serve the radii and
  // the rates (geodesy::LatitudeTrig).
  const g::LatitudeTrig trig_mid(lat_mid);
  g::Radii R = g::radii(trig_mid);
  Vector3d w_ie = g::omega_ie_n(trig_mid);
  Vector3d w_en = g::omega_en_n(trig_mid, h_mid, v_mid, R);
  const Vector3d zeta = (w_ie + w_en) * dt;
  // Rotation (0.5 dth x dv, with its second-order term dth x (dth x dv) / 6) and sculling
  // ((dth_prev x dv + dv_prev x dth) / 12) compensation. The second-order rotation term matters in
  // sustained turns: without it a 600 s city drive at 100 Hz ends 1.2 cm off, with it 14 um.
  const Vector3d dv_f_b = dv + 0.5 * dth.cross(dv) + dth.cross(dth.cross(dv)) / 6.0 +
                          (dth_prev.cross(dv) + dv_prev.cross(dth)) / 12.0;
  const Vector3d dv_f_b_n = cur_.C_bn() * dv_f_b;
  const Vector3d dv_f_n = dv_f_b_n - 0.5 * zeta.cross(dv_f_b_n);
  const Vector3d g_n = g::normal_gravity_n(trig_mid, h_mid);
  const Vector3d dv_gcor = (g_n - (2.0 * w_ie + w_en).cross(v_mid)) * dt;
  NavState next = cur_;
  next.t_s = inc.t_s;
  next.v_n = cur_.v_n + dv_f_n + dv_gcor;

  // --- Position (trapezoidal in velocity, radii at the mid-epoch) ---
  next.h_m = cur_.h_m - 0.5 * (cur_.v_n.z() + next.v_n.z()) * dt;
  const double h_avg = 0.5 * (cur_.h_m + next.h_m);
  next.lat_rad = cur_.lat_rad + 0.5 * (cur_.v_n.x() + next.v_n.x()) / (R.R_M_m + h_avg) * dt;
  const double lat_avg = 0.5 * (cur_.lat_rad + next.lat_rad);
  const g::LatitudeTrig trig_avg(lat_avg);
  R = g::radii(trig_avg);
  next.lon_rad = cur_.lon_rad +
                 0.5 * (cur_.v_n.y() + next.v_n.y()) / ((R.R_N_m + h_avg) * trig_avg.cos_lat) * dt;

  // --- Attitude (Shin 2001, Eqs. 2.56-2.63) ---
  const Vector3d v_avg = 0.5 * (cur_.v_n + next.v_n);
  w_ie = g::omega_ie_n(trig_avg);
  w_en = g::omega_en_n(trig_avg, h_avg, v_avg, R);
  const Vector3d phi_b = dth + dth_prev.cross(dth) / 12.0;  // coning compensation
  const Quaterniond q_bb = quat_from_rotvec(phi_b);
  const Quaterniond q_nn = quat_from_rotvec(-(w_ie + w_en) * dt);
  next.q_bn = (q_nn * cur_.q_bn * q_bb).normalized();

  prev_ = cur_;
  cur_ = next;
  prev_inc_ = inc;
  have_prev_inc_ = true;
  prev_dt_s_ = dt;
}

}  // namespace dkf::ins
