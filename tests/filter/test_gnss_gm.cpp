// The GNSS correlated-error block (filter::GnssCorrelatedError): its propagation and update, kept
// apart from the 15-state covariance for speed, against the dense 18-state formulas; its
// measurement matrix against a numerical derivative; and its limit of a white error.
#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "common/units.hpp"
#include "filter/ekf.hpp"
#include "filter/filter.hpp"
#include "filter/system_model.hpp"
#include "geodesy/wgs84.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

constexpr int kAug = kStates + 3;
using MatA = Eigen::Matrix<double, kAug, kAug>;

NavState start() {
  NavState s;
  s.lat_rad = 48.98 * units::kDegToRad;
  s.lon_rad = 8.47 * units::kDegToRad;
  s.h_m = 120.0;
  s.v_n = Vector3d(12.0, -4.0, 0.2);
  s.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.02, -0.01, 0.7)));
  return s;
}

GnssFix fix_offset(const NavState& s, const Vector3d& d_ned, const Vector3d& sigma) {
  const geodesy::Radii R = geodesy::radii(s.lat_rad);
  GnssFix f;
  f.t_s = s.t_s;
  f.lat_rad = s.lat_rad + d_ned.x() / (R.R_M_m + s.h_m);
  f.lon_rad = s.lon_rad + d_ned.y() / ((R.R_N_m + s.h_m) * std::cos(s.lat_rad));
  f.h_m = s.h_m - d_ned.z();
  f.sigma_ned_m = sigma;
  return f;
}

EkfOptions options(bool gm) {
  EkfOptions o;
  o.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 300.0, 500.0);
  o.lever_arm_b_m = Vector3d(0.8, -0.3, -1.2);
  if (gm) {
    o.gnss_gm.sigma_gm_pos_m = Vector3d(0.4, 0.3, 0.8);
    o.gnss_gm.tau_gm_s = Vector3d(5.0, 20.0, 60.0);
  }
  return o;
}

MatA augmented_covariance(const Ekf& e) {
  MatA P;
  P << e.covariance(), e.gnss_error_cross_covariance(), e.gnss_error_cross_covariance().transpose(),
      e.gnss_error_covariance();
  return P;
}

ImuIncrement increment(int i, double dt) {
  return {i * dt, dt, Vector3d(1e-3, -2e-3, 3e-2) * dt * (1.0 + 0.1 * (i % 5)),
          Vector3d(0.3, 0.1, -9.81) * dt};
}

/// An Ekf whose GNSS block is correlated with the error states: a few epochs with fixes.
Ekf correlated_filter(const EkfOptions& o) {
  Ekf e(start(), o);
  for (int i = 1; i <= 30; ++i) {
    e.predict(increment(i, 0.01));
    if (i % 10 == 0) {
      e.update_position(
          fix_offset(e.nav(), Vector3d(0.3, -0.2, 0.1) * i / 30.0, Vector3d(0.05, 0.05, 0.1)), 0.0,
          0.0);
      e.feedback();
    }
  }
  return e;
}

}  // namespace

TEST(GnssGaussMarkov, OffByDefaultAndZero) {
  const EkfOptions o = options(false);
  EXPECT_FALSE(o.gnss_gm.enabled());
  const Ekf e = correlated_filter(o);
  EXPECT_EQ(e.gnss_error_covariance(), Eigen::Matrix3d::Zero());
  EXPECT_EQ(e.gnss_error_cross_covariance().norm(), 0.0);
}

// P_a <- Phi_a P_a Phi_a' + Q_a with Phi_a = diag(Phi, D), Q_a = diag(Qd, sigma^2 (1 - D^2)): the
// block propagation (P_xg <- Phi P_xg D, P_gg <- D P_gg D + Q_g) must equal it.
TEST(GnssGaussMarkov, PropagationEqualsTheDenseAugmentedFormula) {
  const EkfOptions o = options(true);
  for (double dt : {0.01, 0.1}) {
    Ekf e = correlated_filter(o);
    ASSERT_GT(e.gnss_error_cross_covariance().norm(), 0.0);
    const MatA P0 = augmented_covariance(e);
    const Vector3d g0 = e.gnss_error_n_m();
    const NavState nav0 = e.nav();
    const ImuIncrement inc = increment(7, dt);
    const Vector3d f_b = (inc.dv_b - e.bias().b_acc_b * dt) / dt;
    e.predict(inc);
    const DiscreteModel d = discretize(error_dynamics(nav0, f_b, o.imu), o.imu, dt);
    MatA Phi = MatA::Zero(), Q = MatA::Zero();
    Phi.topLeftCorner<kStates, kStates>() = d.Phi;
    Q.topLeftCorner<kStates, kStates>() = d.Qd;
    for (int i = 0; i < 3; ++i) {
      const double phi = std::exp(-dt / o.gnss_gm.tau_gm_s(i));
      Phi(kStates + i, kStates + i) = phi;
      Q(kStates + i, kStates + i) = std::pow(o.gnss_gm.sigma_gm_pos_m(i), 2) * (1.0 - phi * phi);
    }
    const MatA expect = Phi * P0 * Phi.transpose() + Q;
    const MatA got = augmented_covariance(e);
    EXPECT_LT((got - expect).cwiseAbs().maxCoeff(), 1e-12 * expect.cwiseAbs().maxCoeff()) << dt;
    const Vector3d g_expect = Phi.bottomRightCorner<3, 3>() * g0;
    EXPECT_LT((e.gnss_error_n_m() - g_expect).norm(), 1e-15) << dt;
  }
}

// The process is stationary: from its steady state the variance stays there, whatever the step
// (the discrete q is exact, not a first-order approximation).
TEST(GnssGaussMarkov, SteadyStateVarianceIsKeptWhateverTheStep) {
  EkfOptions o = options(true);
  for (double dt : {0.01, 0.1}) {
    Ekf e(start(), o);
    for (int i = 0; i < static_cast<int>(std::lround(30.0 / dt)); ++i) e.propagate_gnss_error(dt);
    for (int a = 0; a < 3; ++a) {
      const double s2 = std::pow(o.gnss_gm.sigma_gm_pos_m(a), 2);
      EXPECT_NEAR(e.gnss_error_covariance()(a, a), s2, 1e-12 * s2) << dt;
    }
  }
}

// H_g = -I: the innovation moves by minus the fix's offset. Checked by central differences of the
// innovation over the fix position, on copies of the same filter.
TEST(GnssGaussMarkov, MeasurementMatrixMatchesNumericalDerivative) {
  const EkfOptions o = options(true);
  const Ekf base = correlated_filter(o);
  const NavState nav = base.nav();
  const double h = 1e-3;
  for (int a = 0; a < 3; ++a) {
    Vector3d d = Vector3d::Zero();
    d(a) = h;
    Ekf plus = base, minus = base;
    const UpdateResult rp = plus.update_position(fix_offset(nav, d, Vector3d::Constant(0.1)));
    const UpdateResult rm = minus.update_position(fix_offset(nav, -d, Vector3d::Constant(0.1)));
    // dz / dg with fix = truth + g: the column of H_g for axis a.
    const Vector3d col = (rp.innovation - rm.innovation) / (2.0 * h);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(col(i), i == a ? -1.0 : 0.0, 1e-6) << a << " " << i;
  }
}

// The block update against the textbook 18-state update (Joseph form) with H_a = [H, -I].
TEST(GnssGaussMarkov, UpdateEqualsTheDenseAugmentedKalmanUpdate) {
  const EkfOptions o = options(true);
  Ekf e = correlated_filter(o);
  e.predict(increment(40, 0.01));
  const MatA P0 = augmented_covariance(e);
  Eigen::Matrix<double, kAug, 1> x0;
  x0 << e.error_state(), e.gnss_error_n_m();
  const NavState nav = e.nav();
  const GnssFix f = fix_offset(nav, Vector3d(0.4, 0.1, -0.2), Vector3d(0.05, 0.06, 0.1));
  const UpdateResult r = e.update_position(f, 0.0, 0.0);
  ASSERT_TRUE(r.accepted);
  Eigen::Matrix<double, 3, kAug> H = Eigen::Matrix<double, 3, kAug>::Zero();
  H.block<3, 3>(0, kPos).setIdentity();
  H.block<3, 3>(0, kAtt) = skew(nav.C_bn() * o.lever_arm_b_m);
  H.block<3, 3>(0, kStates) = -Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R = f.sigma_ned_m.cwiseAbs2().asDiagonal();
  const Eigen::Matrix3d S = H * P0 * H.transpose() + R;
  const Eigen::Matrix<double, kAug, 3> K = P0 * H.transpose() * S.inverse();
  // z of the test's own: the INS antenna minus the fix (the fix is 0.4, 0.1, -0.2 m off the IMU).
  const Vector3d z = nav.C_bn() * o.lever_arm_b_m - Vector3d(0.4, 0.1, -0.2);
  const Vector3d y = z - H * x0;
  EXPECT_LT((r.innovation - y).norm(), 1e-6);
  EXPECT_NEAR(r.nis, y.dot(S.inverse() * y), 1e-6 * r.nis);
  const Eigen::Matrix<double, kAug, 1> x1 = x0 + K * y;
  const MatA IKH = MatA::Identity() - K * H;
  const MatA P1 = IKH * P0 * IKH.transpose() + K * R * K.transpose();
  EXPECT_LT((augmented_covariance(e) - P1).cwiseAbs().maxCoeff(), 1e-9 * P1.cwiseAbs().maxCoeff());
  Eigen::Matrix<double, kAug, 1> x;
  x << e.error_state(), e.gnss_error_n_m();
  EXPECT_LT((x - x1).norm(), 1e-6);
}

// A process much faster than the update interval is white noise: the filter then equals the one
// without the block whose R holds both variances.
TEST(GnssGaussMarkov, FastProcessIsWhiteNoise) {
  EkfOptions gm = options(true), white = options(false);
  gm.gnss_gm.tau_gm_s = Vector3d::Constant(1e-3);
  Ekf a(start(), gm), b(start(), white);
  const Vector3d s_white(0.05, 0.06, 0.1);
  const Vector3d s_total =
      (s_white.cwiseAbs2() + gm.gnss_gm.sigma_gm_pos_m.cwiseAbs2()).cwiseSqrt();
  for (int i = 1; i <= 300; ++i) {
    a.predict(increment(i, 0.01));
    b.predict(increment(i, 0.01));
    if (i % 10 == 0) {
      const Vector3d off = Vector3d(0.3, -0.2, 0.1) * std::sin(0.01 * i);
      const UpdateResult ra = a.update_position(fix_offset(a.nav(), off, s_white), 0.0, 0.0);
      const UpdateResult rb = b.update_position(fix_offset(b.nav(), off, s_total), 0.0, 0.0);
      EXPECT_NEAR(ra.nis, rb.nis, 1e-6 * rb.nis) << i;
      a.feedback();
      b.feedback();
    }
  }
  EXPECT_LT((a.covariance() - b.covariance()).cwiseAbs().maxCoeff(),
            1e-6 * b.covariance().cwiseAbs().maxCoeff());
}

// The RTS smoother's nodes are 15-state: the combination is refused, naming the key.
TEST(GnssGaussMarkov, SmootherWithTheBlockIsRefused) {
  FilterOptions o;
  o.ekf = options(true);
  o.record_smoother_nodes = true;
  try {
    Filter f(start(), o);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("experimental.gnss_gm_sigma_m"), std::string::npos)
        << e.what();
  }
  o.record_smoother_nodes = false;
  EXPECT_NO_THROW(Filter(start(), o));
}
