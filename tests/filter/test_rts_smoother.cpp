// The closed-loop RTS smoother (filter/rts_smoother.hpp):
//  1. exactly equal, on a random linear-Gaussian system, to the textbook open-loop RTS smoother
//     written out here (Rauch, Tung and Striebel 1965), with and without a known input that the
//     nominal ignores (the smoother's x-_k != 0 case);
//  2. on the simulator's drive with exact truth, the smoothed errors are closer to the truth than
//  the
//     filter's x+ and their own sigma is honest (Monte Carlo over seeds).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "eval/filter_check.hpp"
#include "filter/filter.hpp"
#include "filter/rts_smoother.hpp"
#include "sim/scenarios.hpp"
#include "sim/simulate.hpp"

using namespace dkf;
using filter::Mat15;
using filter::Vec15;

namespace {

Mat15 random_spd(std::mt19937& g, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  Mat15 A;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) A(i, j) = n(g);
  return scale * (A * A.transpose() / 15.0 + 0.1 * Mat15::Identity());
}

/// Runs an open-loop KF + RTS on X_{k+1} = A X_k + u_k + w, z = H X + v, and converts to the
/// closed-loop nodes a feedback filter would log, whose nominal (the INS) does not know u_k.
void check_against_textbook(bool with_input) {
  std::mt19937 g(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const int N = 40;
  Mat15 A = Mat15::Identity();
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) A(i, j) += 0.05 * n(g);
  const Mat15 Q = random_spd(g, 0.01);
  Eigen::Matrix<double, 3, 15> H = Eigen::Matrix<double, 3, 15>::Zero();
  H.leftCols<3>().setIdentity();
  H(0, 7) = 0.3;
  const Eigen::Matrix3d R = 0.04 * Eigen::Matrix3d::Identity();
  auto randv = [&] {
    Vec15 v;
    for (int i = 0; i < 15; ++i) v(i) = n(g);
    return v;
  };
  // Truth and measurements.
  std::vector<Vec15> X(N), u(N, Vec15::Zero());
  std::vector<Eigen::Vector3d> z(N);
  const Eigen::LLT<Mat15> Lq(Q);
  X[0] = randv();
  for (int k = 0; k < N; ++k) {
    if (with_input) u[k] = 0.2 * randv();
    if (k > 0) X[k] = A * X[k - 1] + u[k - 1] + Lq.matrixL() * randv();
    z[k] = H * X[k] + 0.2 * Eigen::Vector3d(n(g), n(g), n(g));
  }
  // Open-loop KF (prior at 0: mean 0, covariance I) and the textbook RTS.
  std::vector<Vec15> mp(N), mf(N), ms(N);
  std::vector<Mat15> Pp(N), Pf(N);
  for (int k = 0; k < N; ++k) {
    if (k == 0) {
      mp[0].setZero();
      Pp[0].setIdentity();
    } else {
      mp[k] = A * mf[k - 1] + u[k - 1];
      Pp[k] = A * Pf[k - 1] * A.transpose() + Q;
    }
    const Eigen::Matrix3d S = H * Pp[k] * H.transpose() + R;
    const Eigen::Matrix<double, 15, 3> K = Pp[k] * H.transpose() * S.inverse();
    mf[k] = mp[k] + K * (z[k] - H * mp[k]);
    Pf[k] = (Mat15::Identity() - K * H) * Pp[k];
  }
  ms[N - 1] = mf[N - 1];
  for (int k = N - 2; k >= 0; --k) {
    const Mat15 C = Pf[k] * A.transpose() * Pp[k + 1].inverse();
    ms[k] = mf[k] + C * (ms[k + 1] - mp[k + 1]);
  }
  // Closed loop: the INS after event k sits at mf[k]; before event k+1 it has moved to A mf[k]
  // (it ignores u), so the error prior is x-_{k+1} = A mf[k] - mp[k+1] = -u_k, the correction
  // x+_{k+1} = A mf[k] - mf[k+1], and the smoothed error of the INS before event k is
  // nominal_k - ms[k].
  std::vector<filter::SmootherNode> nodes(N);
  std::vector<Vec15> nominal(N);
  for (int k = 0; k < N; ++k) {
    nominal[k] = k == 0 ? Vec15::Zero() : Vec15(A * mf[k - 1]);
    nodes[k].dx_prior = nominal[k] - mp[k];
    nodes[k].dx_post = nominal[k] - mf[k];
    nodes[k].P_prior = Pp[k];
    nodes[k].P_post = Pf[k];
    nodes[k].Phi_from_prev = k == 0 ? Mat15::Identity() : A;
  }
  const auto sm = filter::smooth_closed_loop(nodes, 0, N);
  ASSERT_EQ(sm.size(), static_cast<std::size_t>(N));
  double worst = 0.0;
  for (int k = 0; k < N; ++k) worst = std::max(worst, (sm[k].dx - (nominal[k] - ms[k])).norm());
  EXPECT_LT(worst, 1e-9);
  // The per-event correction: what moves the propagated smoothed state onto the next one.
  double worst_c = 0.0;
  for (int k = 1; k < N; ++k)
    worst_c = std::max(worst_c, (sm[k].correction - (A * ms[k - 1] - ms[k])).norm());
  EXPECT_LT(worst_c, 1e-9);
  // A sub-interval is smoothed on its own: its last event keeps the filter's value.
  const auto part = filter::smooth_closed_loop(nodes, 5, 20);
  ASSERT_EQ(part.size(), 15u);
  EXPECT_LT((part.back().dx - nodes[19].dx_post).norm(), 1e-12);
  EXPECT_GT((part.front().dx - nodes[5].dx_post).norm(), 1e-6);
}

}  // namespace

TEST(RtsSmoother, EqualsTextbookRtsOnLinearSystem) {
  check_against_textbook(false);
}

TEST(RtsSmoother, EqualsTextbookRtsWithKnownInput) {
  check_against_textbook(true);
}

TEST(RtsSmoother, RejectsSingularPrior) {
  std::vector<filter::SmootherNode> nodes(2);
  nodes[0].P_post = Mat15::Identity();
  nodes[1].P_prior = Mat15::Zero();
  EXPECT_THROW(filter::smooth_closed_loop(nodes, 0, 2), NumericalError);
  EXPECT_TRUE(filter::smooth_closed_loop(nodes, 1, 1).empty());
}

// On the simulator's city drive (exact truth), over seeds: the smoothed error of the INS before
// each GNSS correction is closer to the truth than the filter's x+ in position, velocity and
// attitude, and its normalised squared error averages about 1 per component (the smoothed
// covariance is honest).
TEST(RtsSmoother, BeatsFilterAndIsConsistentOnSimulatedDrive) {
  sim::SimConfig cfg;
  cfg.profile = sim::city_drive();
  cfg.duration_s = 300.0;
  cfg.imu_rate_hz = 20.0;
  sim::GyroDatasheet gs;
  sim::AccelDatasheet as;
  gs.arw_deg_sqrt_h = 0.3;
  gs.gm_sigma_deg_h = 10.0;
  gs.gm_tau_s = 500.0;
  as.vrw_mps_sqrt_h = 0.05;
  as.gm_sigma_mg = 0.5;
  as.gm_tau_s = 500.0;
  cfg.imu.gyro = sim::gyro_from_datasheet(gs);
  cfg.imu.accel = sim::accel_from_datasheet(as);
  cfg.gnss.rate_hz = 1.0;
  cfg.gnss.sigma_ned_m = Eigen::Vector3d(0.5, 0.5, 1.0);
  const sim::TruthRun truth = sim::simulate_truth(cfg);
  filter::FilterOptions opt;
  opt.ekf.imu = eval::matching_filter_model(cfg.imu);
  opt.record_smoother_nodes = true;
  opt.gap_substep_s = 1.0 / cfg.imu_rate_hz;
  Eigen::Array3d sse_f = Eigen::Array3d::Zero(), sse_s = Eigen::Array3d::Zero();
  Eigen::Array3d nees_s = Eigen::Array3d::Zero();
  std::size_t n = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    cfg.seed = static_cast<std::uint64_t>(seed);
    const sim::SimResult sr = sim::simulate(cfg, truth);
    filter::Filter r(sr.data.reference.front(), opt);
    std::vector<filter::EpochRecord> recs;
    std::size_t j = 0;
    for (const ImuSample& s : sr.data.imu) {
      while (j < sr.data.gnss.size() && sr.data.gnss[j].t_s <= s.t_s + filter::kFixTimeSlack_s)
        r.feed(sr.data.gnss[j++]);
      recs.push_back(r.feed(s));
    }
    const auto& nodes = r.smoother_nodes();
    ASSERT_GT(nodes.size(), 200u);
    const auto sm = filter::smooth_closed_loop(nodes, 0, nodes.size());
    // Skip the first minute (convergence) and the last 10 s (the smoother has no future there).
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      if (nodes[k].t_s < 60.0 || nodes[k].t_s > cfg.duration_s - 10.0) continue;
      const filter::EpochRecord& rec = recs[nodes[k].record_index];
      // The true error of the INS after the correction; before it, add x+ back.
      const eval::NavError e = eval::nav_error(rec.nav, sr.data.reference[nodes[k].record_index]);
      Vec15 e_after = Vec15::Zero();
      e_after << e.dp_m, e.dv_mps, e.dtheta_rad, Eigen::Matrix<double, 6, 1>::Zero();
      const Vec15 e_before = e_after + nodes[k].dx_post;
      const Vec15 err_f = nodes[k].dx_post - e_before, err_s = sm[k].dx - e_before;
      for (int b = 0; b < 3; ++b) {
        sse_f(b) += err_f.segment<3>(3 * b).squaredNorm();
        sse_s(b) += err_s.segment<3>(3 * b).squaredNorm();
        nees_s(b) +=
            err_s.segment<3>(3 * b).cwiseQuotient(sm[k].sigma.segment<3>(3 * b)).squaredNorm() /
            3.0;
      }
      ++n;
    }
  }
  ASSERT_GT(n, 1000u);
  const Eigen::Array3d rms_f = (sse_f / n).sqrt(), rms_s = (sse_s / n).sqrt();
  const Eigen::Array3d nees = nees_s / n;
  std::printf("rms filter: pos %.4f m vel %.5f m/s att %.6f rad\n", rms_f(0), rms_f(1), rms_f(2));
  std::printf("rms smooth: pos %.4f m vel %.5f m/s att %.6f rad\n", rms_s(0), rms_s(1), rms_s(2));
  std::printf("smoothed normalised squared error per component: %.3f %.3f %.3f\n", nees(0), nees(1),
              nees(2));
  for (int b = 0; b < 3; ++b) {
    EXPECT_LT(rms_s(b), 0.9 * rms_f(b)) << "block " << b;
    EXPECT_GT(nees(b), 0.6) << "block " << b;
    EXPECT_LT(nees(b), 1.6) << "block " << b;
  }
}
