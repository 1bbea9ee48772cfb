// A stationary INS with a small horizontal gyro bias oscillates in position with the Schuler period
// 2 pi sqrt(R / g), about 84.4 min (Titterton & Weston 2004, section 12.3).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "common/units.hpp"
#include "geodesy/wgs84.hpp"
#include "ins/strapdown.hpp"

using namespace dkf;

TEST(Schuler, StationaryWithGyroBiasOscillatesWithSchulerPeriod) {
  const double lat0 = 48.98 * units::kDegToRad, h0 = 120.0, rate_hz = 10.0, dt = 1.0 / rate_hz;
  NavState s0;
  s0.lat_rad = lat0;
  s0.h_m = h0;
  const Vector3d w_ie = geodesy::omega_ie_n(lat0);
  const Vector3d g_n = geodesy::gravity_n(lat0, h0);
  // Error-free stationary output plus a 0.05 deg/h bias on the east-pointing gyro (body y, heading
  // north).
  const Vector3d omega_b = w_ie + Vector3d(0.0, units::deg_per_h(0.05), 0.0);
  const Vector3d f_b = -g_n;
  ins::Strapdown ins(s0);
  std::vector<double> north_err;  // north velocity error, m/s
  const int n = static_cast<int>(6.0 * 3600.0 * rate_hz);
  for (int i = 1; i <= n; ++i) {
    ImuIncrement inc{i * dt, dt, omega_b * dt, f_b * dt};
    ins.propagate(inc);
    // The vertical channel is unstable without aiding (time constant about 9.5 min); hold it at the
    // truth, as a barometer would, so only the horizontal Schuler loop is observed.
    NavState s = ins.state();
    s.h_m = h0;
    s.v_n.z() = 0.0;
    ins.set_state(s);
    if (i % static_cast<int>(rate_hz) == 0) {
      north_err.push_back(ins.state().v_n.x());
    }
  }
  // A gyro bias drives a north velocity error R * bias * (1 - cos(w_s t)) (Titterton & Weston
  // Eq. 12.8), slowly modulated by earth-rate coupling: remove a least-squares quadratic trend,
  // then time the upward zero crossings (one sample per second).
  const auto m = static_cast<Eigen::Index>(north_err.size());
  Eigen::MatrixXd A(m, 3);
  Eigen::VectorXd y(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(m);
    A.row(i) << 1.0, t, t * t;
    y(i) = north_err[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd resid = y - A * A.colPivHouseholderQr().solve(y);
  const double mean = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) north_err[static_cast<std::size_t>(i)] = resid(i);
  std::vector<double> crossings;
  for (std::size_t i = 1; i < north_err.size(); ++i) {
    const double a = north_err[i - 1] - mean, b = north_err[i] - mean;
    if (a < 0.0 && b >= 0.0) crossings.push_back(static_cast<double>(i - 1) + a / (a - b));
  }
  ASSERT_GE(crossings.size(), 2u);
  const double period_min = (crossings.back() - crossings.front()) / (crossings.size() - 1) / 60.0;
  double amp = 0.0;
  for (double v : north_err) amp = std::max(amp, std::abs(v - mean));
  std::printf(
      "Schuler period measured: %.2f min (theory 84.4 min), north velocity error amplitude %.3f "
      "m/s\n",
      period_min, amp);
  EXPECT_NEAR(period_min, 84.4, 1.5);
  EXPECT_GT(amp, 0.1);  // the bias must actually excite the loop
}
