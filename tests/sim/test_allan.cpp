// Allan deviation on simulated static data recovers the configured noise terms (issue 5: within 10
// %). Static record: 6 h at 10 Hz, white noise plus bias instability (flat over tau = 1 ... 2000
// s), read by the joint least-squares fit over tau <= 2000 s. The graphical readings (-1/2 line at
// 1 s, minimum / 0.664) are printed too: with these parameters the terms overlap (the white noise
// still adds ~10 % at the minimum), which is exactly where the graphical readings are biased and
// the joint fit is not.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/units.hpp"
#include "eval/allan.hpp"
#include "sim/imu_errors.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;

TEST(Allan, PureWhiteNoiseHasSlopeMinusHalf) {
  sim::ImuErrorSpec spec;
  spec.gyro.white_density = 1e-3;
  const double dt = 0.01;
  std::vector<ImuSample> in(200000);
  for (std::size_t k = 0; k < in.size(); ++k)
    in[k] = {(k + 1) * dt, ImuSample::Kind::kIncrement, Vector3d::Zero(), Vector3d::Zero()};
  const auto out = sim::apply_imu_errors(in, dt, spec, 11);
  std::vector<double> x;
  for (const auto& s : out.samples) x.push_back(s.gyro_b.x());
  const auto c = eval::overlapping_allan_deviation(x, dt);
  // With at least 400 clusters a point is known to about 1 / sqrt(400) = 5 %; threshold 12 %.
  for (const auto& p : c) {
    if (static_cast<double>(p.terms) / static_cast<double>(p.m) >= 400.0) {
      EXPECT_NEAR(p.adev * std::sqrt(p.tau_s) / 1e-3, 1.0, 0.12) << p.tau_s;
    }
  }
  const eval::AllanFit f = eval::fit_allan(c);
  EXPECT_NEAR(f.white / 1e-3, 1.0, 0.03);
  EXPECT_NEAR(f.white_slope / 1e-3, 1.0, 0.03);
  EXPECT_LT(f.bias_instability, 0.05 * 1e-3);  // nothing flat in pure white noise
}

TEST(Allan, RecoversRandomWalksAndBiasInstabilityFromStaticRecord) {
  const double rate_hz = 10.0, hours = 6.0;
  sim::GyroDatasheet g;
  sim::AccelDatasheet a;
  g.arw_deg_sqrt_h = 0.1;
  g.bias_instability_deg_h = 10.0;
  g.bi_tau_min_s = 1.0;
  g.bi_tau_max_s = 2000.0;
  a.vrw_mps_sqrt_h = 0.02;
  a.bias_instability_mg = 0.1;
  a.bi_tau_min_s = 1.0;
  a.bi_tau_max_s = 2000.0;
  sim::ImuErrorSpec spec{sim::gyro_from_datasheet(g), sim::accel_from_datasheet(a)};
  // A static IMU (the earth rate and gravity are in the record, as on a bench).
  const sim::TruthRun tr =
      sim::generate_truth(sim::stationary(0.4), 49.0 * units::kDegToRad, 8.4 * units::kDegToRad,
                          115.0, hours * 3600.0, rate_hz);
  const auto out = sim::apply_imu_errors(tr.increments, 1.0 / rate_hz, spec, 2024);
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> xg, xa;
    for (const auto& s : out.samples) {
      xg.push_back(s.gyro_b[axis]);
      xa.push_back(s.accel_b[axis]);
    }
    const eval::AllanFit fg =
        eval::fit_allan(eval::overlapping_allan_deviation(xg, 1.0 / rate_hz), 1.0, 10.0, 2000.0);
    const eval::AllanFit fa =
        eval::fit_allan(eval::overlapping_allan_deviation(xa, 1.0 / rate_hz), 1.0, 10.0, 2000.0);
    const sim::GyroDatasheet rg =
        sim::gyro_to_datasheet({0, 0, 0, fg.white, 0, 1, 0, fg.bias_instability});
    const sim::AccelDatasheet ra =
        sim::accel_to_datasheet({0, 0, 0, fa.white, 0, 1, 0, fa.bias_instability});
    const sim::GyroDatasheet gg =
        sim::gyro_to_datasheet({0, 0, 0, fg.white_slope, 0, 1, 0, fg.bias_instability_min});
    const sim::AccelDatasheet ga =
        sim::accel_to_datasheet({0, 0, 0, fa.white_slope, 0, 1, 0, fa.bias_instability_min});
    std::printf(
        "axis %d fit: ARW %.4f deg/sqrt(h) (set %.4f), gyro BI %.3f deg/h (set %.3f); VRW %.5f "
        "m/s/sqrt(h) "
        "(set %.5f), accel BI %.4f mg (set %.4f)\n",
        axis, rg.arw_deg_sqrt_h, g.arw_deg_sqrt_h, rg.bias_instability_deg_h,
        g.bias_instability_deg_h, ra.vrw_mps_sqrt_h, a.vrw_mps_sqrt_h, ra.bias_instability_mg,
        a.bias_instability_mg);
    std::printf(
        "axis %d graphical: ARW %.4f, gyro BI %.3f (min at %.0f s); VRW %.5f, accel BI %.4f (min "
        "at %.0f s)\n",
        axis, gg.arw_deg_sqrt_h, gg.bias_instability_deg_h, fg.bias_instability_tau_s,
        ga.vrw_mps_sqrt_h, ga.bias_instability_mg, fa.bias_instability_tau_s);
    EXPECT_NEAR(rg.arw_deg_sqrt_h / g.arw_deg_sqrt_h, 1.0, 0.10);
    EXPECT_NEAR(ra.vrw_mps_sqrt_h / a.vrw_mps_sqrt_h, 1.0, 0.10);
    EXPECT_NEAR(rg.bias_instability_deg_h / g.bias_instability_deg_h, 1.0, 0.10);
    EXPECT_NEAR(ra.bias_instability_mg / a.bias_instability_mg, 1.0, 0.10);
  }
}
