#include <gtest/gtest.h>

#include <filesystem>

#include "app/config/config.hpp"
#include "app/config/deep_config.hpp"
#include "app/config/profile_reader.hpp"
#include "common/units.hpp"
#include "test_util.hpp"

using namespace dkf;
using dkf::test::expect_input_error;

TEST(Config, ParsesEveryKeyInFieldUnits) {
  const auto c = app::parse_run_config(R"(
data: {format: kitti_csv, path: x.csv, gnss_rate_hz: 5, gnss_sigma_m: [0.2, 0.2, 0.5], use_data_sigma: false}
imu: {arw_deg_sqrt_h: 0.3, vrw_mps_sqrt_h: 0.1, gyro_bias_deg_h: 4, acc_bias_mgal: 100, gyro_bias_tau_s: 600, acc_bias_tau_s: 900, gyro_lag_s: 0.05}
filter: {lever_arm_m: [1, 0, -1], init_sigma_att_deg: 2, innovation_gate_chi2: 16.3, max_imu_gap_s: 0.5}
outages: {list: [[100, 30], [250, 10]], periodic: {start_s: 50, period_s: 100, length_s: 20}}
study: {enabled: false, lengths_s: [10, 30], per_length: 12}
output: {dir: out/x}
)",
                                       "t.yaml");
  EXPECT_EQ(c.data.format, "kitti_csv");
  EXPECT_EQ(c.data.kitti.gnss_rate_hz, 5.0);
  EXPECT_FALSE(c.data.kitti.use_pos_accuracy);
  EXPECT_NEAR(c.run.filter.ekf.imu.arw_rad_per_sqrt_s, 0.3 * units::kDegToRad / 60.0, 1e-15);
  EXPECT_NEAR(c.run.filter.ekf.imu.gyro_bias_sigma_radps, 4.0 * units::kDegToRad / 3600.0, 1e-15);
  EXPECT_NEAR(c.run.filter.ekf.imu.acc_bias_sigma_mps2, 1e-3, 1e-15);
  EXPECT_EQ(c.run.filter.ekf.imu.gyro_bias_tau_s, 600.0);
  EXPECT_EQ(c.run.prepare.gyro_lag_s, 0.05);
  EXPECT_EQ(c.run.filter.ekf.lever_arm_b_m.z(), -1.0);
  EXPECT_NEAR(c.run.filter.ekf.initial.att_rad.x(), 2.0 * units::kDegToRad, 1e-15);
  ASSERT_EQ(c.run.filter.outages.list.size(), 2u);
  EXPECT_TRUE(c.run.filter.outages.in_outage(110.0));
  EXPECT_TRUE(c.run.filter.outages.in_outage(165.0));  // periodic: 150..170
  EXPECT_FALSE(c.run.filter.outages.in_outage(175.0));
  EXPECT_FALSE(c.study.enabled);
  EXPECT_EQ(c.study.per_length, 12);
  EXPECT_EQ(c.output_dir, "out/x");
}

TEST(ConfigBadInput, UnknownKeyNamesLineAndAllowedKeys) {
  expect_input_error([] { app::parse_run_config("imu:\n  arw_deg_per_sqrt_h: 0.2\n", "c.yaml"); },
                     {"c.yaml:2", "imu.arw_deg_per_sqrt_h", "unknown key", "arw_deg_sqrt_h"});
  expect_input_error([] { app::parse_run_config("imus: {}\n", "c.yaml"); },
                     {"c.yaml:1", "imus", "unknown key"});
}

TEST(ConfigBadInput, WrongTypesAndRanges) {
  expect_input_error([] { app::parse_run_config("imu:\n  vrw_mps_sqrt_h: fast\n", "c.yaml"); },
                     {"c.yaml:2", "imu.vrw_mps_sqrt_h", "expected a number, got 'fast'"});
  expect_input_error([] { app::parse_run_config("imu: {gyro_bias_deg_h: -2}\n", "c.yaml"); },
                     {"c.yaml:1", "imu.gyro_bias_deg_h", "positive"});
  expect_input_error([] { app::parse_run_config("data: {gnss_sigma_m: [1, 2]}\n", "c.yaml"); },
                     {"data.gnss_sigma_m", "three numbers"});
  expect_input_error([] { app::parse_run_config("data: {format: rinex}\n", "c.yaml"); },
                     {"data.format", "'rinex'"});
  expect_input_error([] { app::parse_run_config("study: {enabled: maybe}\n", "c.yaml"); },
                     {"study.enabled", "true or false"});
  expect_input_error([] { app::parse_run_config("outages: {list: [[10]]}\n", "c.yaml"); },
                     {"outages.list", "[start_s, length_s]"});
  expect_input_error(
      [] {
        app::parse_run_config("outages: {periodic: {period_s: 10, length_s: 20}}\n", "c.yaml");
      },
      {"outages.periodic.length_s", "shorter"});
  expect_input_error([] { app::parse_run_config("imu: {arw_deg_sqrt_h: .nan}\n", "c.yaml"); },
                     {"finite"});
}

TEST(Config, GnssIntegrityKeysAndFaults) {
  const auto c = app::parse_run_config(R"(
filter: {innovation_gate_chi2: 21.1, gnss_reacquire_after_s: 12, gnss_reacquire_fixes: 8, gnss_reacquire_spread_m: 2, gnss_adapt_tau_s: 30, gnss_adapt_sigma_max_m: 4, gnss_adapt_sigma_max_mps: 0.5}
gnss_faults:
  - {kind: jump, start_s: 100, offset_m: [20, 0, 0]}
  - {kind: ramp, start_s: 200, duration_s: 30, offset_m: [10, 10, 0]}
)",
                                       "t.yaml");
  EXPECT_EQ(c.run.filter.gnss_reacquire_after_s, 12.0);
  EXPECT_EQ(c.run.filter.gnss_reacquire_fixes, 8);
  EXPECT_EQ(c.run.filter.gnss_reacquire_spread_m, 2.0);
  EXPECT_EQ(c.run.filter.gnss_pos_adapt.time_constant_s, 30.0);
  EXPECT_EQ(c.run.filter.gnss_vel_adapt.time_constant_s, 30.0);
  EXPECT_EQ(c.run.filter.gnss_pos_adapt.sigma_max, 4.0);
  EXPECT_EQ(c.run.filter.gnss_vel_adapt.sigma_max, 0.5);
  ASSERT_EQ(c.gnss_faults.size(), 2u);
  EXPECT_EQ(c.gnss_faults[1].kind, pipeline::GnssFault::Kind::kRamp);
  EXPECT_EQ(c.gnss_faults[1].duration_s, 30.0);
  EXPECT_EQ(c.gnss_faults[0].offset_ned_m.x(), 20.0);
}

TEST(Config, GnssVelocityAdaptationOverridesBothKeysInAnyOrder) {
  // Alone: the position adapter keeps its defaults (off, widening only).
  const auto alone = app::parse_run_config(
      "experimental: {gnss_adapt_velocity_tau_s: 100, gnss_adapt_velocity_min_fraction: 0.2}\n",
      "t.yaml");
  EXPECT_EQ(alone.run.filter.gnss_pos_adapt.time_constant_s, 0.0);
  EXPECT_EQ(alone.run.filter.gnss_pos_adapt.min_fraction, 1.0);
  EXPECT_EQ(alone.run.filter.gnss_vel_adapt.time_constant_s, 100.0);
  EXPECT_EQ(alone.run.filter.gnss_vel_adapt.min_fraction, 0.2);
  // With the keys for both, before or after them: the override wins for the velocity only.
  for (const char* text :
       {"filter: {gnss_adapt_tau_s: 10}\n"
        "experimental: {gnss_adapt_min_fraction: 1,\n"
        "          gnss_adapt_velocity_tau_s: 300, gnss_adapt_velocity_min_fraction: 0.3}\n",
        "experimental: {gnss_adapt_velocity_min_fraction: 0.3, gnss_adapt_velocity_tau_s: 300, "
        "gnss_adapt_min_fraction: 1}\nfilter: {gnss_adapt_tau_s: 10}\n",
        "experimental:\n  gnss_adapt_velocity_tau_s: 300\n  gnss_adapt_velocity_min_fraction: 0.3\n"
        "  gnss_adapt_min_fraction: 1\nfilter:\n  gnss_adapt_tau_s: 10\n"}) {
    SCOPED_TRACE(text);
    const auto c = app::parse_run_config(text, "t.yaml");
    EXPECT_EQ(c.run.filter.gnss_pos_adapt.time_constant_s, 10.0);
    EXPECT_EQ(c.run.filter.gnss_pos_adapt.min_fraction, 1.0);
    EXPECT_EQ(c.run.filter.gnss_vel_adapt.time_constant_s, 300.0);
    EXPECT_EQ(c.run.filter.gnss_vel_adapt.min_fraction, 0.3);
  }
  // Velocity tau 0 turns the velocity adapter off while positions adapt.
  const auto off = app::parse_run_config(
      "experimental: {gnss_adapt_velocity_tau_s: 0}\nfilter: {gnss_adapt_tau_s: 10}\n", "t.yaml");
  EXPECT_EQ(off.run.filter.gnss_pos_adapt.time_constant_s, 10.0);
  EXPECT_EQ(off.run.filter.gnss_vel_adapt.time_constant_s, 0.0);
}

TEST(Config, GnssDownweightLimitIsReadAndOnByDefault) {
  EXPECT_EQ(app::default_run_config().run.filter.gnss_downweight_below_chi2, 100.0);
  EXPECT_EQ(app::parse_run_config("filter: {gnss_downweight_below_chi2: 400}\n", "c.yaml")
                .run.filter.gnss_downweight_below_chi2,
            400.0);
  EXPECT_EQ(app::parse_run_config("filter: {gnss_downweight_below_chi2: 0}\n", "c.yaml")
                .run.filter.gnss_downweight_below_chi2,
            0.0);
  // With the gate off a limit is inert, so any value is accepted.
  EXPECT_EQ(app::parse_run_config(
                "filter: {innovation_gate_chi2: 0, gnss_downweight_below_chi2: 5}\n", "c.yaml")
                .run.filter.gnss_downweight_below_chi2,
            5.0);
}

TEST(ConfigBadInput, GnssDownweightLimit) {
  // At or under the gate it would do nothing: refused, naming the gate it must exceed.
  expect_input_error(
      [] { app::parse_run_config("filter: {gnss_downweight_below_chi2: 10}\n", "c.yaml"); },
      {"c.yaml:1", "filter.gnss_downweight_below_chi2", "innovation_gate_chi2 (16.27)"});
  expect_input_error(
      [] {
        app::parse_run_config(
            "filter: {innovation_gate_chi2: 30, gnss_downweight_below_chi2: 20}\n", "c.yaml");
      },
      {"filter.gnss_downweight_below_chi2", "(30)"});
  expect_input_error(
      [] { app::parse_run_config("filter: {gnss_downweight_below_chi2: -1}\n", "c.yaml"); },
      {"c.yaml:1", "filter.gnss_downweight_below_chi2", "negative"});
}

TEST(ConfigBadInput, GnssAdaptation) {
  expect_input_error(
      [] { app::parse_run_config("experimental: {gnss_adapt_min_fraction: 1.5}\n", "c.yaml"); },
      {"c.yaml:1", "experimental.gnss_adapt_min_fraction", "(0, 1]"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {gnss_adapt_velocity_tau_s: -1}\n", "c.yaml"); },
      {"c.yaml:1", "experimental.gnss_adapt_velocity_tau_s", "negative"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {gnss_adapt_velocity_tau_s: fast}\n", "c.yaml"); },
      {"experimental.gnss_adapt_velocity_tau_s", "expected a number"});
  expect_input_error(
      [] {
        app::parse_run_config("experimental: {gnss_adapt_velocity_min_fraction: 0}\n", "c.yaml");
      },
      {"c.yaml:1", "experimental.gnss_adapt_velocity_min_fraction", "positive"});
  expect_input_error(
      [] {
        app::parse_run_config("experimental: {gnss_adapt_velocity_min_fraction: 2}\n", "c.yaml");
      },
      {"c.yaml:1", "experimental.gnss_adapt_velocity_min_fraction", "(0, 1]"});
  expect_input_error(
      [] {
        app::parse_run_config("experimental: {gnss_adapt_velocity_min_fraction: .nan}\n", "c.yaml");
      },
      {"experimental.gnss_adapt_velocity_min_fraction", "finite"});
}

TEST(Config, GnssCorrelatedErrorKeys) {
  const auto off = app::parse_run_config("filter: {}\n", "t.yaml");
  EXPECT_FALSE(off.run.filter.ekf.gnss_gm.enabled());
  const auto c = app::parse_run_config(
      "experimental: {gnss_gm_sigma_m: [0.2, 0.3, 0.5], gnss_gm_tau_s: 20}\n", "t.yaml");
  EXPECT_TRUE(c.run.filter.ekf.gnss_gm.enabled());
  EXPECT_EQ(c.run.filter.ekf.gnss_gm.sigma_gm_pos_m, Eigen::Vector3d(0.2, 0.3, 0.5));
  EXPECT_EQ(c.run.filter.ekf.gnss_gm.tau_gm_s, Eigen::Vector3d::Constant(20.0));
}

TEST(ConfigBadInput, GnssCorrelatedError) {
  expect_input_error(
      [] {
        app::parse_run_config("experimental: {gnss_gm_sigma_m: [0.2, -0.1, 0.5]}\n", "c.yaml");
      },
      {"c.yaml:1", "experimental.gnss_gm_sigma_m", "negative"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {gnss_gm_sigma_m: 500}\n", "c.yaml"); },
      {"experimental.gnss_gm_sigma_m", "at most 100 m"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {gnss_gm_sigma_m: [1, 2]}\n", "c.yaml"); },
      {"experimental.gnss_gm_sigma_m", "list of three"});
  expect_input_error([] { app::parse_run_config("experimental: {gnss_gm_tau_s: 0}\n", "c.yaml"); },
                     {"experimental.gnss_gm_tau_s", "positive"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {gnss_gm_tau_s: 1e-5}\n", "c.yaml"); },
      {"experimental.gnss_gm_tau_s", "[0.001, 100000]"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {gnss_gm_tau_s: .nan}\n", "c.yaml"); },
      {"experimental.gnss_gm_tau_s"});
}

TEST(Config, UnaidedImuNoiseKeys) {
  const auto off = app::parse_run_config("imu: {arw_deg_sqrt_h: 0.2}\n", "t.yaml");
  EXPECT_FALSE(off.run.filter.unaided_imu.enabled());
  const auto c = app::parse_run_config(
      "experimental: {unaided_after_s: 2.5, unaided_arw_deg_sqrt_h: 1.0, unaided_vrw_mps_sqrt_h: "
      "0.5}\n",
      "t.yaml");
  EXPECT_TRUE(c.run.filter.unaided_imu.enabled());
  EXPECT_EQ(c.run.filter.unaided_imu.after_s, 2.5);
  EXPECT_DOUBLE_EQ(c.run.filter.unaided_imu.arw_rad_per_sqrt_s, units::deg_per_sqrt_h(1.0));
  EXPECT_DOUBLE_EQ(c.run.filter.unaided_imu.vrw_mps_per_sqrt_s, units::mps_per_sqrt_h(0.5));
}

TEST(ConfigBadInput, UnaidedImuNoise) {
  expect_input_error(
      [] { app::parse_run_config("experimental: {unaided_after_s: -1}\n", "c.yaml"); },
      {"c.yaml:1", "experimental.unaided_after_s", "negative"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {unaided_after_s: 4000}\n", "c.yaml"); },
      {"experimental.unaided_after_s", "[0, 3600] s"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {unaided_after_s: .nan}\n", "c.yaml"); },
      {"experimental.unaided_after_s"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {unaided_arw_deg_sqrt_h: 0}\n", "c.yaml"); },
      {"experimental.unaided_arw_deg_sqrt_h", "positive"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {unaided_arw_deg_sqrt_h: 200}\n", "c.yaml"); },
      {"experimental.unaided_arw_deg_sqrt_h", "at most 100"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {unaided_vrw_mps_sqrt_h: -0.5}\n", "c.yaml"); },
      {"experimental.unaided_vrw_mps_sqrt_h", "positive"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {unaided_vrw_mps_sqrt_h: 1e3}\n", "c.yaml"); },
      {"experimental.unaided_vrw_mps_sqrt_h", "at most 100"});
  expect_input_error(
      [] {
        app::parse_run_config("experimental: {unaided_vrw_mps_sqrt_h: [1, 2, 3]}\n", "c.yaml");
      },
      {"experimental.unaided_vrw_mps_sqrt_h"});
}

TEST(ConfigBadInput, GnssFaults) {
  expect_input_error(
      [] {
        app::parse_run_config("gnss_faults:\n  - {kind: spike, start_s: 1, offset_m: [1, 0, 0]}\n",
                              "c.yaml");
      },
      {"c.yaml:2", "gnss_faults.kind", "'spike'"});
  expect_input_error(
      [] {
        app::parse_run_config("gnss_faults:\n  - {kind: step, start_s: 1, offset_m: [1, 0, 0]}\n",
                              "c.yaml");
      },
      {"c.yaml:2", "positive duration_s"});
  expect_input_error([] { app::parse_run_config("gnss_faults: {kind: jump}\n", "c.yaml"); },
                     {"c.yaml:1", "gnss_faults", "expected a list"});
  expect_input_error(
      [] {
        app::parse_run_config("gnss_faults:\n  - {kind: jump, start: 1, offset_m: [1, 0, 0]}\n",
                              "c.yaml");
      },
      {"c.yaml:2", "unknown key", "start_s"});
  expect_input_error(
      [] { app::parse_run_config("filter: {gnss_reacquire_fixes: 40}\n", "c.yaml"); },
      {"filter.gnss_reacquire_fixes", "1 to 16"});
}

TEST(ConfigBadInput, SyntaxErrorAndMissingFile) {
  expect_input_error([] { app::parse_run_config("imu: {arw: [1, 2\n", "c.yaml"); },
                     {"c.yaml:", "YAML syntax error"});
  expect_input_error([] { app::load_run_config("/nonexistent/c.yaml"); },
                     {"/nonexistent/c.yaml", "no such file"});
}

TEST(ConfigBadInput, OutageOption) {
  EXPECT_EQ(app::parse_outage_list("100:30,250:10", "--outages").size(), 2u);
  expect_input_error([] { app::parse_outage_list("100-30", "--outages"); },
                     {"--outages", "'100-30'"});
  expect_input_error([] { app::parse_outage_list("100:-3", "--outages"); }, {"--outages"});
  expect_input_error([] { app::parse_outage_list("x:3", "--outages"); },
                     {"--outages", "not a number"});
}

TEST(Config, EveryShippedConfigurationLoads) {
  // Each YAML file under config/ with the parser of the command that reads it: config/profiles/
  // and config/sim/ (but config/sim/ekf/) are dkf simulate's, the rest dkf ekf's (and the deep
  // commands', whose deep: section is read too). A key renamed or moved must be renamed in them.
  // That each also runs: cli.shipped_configs (tests/cli/dry_run_shipped_configs.sh).
  namespace fs = std::filesystem;
  const fs::path root = fs::path(dkf::test::source_dir()) / "config";
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  EXPECT_GE(files.size(), 32u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const std::string rel = fs::relative(f, root).generic_string();
    if (rel.rfind("profiles/", 0) == 0) {
      EXPECT_NO_THROW(app::load_motion_profile(f));
    } else if (rel.rfind("sim/", 0) == 0 && rel.rfind("sim/ekf/", 0) != 0) {
      EXPECT_NO_THROW(app::load_sim_config(f));
    } else {
      EXPECT_NO_THROW(app::load_run_config(f));
      EXPECT_NO_THROW(app::load_deep_config(f));
    }
  }
}

TEST(ConfigBadInput, AKeyMovedToExperimentalSaysWhereItWent) {
  // So that no configuration silently changes meaning: the old place is an error naming the new.
  for (const auto& [section, key] : std::vector<std::pair<std::string, std::string>>{
           {"filter", "gnss_gm_sigma_m"},
           {"filter", "gnss_gm_tau_s"},
           {"filter", "gnss_adapt_min_fraction"},
           {"filter", "gnss_adapt_velocity_tau_s"},
           {"filter", "gnss_adapt_velocity_min_fraction"},
           {"filter", "motion_corrects_position"},
           {"filter", "motion_corrects_heading"},
           {"imu", "unaided_after_s"},
           {"imu", "unaided_arw_deg_sqrt_h"},
           {"imu", "unaided_vrw_mps_sqrt_h"}}) {
    SCOPED_TRACE(key);
    const std::string text = section + ":\n  gyro_lag_s_unused: 1\n  " + key + ": 1\n";
    // The moved key is reported before the unknown one: it is the one with a known fix.
    expect_input_error([&] { app::parse_run_config(text, "c.yaml"); },
                       {"c.yaml:3", section + "." + key, "moved to experimental." + key});
    // And it is read in its new place.
    EXPECT_NO_THROW(app::parse_run_config(
        "experimental: {" + key + ": " + (key.rfind("motion_", 0) == 0 ? "false" : "1") + "}\n",
        "c.yaml"));
  }
  const auto c = app::parse_run_config(
      "experimental: {motion_corrects_position: false, nhc_frame: m.dkfm}\n", "c.yaml");
  EXPECT_FALSE(c.run.filter.motion_corrects_position);
  EXPECT_EQ(c.experimental.nhc_frame, "m.dkfm");
  expect_input_error([] { app::parse_run_config("experimental: {gnss_gm: 1}\n", "c.yaml"); },
                     {"c.yaml:1", "experimental.gnss_gm", "unknown key"});
}

TEST(Config, SetOverridesAKeyBeforeTheChecks) {
  const std::string file = "filter: {innovation_gate_chi2: 30}\n";
  const auto set = [](std::vector<std::string> s) { return app::parse_set_options(s); };
  // A file's key, a missing section, a flow sequence, and the later of two for the same key.
  const auto c = app::parse_run_config(
      file, "c.yaml",
      set({"filter.innovation_gate_chi2=0", "study.per_length=3", "filter.lever_arm_m=[0,0.1,0]",
           "data.gnss_rate_hz=2", "data.gnss_rate_hz=5"}));
  EXPECT_EQ(c.run.filter.ekf.innovation_gate_chi2, 0.0);
  EXPECT_EQ(c.study.per_length, 3);
  EXPECT_EQ(c.run.filter.ekf.lever_arm_b_m, Eigen::Vector3d(0.0, 0.1, 0.0));
  EXPECT_EQ(c.data.kitti.gnss_rate_hz, 5.0);
  // Without a file: over the defaults.
  const auto d =
      app::load_run_config_or_defaults("", set({"experimental.gnss_gm_sigma_m=[0.1,0.1,0.2]"}));
  EXPECT_TRUE(d.run.filter.ekf.gnss_gm.enabled());
  EXPECT_TRUE(d.source.empty());
  EXPECT_EQ(app::load_run_config_or_defaults("", {}).run.filter.ekf.innovation_gate_chi2,
            app::default_run_config().run.filter.ekf.innovation_gate_chi2);
  // A path is a string, not YAML (a colon and blank would make it a mapping).
  const auto m = app::parse_run_config(
      "", "c.yaml", {{"--motion-model a: b.dkfm", "motion.model", "a: b.dkfm", true}});
  ASSERT_TRUE(m.motion.has_value());
  EXPECT_EQ(m.motion->model, "a: b.dkfm");
  // The deep: section reads the same overrides.
  EXPECT_EQ(app::parse_deep_config("", "d.yaml", set({"deep.split.train_fraction=0.5"}))
                .split.train_fraction,
            0.5);
}

TEST(ConfigBadInput, ASetErrorNamesTheOption) {
  const auto parse = [](const std::string& s) {
    (void)app::parse_run_config("filter: {nhc_sigma_mps: 0.1}\n", "c.yaml",
                                app::parse_set_options({s}));
  };
  expect_input_error([&] { parse("filter.innovation_gate_chi2=abc"); },
                     {"--set filter.innovation_gate_chi2=abc", "filter.innovation_gate_chi2",
                      "expected a number, got 'abc'"});
  expect_input_error([&] { parse("filter.gate=1"); },
                     {"--set filter.gate=1", "filter.gate", "unknown key"});
  expect_input_error([&] { parse("filtr.gate=1"); }, {"--set filtr.gate=1", "unknown key"});
  expect_input_error([&] { parse("filter.gnss_gm_tau_s=5"); },
                     {"--set filter.gnss_gm_tau_s=5", "moved to experimental.gnss_gm_tau_s"});
  expect_input_error([&] { parse("filter.lever_arm_m=[0,1"); },
                     {"--set filter.lever_arm_m=[0,1", "not YAML"});
  expect_input_error([&] { parse("filter.lever_arm_m=[0,1]"); },
                     {"--set filter.lever_arm_m=[0,1]", "list of three"});
  expect_input_error([&] { parse("filter.nhc_sigma_mps.x=1"); },
                     {"--set filter.nhc_sigma_mps.x=1", "filter.nhc_sigma_mps", "not a section"});
  expect_input_error([&] { parse("filter"); }, {"--set filter", "section.key=value"});
  expect_input_error([&] { parse("filter..gate=1"); }, {"--set filter..gate=1", "key path"});
  expect_input_error([&] { parse("=1"); }, {"--set =1", "key path"});
  // An error in the file itself still names the file and line.
  expect_input_error(
      [] {
        (void)app::parse_run_config("filter:\n  nhc_sigma_mps: -1\n", "c.yaml",
                                    app::parse_set_options({"filter.innovation_gate_chi2=3"}));
      },
      {"c.yaml:2", "filter.nhc_sigma_mps"});
}

TEST(Config, MotionCorrectsPositionIsABooleanDefaultingToTrue) {
  EXPECT_TRUE(app::parse_run_config("filter: {nhc_sigma_mps: 0.1}\n", "t.yaml")
                  .run.filter.motion_corrects_position);
  EXPECT_FALSE(app::parse_run_config("experimental: {motion_corrects_position: false}\n", "t.yaml")
                   .run.filter.motion_corrects_position);
  expect_input_error(
      [] {
        app::parse_run_config("experimental:\n  motion_corrects_position: sometimes\n", "c.yaml");
      },
      {"c.yaml:2", "experimental.motion_corrects_position", "true or false"});
}

TEST(Config, MotionCorrectsHeadingIsABooleanDefaultingToTrue) {
  const app::RunConfig plain = app::parse_run_config("filter: {nhc_sigma_mps: 0.1}\n", "t.yaml");
  EXPECT_TRUE(plain.run.filter.motion_corrects_heading);
  const app::RunConfig off =
      app::parse_run_config("experimental: {motion_corrects_heading: false}\n", "t.yaml");
  EXPECT_FALSE(off.run.filter.motion_corrects_heading);
  EXPECT_TRUE(off.run.filter.motion_corrects_position);  // the two are separate
  expect_input_error(
      [] { app::parse_run_config("experimental:\n  motion_corrects_heading: 2\n", "c.yaml"); },
      {"c.yaml:2", "experimental.motion_corrects_heading", "true or false"});
}

TEST(Config, TheDefaultsAreTheLibrarysOptionStructs) {
  // One source: an empty configuration gives what filter::EkfOptions and FilterOptions hold (the
  // gate on, with re-acquisition and down-weighting: docs/gnss-integrity.md).
  const app::RunConfig c = app::parse_run_config("", "empty.yaml");
  const pipeline::Options lib;
  EXPECT_EQ(c.run.filter.ekf.innovation_gate_chi2, lib.filter.ekf.innovation_gate_chi2);
  EXPECT_EQ(lib.filter.ekf.innovation_gate_chi2, 16.27);
  EXPECT_EQ(c.run.filter.gnss_reacquire_drift_mps, 0.5);
  EXPECT_EQ(c.run.filter.gnss_reacquire_after_s, 10.0);
  EXPECT_EQ(c.run.filter.gnss_downweight_below_chi2, 100.0);
  EXPECT_EQ(lib.filter.gnss_downweight_below_chi2, 100.0);
  EXPECT_DOUBLE_EQ(c.run.filter.ekf.imu.arw_rad_per_sqrt_s, units::deg_per_sqrt_h(0.2));
  EXPECT_DOUBLE_EQ(lib.filter.ekf.imu.acc_bias_sigma_mps2, units::mgal(50.0));
  EXPECT_FALSE(c.motion.has_value());
}

TEST(Config, MotionTuneSearchKeysAreExperimental) {
  // dkf motion tune's search settings (docs/configuration.md, "dkf motion tune"): the defaults are
  // the former options', and each key is read in its unit and checked at its line.
  using X = app::ExperimentalConfig;
  const X d = app::default_run_config().experimental;
  EXPECT_EQ(d.tune_mode, X::TuneMode::kLearned);
  EXPECT_EQ(d.tune_evaluations, 0);
  EXPECT_EQ(d.tune_objective, X::TuneObjective::kTRel);
  EXPECT_EQ(d.tune_objective_lengths_s, (std::vector<double>{30.0, 60.0}));
  const app::RunConfig c = app::parse_run_config(
      "experimental: {tune_mode: network, tune_fixed_start_mps: 0.2, tune_network_bound: 0.5,\n"
      "  tune_evaluations: 134, tune_step: 0.05, tune_objective: outages,\n"
      "  tune_objective_lengths_s: [20, 30]}\n",
      "c.yaml");
  const X& x = c.experimental;
  EXPECT_EQ(x.tune_mode, X::TuneMode::kNetwork);
  EXPECT_DOUBLE_EQ(x.tune_fixed_start_mps, 0.2);
  EXPECT_DOUBLE_EQ(x.tune_network_bound, 0.5);
  EXPECT_EQ(x.tune_evaluations, 134);
  EXPECT_DOUBLE_EQ(x.tune_step, 0.05);
  EXPECT_EQ(x.tune_objective, X::TuneObjective::kOutages);
  EXPECT_EQ(x.tune_objective_lengths_s, (std::vector<double>{20.0, 30.0}));
  expect_input_error(
      [] { app::parse_run_config("experimental:\n  tune_evaluations: 1.5\n", "c.yaml"); },
      {"c.yaml:2", "experimental.tune_evaluations", "whole number"});
  expect_input_error(
      [] { app::parse_run_config("experimental: {tune_mode: both}\n", "c.yaml"); },
      {"c.yaml:1", "experimental.tune_mode", "learned, fixed, filter_noise, network"});
  expect_input_error([] { app::parse_run_config("experimental: {tune_step: 0}\n", "c.yaml"); },
                     {"experimental.tune_step", "positive"});
}
