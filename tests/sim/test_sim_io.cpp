// Simulation configuration and profile files: the shipped ones load and agree with the code, errors
// name the file, line and key, and a simulated data set round-trips through the project's CSV
// format.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/config/profile_reader.hpp"
#include "common/error.hpp"
#include "eval/filter_check.hpp"
#include "io/formats/dkf_csv.hpp"
#include "sim/scenarios.hpp"

using namespace dkf;
namespace fs = std::filesystem;

namespace {

fs::path source_dir() {
  return fs::path(DKF_SOURCE_DIR);
}

std::string error_of(const std::string& yaml) {
  try {
    app::parse_motion_profile(yaml, "p.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string config_error_of(const std::string& yaml) {
  try {
    app::parse_sim_config(yaml, "s.yaml", source_dir() / "config" / "sim");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SimIo, ShippedCityProfileIsTheCityDriveOfTheTests) {
  const sim::MotionProfile a = app::load_motion_profile(source_dir() / "config/profiles/city.yaml");
  const sim::MotionProfile b = sim::city_drive();
  ASSERT_EQ(a.segments.size(), b.segments.size());
  EXPECT_NEAR(a.start.lat_rad, b.start.lat_rad, 1e-15);
  const sim::Trajectory ta(a), tb(b);
  EXPECT_NEAR(ta.duration_s(), tb.duration_s(), 1e-9);
  for (double t = 0.0; t < ta.duration_s(); t += 7.3)
    EXPECT_LT((ta(t).v_n - tb(t).v_n).norm(), 1e-9) << t;
}

TEST(SimIo, AllShippedProfilesAndConfigsLoad) {
  for (const char* p : {"city", "highway", "kitti_0034_like"}) {
    const sim::MotionProfile prof =
        app::load_motion_profile(source_dir() / "config/profiles" / (std::string(p) + ".yaml"));
    const sim::Trajectory t(prof);
    std::printf("profile %-16s %3zu segments, %6.1f s\n", p, prof.segments.size(), t.duration_s());
    EXPECT_GT(t.duration_s(), 300.0) << p;
  }
  int n = 0;
  for (const auto& e : fs::directory_iterator(source_dir() / "config/sim")) {
    if (e.path().extension() != ".yaml") continue;
    const sim::SimConfig c = app::load_sim_config(e.path());
    EXPECT_GT(c.imu_rate_hz, 0.0) << e.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(SimIo, ProfileErrorsNameFileLineAndKey) {
  const std::string head = "name: x\nstart: {lat_deg: 49, lon_deg: 8, h_m: 100}\nsegments:\n";
  std::string e = error_of(
      head +
      "  - accelerate: {to_mps: 10, duration_s: 5}\n  - turn: {angle_deg: 90, radius_m: -3}\n");
  EXPECT_NE(e.find("p.yaml:5: segments[1].turn.radius_m: must be positive"), std::string::npos)
      << e;
  e = error_of(head + "  - turn: {angle_deg: 90, rate_dps: 10}\n");
  EXPECT_NE(e.find("p.yaml:4: segments[0]: cannot turn at standstill"), std::string::npos) << e;
  e = error_of(head + "  - cruise: {duration_s: 5, speed: 3}\n");
  EXPECT_NE(e.find("p.yaml:4: segments[0].cruise.speed: unknown key"), std::string::npos) << e;
  e = error_of(head + "  - drift: {duration_s: 5}\n");
  EXPECT_NE(e.find("unknown segment type 'drift'"), std::string::npos) << e;
  e = error_of(
      "name: x\nstart: {lat_deg: 95, lon_deg: 8, h_m: 100}\nsegments:\n  - stop: {dwell_s: 1}\n");
  EXPECT_NE(e.find("p.yaml:2: start.lat_deg"), std::string::npos) << e;
  e = error_of("name: x\nstart: {lat_deg: 49, lon_deg: 8, h_m: 100\n");
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(SimIo, ConfigErrorsNameFileLineAndKey) {
  const std::string head = "profile: ../profiles/city.yaml\n";
  std::string e = config_error_of(head + "imu:\n  grade: navigation\n");
  EXPECT_NE(e.find("s.yaml:3: imu.grade: unknown grade 'navigation'"), std::string::npos) << e;
  e = config_error_of(head + "imu:\n  gyro: {arw_deg_sqrt_h: -1}\n");
  EXPECT_NE(e.find("s.yaml:3: imu.gyro.arw_deg_sqrt_h: must not be negative"), std::string::npos)
      << e;
  e = config_error_of(head + "imu:\n  accel: {arw_deg_sqrt_h: 0.1}\n");
  EXPECT_NE(e.find("imu.accel.arw_deg_sqrt_h: unknown key"), std::string::npos) << e;
  e = config_error_of(head + "gnss:\n  outages:\n    - {start_s: 10}\n");
  EXPECT_NE(e.find("s.yaml:4: gnss.outages[0]: start_s and duration_s are required"),
            std::string::npos)
      << e;
  e = config_error_of("profile: no_such_profile.yaml\n");
  EXPECT_NE(e.find("s.yaml:1: profile:"), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_profile.yaml: no such file"), std::string::npos) << e;
}

TEST(SimIo, ConfigOverridesPresetTermsInDatasheetUnits) {
  const sim::SimConfig c = app::parse_sim_config(
      "profile: ../profiles/city.yaml\nrepeat: 2\nseed: 9\nimu:\n  rate_hz: 50\n  grade: "
      "tactical\n  gyro: "
      "{arw_deg_sqrt_h: 0.5}\n",
      "s.yaml", source_dir() / "config" / "sim");
  sim::ImuErrorSpec tactical;
  sim::imu_grade_preset("tactical", tactical);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.imu_rate_hz, 50.0);
  EXPECT_EQ(c.profile.segments.size(), 2 * sim::city_drive().segments.size());
  EXPECT_NEAR(sim::gyro_to_datasheet(c.imu.gyro).arw_deg_sqrt_h, 0.5, 1e-12);
  EXPECT_EQ(c.imu.gyro.bias_sigma, tactical.gyro.bias_sigma);
  EXPECT_EQ(c.imu.accel.white_density, tactical.accel.white_density);
}

TEST(SimIo, SimulatedDataSetRoundTripsThroughDkfCsv) {
  sim::SimConfig c = app::load_sim_config(source_dir() / "config/sim/city_industrial.yaml");
  c.duration_s = 30.0;
  const sim::SimResult r = sim::simulate(c);
  const fs::path dir = fs::temp_directory_path() / ("dkf_sim_io_" + std::to_string(::getpid()));
  io::write_dataset_csv(r.data, dir);
  const Dataset back = io::read_dataset_csv(dir);
  fs::remove_all(dir);
  ASSERT_EQ(back.imu.size(), r.data.imu.size());
  ASSERT_EQ(back.gnss.size(), r.data.gnss.size());
  ASSERT_EQ(back.reference.size(), r.data.reference.size());
  EXPECT_EQ(back.imu[5].kind, ImuSample::Kind::kIncrement);
  // 17 significant digits: the IMU comes back bit for bit.
  for (std::size_t k = 0; k < back.imu.size(); ++k)
    ASSERT_EQ(back.imu[k].gyro_b, r.data.imu[k].gyro_b) << k;
  EXPECT_NEAR(back.gnss[3].lat_rad, r.data.gnss[3].lat_rad, 1e-15);
  EXPECT_NEAR(back.reference.back().h_m, r.data.reference.back().h_m, 1e-6);
}

// The hidden-variable data set does what it is for: the EKF, whose model matches every other error
// term, is consistent on it with the thermal error off (mean horizontal NEES at the outage ends
// near 2), and the thermal error leaves a systematic error its covariance does not cover (NEES
// several times larger). Shortened to 900 s at 20 Hz; 30 s outages every 90 s from 180 s (8
// outages).
TEST(SimIo, HiddenVariableErrorIsWhatTheEkfCannotModel) {
  sim::SimConfig c = app::load_sim_config(source_dir() / "config/sim/hidden_variable_drive1.yaml");
  c.duration_s = 900.0;
  c.imu_rate_hz = 20.0;
  ASSERT_TRUE(c.thermal.enabled);
  filter::EkfOptions ekf;
  ekf.imu = eval::matching_filter_model(c.imu);
  ekf.lever_arm_b_m = c.gnss.lever_arm_b_m;
  std::vector<sim::Outage> outages;
  for (double t = 180.0; t + 30.0 < 900.0; t += 90.0) outages.push_back({t, 30.0});
  auto mean_nees_h = [&](const sim::SimConfig& cfg) {
    const sim::SimResult r = sim::simulate(cfg);
    const auto res = eval::run_outage_check(r.data, r.data.reference.front(), ekf, outages);
    double s = 0.0;
    for (const auto& x : res) {
      const Eigen::Matrix2d P = x.P_pos_m2.topLeftCorner<2, 2>();
      s += x.dp_end_m.head<2>().dot(P.ldlt().solve(x.dp_end_m.head<2>()));
    }
    return s / static_cast<double>(res.size());
  };
  const double with = mean_nees_h(c);
  c.thermal.enabled = false;
  const double without = mean_nees_h(c);
  std::printf("mean horizontal NEES at 30 s outage ends: thermal on %.2f, off %.2f\n", with,
              without);
  EXPECT_LT(without, 4.0);
  EXPECT_GT(with, 2.0 * without);
}
