// Online adaptation of the motion measurements (motion/adaptive_source.hpp) on simulated drives
// with exact truth: the city drive at 100 Hz with 1 Hz GNSS and a wandering accelerometer bias,
// learned over its first 300 s, then 60 s GNSS outages (fixes removed: no schedule tells the
// source).
//  - With a known speed-dependent vibration (white vertical specific force of sigma
//    kVibration * speed), the adapted speed follows the true speed within the bound the feature's
//    own estimation noise sets, and the outages end closer to the truth than with the fixed
//    constraint alone.
//  - Without one, the speed model stays silent (or its sigma large), and the filter stays
//  consistent over the outages
//    (averaged NEES not above the chi-square band, Bar-Shalom, Li & Kirubarajan 2001, 5.4.2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../sim/modelled_error_drive.hpp"
#include "eval/filter_check.hpp"
#include "filter/filter.hpp"
#include "motion/adaptive_source.hpp"
#include "sim/rng.hpp"
#include "sim/simulate.hpp"

using namespace dkf;

namespace {

constexpr double kVibration_per_s = 0.05;  // sigma of the vertical specific force per m/s of speed
constexpr double kAdaptOutageLength_s = 60.0;
constexpr double kAdaptNhcSigma_mps = 0.1;
const std::vector<std::pair<double, double>> kAdaptOutages = {{300.0, 60.0}, {390.0, 60.0}};

double forward_speed(const NavState& x) {
  return (x.C_bn().transpose() * x.v_n).x();
}

sim::SimConfig drive_config(std::uint64_t seed) {
  sim::SimConfig c = dkf::test::modelled_error_drive(460.0);
  c.imu_rate_hz = 100.0;
  // A consumer-grade accelerometer bias that wanders within a minute: free inertial speed drifts by
  // metres per second over an outage, which a speed aid is for (the filter is told this model).
  sim::AccelDatasheet a;
  a.vrw_mps_sqrt_h = 0.05;
  a.gm_sigma_mg = 5.0;
  a.gm_tau_s = 60.0;
  c.imu.accel = sim::accel_from_datasheet(a);
  c.seed = seed;
  c.gnss.outages.clear();
  for (const auto& [start, length] : kAdaptOutages) c.gnss.outages.push_back({start, length});
  return c;
}

/// The drive's records, with the vibration added when vibration is true.
sim::SimResult drive(const sim::SimConfig& cfg, const sim::TruthRun& truth, bool vibration) {
  sim::SimResult sr = sim::simulate(cfg, truth);
  if (!vibration) return sr;
  sim::Rng rng(cfg.seed, static_cast<std::uint64_t>(sim::Stream::kUser) + 25);
  const double dt = 1.0 / cfg.imu_rate_hz;
  for (std::size_t k = 0; k < sr.data.imu.size(); ++k) {
    const double v = std::abs(forward_speed(sr.data.reference[k]));
    // An increment integrates the specific force over the interval.
    sr.data.imu[k].accel_b.z() += kVibration_per_s * v * dt * rng.normal();
  }
  return sr;
}

struct RunOutcome {
  double end_error_m = 0.0;  ///< mean horizontal error at the outages' ends
  std::size_t outage_speed_updates = 0;
  double min_outage_speed_sigma_mps = 1e9;  ///< the smallest sigma of a speed applied in them
  /// Inside the outages (the model frozen at their start, as an outage uses it): the adapted
  /// speed's RMS error against the truth, the sigma it claims before the correlation factor (RMS)
  /// and the true speed's RMS.
  double speed_rms_error_mps = 0.0, speed_rms_sigma_mps = 0.0, speed_rms_mps = 0.0;
  std::vector<Eigen::Vector2d> outage_nees;  ///< (position, velocity) at each whole second inside
};

RunOutcome run(const sim::SimConfig& cfg, const sim::SimResult& sr, bool adapt) {
  filter::FilterOptions fo;
  fo.ekf.imu = eval::matching_filter_model(cfg.imu);
  fo.nhc_sigma_mps = kAdaptNhcSigma_mps;
  sim::Rng rng(cfg.seed, sim::Stream::kInitialError);
  const NavState x0 = eval::perturbed_initial_state(sr.data.reference.front(), fo.ekf.initial, rng);
  filter::Filter f(x0, fo);
  motion::AdaptiveMotion* source = nullptr;
  if (adapt) {
    motion::AdaptOptions ao;
    ao.enabled = true;
    auto m = std::make_unique<motion::AdaptiveMotion>(
        std::make_unique<filter::FixedNhc>(kAdaptNhcSigma_mps, kAdaptNhcSigma_mps), ao);
    source = m.get();
    f.set_motion_source(std::move(m));
  }
  RunOutcome out;
  std::size_t j = 0, n_speed = 0, ends = 0;
  std::vector<bool> ended(kAdaptOutages.size(), false);
  const auto per_second = static_cast<std::size_t>(cfg.imu_rate_hz);
  for (std::size_t k = 0; k < sr.data.imu.size(); ++k) {
    const ImuSample& s = sr.data.imu[k];
    while (j < sr.data.gnss.size() && sr.data.gnss[j].t_s <= s.t_s + 1e-9)
      f.feed(sr.data.gnss[j++]);
    const filter::EpochRecord& e = f.feed(s);
    const NavState& truth = sr.data.reference[k];
    bool inside = false;
    for (std::size_t o = 0; o < kAdaptOutages.size(); ++o) {
      const auto& [start, length] = kAdaptOutages[o];
      inside = inside || (s.t_s > start && s.t_s < start + length);
      // The last epoch before the fix that ends the outage.
      if (!ended[o] && s.t_s >= start + length - 1.0 / cfg.imu_rate_hz - 1e-9) {
        out.end_error_m += eval::nav_error(f.ekf().nav(), truth).dp_m.head<2>().norm();
        ended[o] = true;
        ++ends;
      }
    }
    if (inside && e.motion.applied && std::isfinite(e.motion.forward_speed_mps)) {
      ++out.outage_speed_updates;
      out.min_outage_speed_sigma_mps =
          std::min(out.min_outage_speed_sigma_mps, e.motion.sigma_forward_mps);
    }
    if (inside && k % per_second == 0) {
      const eval::NavError err = eval::nav_error(f.ekf().nav(), truth);
      const filter::Mat15& P = f.ekf().covariance();
      out.outage_nees.emplace_back(
          err.dp_m.dot(P.block<3, 3>(filter::kPos, filter::kPos).ldlt().solve(err.dp_m)),
          err.dv_mps.dot(P.block<3, 3>(filter::kVel, filter::kVel).ldlt().solve(err.dv_mps)));
    }
    if (source && inside && k % 10 == 0) {
      const motion::SpeedModelState m = source->speed_model();
      if (m.speed_mps && m.sigma_mps) {
        const double v = forward_speed(truth);
        out.speed_rms_error_mps += std::pow(*m.speed_mps - v, 2);
        out.speed_rms_sigma_mps += std::pow(*m.sigma_mps, 2);
        out.speed_rms_mps += v * v;
        ++n_speed;
      }
    }
  }
  out.end_error_m /= static_cast<double>(std::max<std::size_t>(ends, 1));
  if (n_speed > 0) {
    out.speed_rms_error_mps = std::sqrt(out.speed_rms_error_mps / n_speed);
    out.speed_rms_sigma_mps = std::sqrt(out.speed_rms_sigma_mps / n_speed);
    out.speed_rms_mps = std::sqrt(out.speed_rms_mps / n_speed);
  }
  return out;
}

}  // namespace

TEST(AdaptiveMotion, LearnsASpeedDependentVibrationAndBridgesOutagesWithIt) {
  constexpr int kSeeds = 4;
  double fixed_error = 0.0, adapted_error = 0.0;
  const sim::TruthRun truth = sim::simulate_truth(drive_config(1));
  for (int seed = 0; seed < kSeeds; ++seed) {
    const sim::SimConfig cfg = drive_config(500 + static_cast<std::uint64_t>(seed));
    const sim::SimResult sr = drive(cfg, truth, true);
    const RunOutcome fixed = run(cfg, sr, false);
    const RunOutcome adapted = run(cfg, sr, true);
    // The feature is an RMS over an exponential window of tau = 0.5 s, about N = 2 tau / dt = 100
    // records: its relative error is about 1 / sqrt(2 N) = 7 %, that of the speed it gives too.
    // Three times that, and 0.3 m/s for the filter's own speed error and the white IMU noise.
    const double bound_mps = 0.3 + 3.0 * adapted.speed_rms_mps / std::sqrt(2.0 * 100.0);
    std::printf(
        "seed %d: adapted speed RMS error %.3f m/s (claimed sigma %.3f, bound %.3f, true speed "
        "RMS %.2f); outage-end error fixed %.2f m, adapted %.2f m; %zu speed updates in outages\n",
        seed, adapted.speed_rms_error_mps, adapted.speed_rms_sigma_mps, bound_mps,
        adapted.speed_rms_mps, fixed.end_error_m, adapted.end_error_m,
        adapted.outage_speed_updates);
    EXPECT_GT(adapted.speed_rms_mps, 3.0);
    EXPECT_LT(adapted.speed_rms_error_mps, bound_mps) << "seed " << seed;
    // Its claimed sigma is honest: within a factor of two of what it achieves.
    EXPECT_GT(adapted.speed_rms_sigma_mps, 0.5 * adapted.speed_rms_error_mps) << "seed " << seed;
    EXPECT_LT(adapted.speed_rms_sigma_mps, 2.0 * adapted.speed_rms_error_mps) << "seed " << seed;
    EXPECT_GT(adapted.outage_speed_updates, 0.5 * 10.0 * kAdaptOutageLength_s);
    fixed_error += fixed.end_error_m / kSeeds;
    adapted_error += adapted.end_error_m / kSeeds;
  }
  std::printf("mean outage-end error: fixed constraint %.2f m, adapted %.2f m\n", fixed_error,
              adapted_error);
  EXPECT_LT(adapted_error, 0.75 * fixed_error);
}

TEST(AdaptiveMotion, WithoutASignatureStaysSilentAndConsistent) {
  constexpr int kQuietRuns = 12;
  const sim::TruthRun truth = sim::simulate_truth(drive_config(1));
  std::vector<Eigen::Vector2d> mean;
  for (int r = 0; r < kQuietRuns; ++r) {
    const sim::SimConfig cfg = drive_config(700 + static_cast<std::uint64_t>(r));
    const RunOutcome adapted = run(cfg, drive(cfg, truth, false), true);
    // Silent, or so unsure that it cannot matter: the speed's sigma at least twice the largest
    // the signature's runs claim.
    if (adapted.outage_speed_updates > 0) {
      EXPECT_GT(adapted.min_outage_speed_sigma_mps, 3.0) << "run " << r;
    }
    if (mean.empty()) mean.assign(adapted.outage_nees.size(), Eigen::Vector2d::Zero());
    ASSERT_EQ(mean.size(), adapted.outage_nees.size());
    for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += adapted.outage_nees[i] / kQuietRuns;
  }
  const eval::Band band = eval::averaged_nees_band(3, kQuietRuns, 0.95);
  Eigen::Vector2d below = Eigen::Vector2d::Zero();
  for (const auto& v : mean)
    for (int i = 0; i < 2; ++i) below[i] += v[i] <= band.hi;
  below /= static_cast<double>(mean.size());
  std::printf(
      "%zu outage epochs: averaged NEES at or below the 95 %% band's top (%.2f): position "
      "%.3f, velocity %.3f\n",
      mean.size(), band.hi, below[0], below[1]);
  EXPECT_GT(mean.size(), 100u);
  EXPECT_GE(below.minCoeff(), 0.9);
}
