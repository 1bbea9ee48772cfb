// The error-state system matrix F (Eq. A2, completed) against a numerical differentiation of the
// nonlinear error propagation: both the estimated and the true state follow the continuous
// mechanization equations, driven by the same IMU output; the error between them is differentiated
// in time along the flow, and that rate is differentiated with respect to each error state. Term by
// term.
#include <gtest/gtest.h>

#include "common/units.hpp"
#include "filter/system_model.hpp"
#include "geodesy/wgs84.hpp"

using namespace dkf;
using namespace dkf::filter;
namespace g = dkf::geodesy;

namespace {

struct Full {
  double lat, lon, h;
  Vector3d v;
  Matrix3d C;  // C_bn
  Vector3d ba, bg;
};

struct Rate {
  double lat, lon, h;
  Vector3d v, w_ib_b, w_in_n, ba, bg;
};

// Continuous INS equations in NED (Titterton & Weston 2004, Eqs. 3.69, 3.72-3.74).
Rate rate(const Full& x, const Vector3d& f_meas, const Vector3d& w_meas, const ImuErrorModel& m) {
  const g::Radii R = g::radii(x.lat);
  const Vector3d w_ie = g::omega_ie_n(x.lat), w_en = g::omega_en_n(x.lat, x.h, x.v, R);
  Rate r;
  r.lat = x.v.x() / (R.R_M_m + x.h);
  r.lon = x.v.y() / ((R.R_N_m + x.h) * std::cos(x.lat));
  r.h = -x.v.z();
  r.v = x.C * (f_meas - x.ba) - (2.0 * w_ie + w_en).cross(x.v) + g::gravity_n(x.lat, x.h);
  r.w_ib_b = w_meas - x.bg;
  r.w_in_n = w_ie + w_en;
  r.ba = -x.ba / m.acc_bias_tau_s;
  r.bg = -x.bg / m.gyro_bias_tau_s;
  return r;
}

Matrix3d expm(const Vector3d& phi) {
  return quat_from_rotvec(phi).toRotationMatrix();
}

// Error (estimate minus truth) after both states flow for tau along their rates. The position and
// velocity differences are carried as differences so no large numbers are subtracted.
Vec15 error_after(const Full& xh, const Full& x, const Vector3d& dpos_curv, const Rate& rh,
                  const Rate& r, double tau) {
  const double lat = x.lat + tau * r.lat, h = x.h + tau * r.h;
  const g::Radii R = g::radii(lat);
  const double dlat = dpos_curv.x() + tau * (rh.lat - r.lat);
  const double dlon = dpos_curv.y() + tau * (rh.lon - r.lon);
  const double dh = dpos_curv.z() + tau * (rh.h - r.h);
  Vec15 e;
  e.segment<3>(kPos) << dlat * (R.R_M_m + h), dlon * (R.R_N_m + h) * std::cos(lat), -dh;
  e.segment<3>(kVel) = (xh.v - x.v) + tau * (rh.v - r.v);
  const Matrix3d Ch = expm(-tau * rh.w_in_n) * xh.C * expm(tau * rh.w_ib_b);
  const Matrix3d C = expm(-tau * r.w_in_n) * x.C * expm(tau * r.w_ib_b);
  e.segment<3>(kAtt) = -rotvec_from_quat(Quaterniond(Ch * C.transpose()));
  e.segment<3>(kBa) = (xh.ba - x.ba) + tau * (rh.ba - r.ba);
  e.segment<3>(kBg) = (xh.bg - x.bg) + tau * (rh.bg - r.bg);
  return e;
}

Vec15 error_rate(const Full& x, const Vec15& dx, const Vector3d& f_meas, const Vector3d& w_meas,
                 const ImuErrorModel& m) {
  const g::Radii R = g::radii(x.lat);
  Full xh = x;
  const Vector3d dcurv(dx(kPos) / (R.R_M_m + x.h),
                       dx(kPos + 1) / ((R.R_N_m + x.h) * std::cos(x.lat)), -dx(kPos + 2));
  xh.lat += dcurv.x();
  xh.lon += dcurv.y();
  xh.h += dcurv.z();
  xh.v += dx.segment<3>(kVel);
  xh.C = expm(-dx.segment<3>(kAtt)) * x.C;
  xh.ba += dx.segment<3>(kBa);
  xh.bg += dx.segment<3>(kBg);
  const Rate rh = rate(xh, f_meas, w_meas, m), r = rate(x, f_meas, w_meas, m);
  const double tau = 1e-2;
  return (error_after(xh, x, dcurv, rh, r, tau) - error_after(xh, x, dcurv, rh, r, -tau)) /
         (2.0 * tau);
}

}  // namespace

TEST(ErrorDynamics, MatchesNumericalDifferentiationTermByTerm) {
  const ImuErrorModel m = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 1800.0, 2700.0);
  for (int scenario = 0; scenario < 2; ++scenario) {
    Full x;
    x.lat = (scenario == 0 ? 48.98 : -33.9) * units::kDegToRad;
    x.lon = 8.47 * units::kDegToRad;
    x.h = scenario == 0 ? 120.0 : 2500.0;
    x.v = scenario == 0 ? Vector3d(12.0, -7.0, 0.5) : Vector3d(-30.0, 45.0, -3.0);
    x.C = dcm_from_euler(Vector3d(0.05, -0.03, 2.0 - scenario));
    x.ba = Vector3d(0.01, -0.02, 0.03);
    x.bg = Vector3d(1e-5, -2e-5, 3e-5);
    const Vector3d f_meas(0.8, -0.4, -9.7), w_meas(0.01, -0.02, 0.15);

    const Mat15 F =
        error_dynamics(NavState{0.0, x.lat, x.lon, x.h, x.v, Quaterniond(x.C)}, f_meas - x.ba, m);
    Vec15 eps;
    eps << Vector3d::Constant(100.0), Vector3d::Constant(0.01), Vector3d::Constant(1e-4),
        Vector3d::Constant(1e-4), Vector3d::Constant(1e-6);
    Mat15 F_num;
    for (int j = 0; j < kStates; ++j) {
      Vec15 d = Vec15::Zero();
      d(j) = eps(j);
      F_num.col(j) = (error_rate(x, d, f_meas, w_meas, m) - error_rate(x, -d, f_meas, w_meas, m)) /
                     (2.0 * eps(j));
    }
    const char* names[] = {"pN", "pE",  "pD",  "vN",  "vE",  "vD",  "aN", "aE",
                           "aD", "bax", "bay", "baz", "bgx", "bgy", "bgz"};
    double worst =
        0.0;  // largest relative deviation over the terms that are not (numerically) zero
    for (int i = 0; i < kStates; ++i) {
      for (int j = 0; j < kStates; ++j) {
        // Relative 1e-4, above the numerical floor of the central differences for this column
        // (rounding of order 1e-14 in the error, divided by 2 tau and by 2 eps). The north-gravity
        // terms come from Groves' 1 % approximation (geodesy/wgs84.hpp) and get 2 %.
        const bool north_gravity = i == kVel && (j == kPos || j == kPos + 2);
        const double rel = north_gravity ? 2e-2 : 1e-4;
        const double tol = rel * std::abs(F_num(i, j)) + 1e-14 / (2 * 1e-2) / (2 * eps(j));
        if (std::abs(F_num(i, j)) > 1e3 * 1e-14 / (2 * 1e-2) / (2 * eps(j)) && !north_gravity)
          worst = std::max(worst, std::abs(F(i, j) - F_num(i, j)) / std::abs(F_num(i, j)));
        EXPECT_NEAR(F(i, j), F_num(i, j), tol)
            << "F(" << names[i] << ", " << names[j] << "), scenario " << scenario;
      }
    }
    std::printf(
        "scenario %d: F matches the numerical Jacobian (largest relative deviation of nonzero "
        "terms %.1e)\n",
        scenario, worst);
  }
}
