// The motion_adapt: section (app/config/motion_adapt_config.hpp): off by default, its keys read,
// and wrong values refused naming the file, the line and the key.
#include <gtest/gtest.h>

#include "app/config/config.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;

TEST(Config, MotionAdaptIsOffByDefaultAndReadsItsKeys) {
  EXPECT_FALSE(
      app::parse_run_config("imu: {arw_deg_sqrt_h: 0.2}\n", "t.yaml").motion_adapt.enabled);
  const auto c = app::parse_run_config(
      "motion_adapt: {enabled: true, speed: false, calibrate_nhc: false, learn_within_s: 0.5,\n"
      "  outage_after_s: 3, memory_s: 120, feature_window_s: 1, warmup_s: 0,\n"
      "  max_speed_sigma_mps: 2, min_speed_sigma_mps: 0.1, speed_gate_chi2: 0, extrapolation_s: "
      "10,\n"
      "  nhc_scale_min: 0.8, nhc_scale_max: 1.2}\n",
      "t.yaml");
  const motion::AdaptOptions& a = c.motion_adapt;
  EXPECT_TRUE(a.enabled);
  EXPECT_FALSE(a.speed);
  EXPECT_FALSE(a.calibrate_nhc);
  EXPECT_EQ(a.learn_within_s, 0.5);
  EXPECT_EQ(a.outage_after_s, 3.0);
  EXPECT_EQ(a.memory_s, 120.0);
  EXPECT_EQ(a.feature_window_s, 1.0);
  EXPECT_EQ(a.warmup_s, 0.0);
  EXPECT_EQ(a.max_speed_sigma_mps, 2.0);
  EXPECT_EQ(a.min_speed_sigma_mps, 0.1);
  EXPECT_EQ(a.speed_gate_chi2, 0.0);
  EXPECT_EQ(a.extrapolation_s, 10.0);
  EXPECT_EQ(a.nhc_scale_min, 0.8);
  EXPECT_EQ(a.nhc_scale_max, 1.2);
}

TEST(ConfigBadInput, MotionAdapt) {
  expect_input_error([] { app::parse_run_config("motion_adapt: {enable: true}\n", "c.yaml"); },
                     {"c.yaml:1", "motion_adapt.enable", "unknown key"});
  expect_input_error([] { app::parse_run_config("motion_adapt: {memory_s: 0}\n", "c.yaml"); },
                     {"motion_adapt.memory_s", "positive"});
  expect_input_error(
      [] {
        app::parse_run_config("motion_adapt: {learn_within_s: 3, outage_after_s: 2}\n", "c.yaml");
      },
      {"motion_adapt.outage_after_s", "learn_within_s"});
  expect_input_error(
      [] {
        app::parse_run_config("motion_adapt: {nhc_scale_min: 2, nhc_scale_max: 1}\n", "c.yaml");
      },
      {"motion_adapt.nhc_scale_min"});
  expect_input_error([] { app::parse_run_config("motion_adapt: [1, 2]\n", "c.yaml"); },
                     {"motion_adapt", "mapping"});
}
