// Numerical health over a whole day (docs/robustness.md): the EKF on a stationary vehicle for 24 h
// at 100 Hz (8.64 million epochs) with GNSS positions at 1 Hz. The IMU is generated on the fly, so
// memory does not grow with the length of the run. At every epoch the covariance must be finite,
// symmetric and have a positive diagonal; after every update, and every 1000 epochs halfway between
// fixes, it must have a Cholesky factor. Also: a covariance that explodes stops the runner with a
// NumericalError naming the epoch (the NaN case is tests/filter/test_runner.cpp's
// NaNInTheDataStopsWithTheEpochNamed).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>
#include <random>

#include "common/error.hpp"
#include "common/units.hpp"
#include "filter/ekf.hpp"
#include "filter/filter.hpp"
#include "geodesy/wgs84.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

long max_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

/// Largest |P - P^T| relative to the largest diagonal element.
double asymmetry(const Mat15& P) {
  double worst = 0.0;
  for (int i = 0; i < kStates; ++i)
    for (int j = i + 1; j < kStates; ++j) worst = std::max(worst, std::abs(P(i, j) - P(j, i)));
  return worst / P.diagonal().maxCoeff();
}

}  // namespace

TEST(LongRun, CovarianceStaysSymmetricPositiveDefiniteOver24HoursAt100Hz) {
  constexpr double kRateHz = 100.0;
  constexpr double kDt = 1.0 / kRateHz;
  constexpr long kEpochs = 24L * 3600L * 100L;  // 8.64 million
  constexpr double kGnssSigma = 0.3;

  NavState truth;
  truth.lat_rad = 48.98 * units::kDegToRad;
  truth.lon_rad = 8.47 * units::kDegToRad;
  truth.h_m = 120.0;
  truth.q_bn = Quaterniond(dcm_from_euler(Vector3d(0.01, -0.02, 0.5)));
  // A stationary IMU senses the earth's rate and the reaction to gravity, in its own axes.
  const Eigen::Matrix3d C_nb = truth.C_bn().transpose();
  const Vector3d omega_b = C_nb * geodesy::omega_ie_n(truth.lat_rad);
  const Vector3d f_b = -(C_nb * geodesy::gravity_n(truth.lat_rad, truth.h_m));

  EkfOptions opt;
  opt.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600.0,
                                          3600.0);  // a tactical-grade MEMS unit
  Ekf ekf(truth, opt);

  // White noise of the model's own densities, fixed seed: the run is the same every time.
  std::mt19937_64 rng(20261214);
  std::normal_distribution<double> unit;
  const double s_dth = opt.imu.arw_rad_per_sqrt_s * std::sqrt(kDt);
  const double s_dv = opt.imu.vrw_mps_per_sqrt_s * std::sqrt(kDt);
  const geodesy::Radii R = geodesy::radii(truth.lat_rad);

  const long rss_start = max_rss_kib();
  double worst_asymmetry = 0.0, worst_pos_sigma = 0.0, min_eig_ratio = 1.0;
  long llt_checks = 0;
  auto check_llt = [&](long k) {
    const Mat15& P = ekf.covariance();
    // Scale to unit diagonal first: the states' units span 12 orders of magnitude (m, rad, rad/s).
    const Vec15 d = P.diagonal().cwiseSqrt().cwiseInverse();
    const Mat15 C = d.asDiagonal() * P * d.asDiagonal();
    const Eigen::LLT<Mat15> llt(C);
    ASSERT_EQ(llt.info(), Eigen::Success) << "P has no Cholesky factor at epoch " << k;
    if (k % 100000 == 0) {
      const Eigen::SelfAdjointEigenSolver<Mat15> es(C, Eigen::EigenvaluesOnly);
      min_eig_ratio = std::min(min_eig_ratio, es.eigenvalues()(0));
    }
    ++llt_checks;
  };

  for (long k = 1; k <= kEpochs; ++k) {
    ImuIncrement inc;
    inc.t_s = static_cast<double>(k) * kDt;
    inc.dt_s = kDt;
    inc.dtheta_b = omega_b * kDt + s_dth * Vector3d(unit(rng), unit(rng), unit(rng));
    inc.dv_b = f_b * kDt + s_dv * Vector3d(unit(rng), unit(rng), unit(rng));
    ekf.predict(inc);
    const bool gnss_epoch = k % 100 == 0;
    if (gnss_epoch) {
      GnssFix f;
      f.t_s = inc.t_s;
      f.lat_rad = truth.lat_rad + kGnssSigma * unit(rng) / (R.R_M_m + truth.h_m);
      f.lon_rad = truth.lon_rad +
                  kGnssSigma * unit(rng) / ((R.R_N_m + truth.h_m) * std::cos(truth.lat_rad));
      f.h_m = truth.h_m + 2.0 * kGnssSigma * unit(rng);
      f.sigma_ned_m = Vector3d(kGnssSigma, kGnssSigma, 2.0 * kGnssSigma);
      ekf.update_position(f);
      ekf.feedback();
    }
    // Every epoch: cheap checks (a NaN, a non-positive or exploding variance, asymmetry).
    const Mat15& P = ekf.covariance();
    const auto diag = P.diagonal();
    ASSERT_TRUE(diag.allFinite() && (diag.array() > 0.0).all() && (diag.array() < 1e6).all())
        << "epoch " << k << ": diagonal " << diag.transpose();
    const double a = asymmetry(P);
    worst_asymmetry = std::max(worst_asymmetry, a);
    ASSERT_LT(a, 1e-9) << "epoch " << k;
    if (k % 1000 == 50 || gnss_epoch) check_llt(k);  // mid-prediction and after each update
    if (HasFatalFailure()) return;
    if (gnss_epoch)
      worst_pos_sigma = std::max(worst_pos_sigma, std::sqrt(diag.head<3>().maxCoeff()));
  }
  // With a fix every second the position sigma stays near the fix sigma all day.
  EXPECT_LT(worst_pos_sigma, 2.0 * kGnssSigma);
  // The stationary solution stays at the truth (the fixes are unbiased).
  const Vector3d err = geodesy::ned_offset_linear(
      truth.lat_rad, truth.lon_rad, truth.h_m, ekf.nav().lat_rad, ekf.nav().lon_rad, ekf.nav().h_m);
  EXPECT_LT(err.head<2>().norm(), 2.0);
  EXPECT_GT(min_eig_ratio, 0.0);
  EXPECT_GE(llt_checks, kEpochs / 100);
  // Bounded memory: nothing is kept per epoch (a generous margin for the allocator).
  EXPECT_LT(max_rss_kib() - rss_start, 64L * 1024L) << "KiB";
  RecordProperty("worst_relative_asymmetry", std::to_string(worst_asymmetry));
  RecordProperty("worst_position_sigma_m", std::to_string(worst_pos_sigma));
  RecordProperty("min_eigenvalue_of_correlation", std::to_string(min_eig_ratio));
  std::printf(
      "24 h: worst relative asymmetry %.3g, worst position sigma %.3f m, min correlation "
      "eigenvalue %.3g, "
      "final horizontal error %.3f m, %ld Cholesky checks\n",
      worst_asymmetry, worst_pos_sigma, min_eig_ratio, err.head<2>().norm(), llt_checks);
}

TEST(LongRun, ExplodedCovarianceStopsTheRunnerNamingTheEpoch) {
  // A stationary IMU with an absurd gyro noise density: the attitude variance, and the velocity and
  // position variances it drives, pass the runner's bound (1e12) within a few hundred epochs.
  NavState s0;
  s0.lat_rad = 48.98 * units::kDegToRad;
  s0.h_m = 120.0;
  auto imu = std::make_shared<std::vector<ImuSample>>();
  for (int k = 0; k < 2000; ++k) {
    ImuSample s;
    s.t_s = k * 0.01;
    s.kind = ImuSample::Kind::kRate;
    s.accel_b = -geodesy::gravity_n(s0.lat_rad, s0.h_m);
    imu->push_back(s);
  }
  FilterOptions o;
  o.ekf.imu = ImuErrorModel::from_datasheet(0.2, 0.05, 2.0, 50.0, 3600.0, 3600.0);
  o.ekf.imu.arw_rad_per_sqrt_s = 1e5;
  Filter r(s0, o);
  std::size_t completed = 0;
  try {
    for (const ImuSample& s : *imu) {
      r.feed(s);
      ++completed;
    }
    FAIL() << "the covariance grew without bound and the run did not stop";
  } catch (const NumericalError& e) {
    EXPECT_GT(completed, 0u);
    EXPECT_LT(completed, imu->size());
    EXPECT_NE(std::string(e.what()).find(fmt::format("epoch {} ", completed)), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("covariance"), std::string::npos) << e.what();
  }
}
