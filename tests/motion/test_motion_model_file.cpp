// Motion model files: a round trip keeps the network, its head and vehicle frame (axes and
// constrained point); a file of
// another kind, another layout or another IMU rate is refused naming the file and the mismatch.
#include <gtest/gtest.h>

#include <filesystem>

#include "../io/test_util.hpp"
#include "common/error.hpp"
#include "common/rotation.hpp"
#include "io/model/model_file.hpp"
#include "io/model/motion_model_file.hpp"

using namespace dkf;

namespace {

// One folder per process: ctest runs each test as its own process, in parallel, and two tests
// that wrote the same shared path raced (CI of session 9 read another test's file).
std::filesystem::path temp(const std::string& name) {
  static const test::TempDir dir;
  return dir.path() / name;
}

motion::MotionModel small_model() {
  learn::ConvNetSpec spec;
  spec.input_channels = 6;
  spec.head_size = motion::kHeadSize;
  spec.layers = {{8, 5, 1}, {8, 5, 3}};
  motion::MotionModel m{learn::ConvNet<float>(spec, 7),
                        motion::HeadSpec{},
                        dcm_from_euler(Eigen::Vector3d(0.0, 0.01, -0.02)).transpose(),
                        Eigen::Vector3d(0.6875, -0.03125, 0.25),
                        100.0,
                        {},
                        {}};
  m.head.speed_mean_mps = 9.5;
  m.head.speed_std_mps = 3.25;
  m.net.input_normalizer.mean = learn::Vec<float>::Constant(6, 0.5f);
  m.net.input_normalizer.std = learn::Vec<float>::Constant(6, 2.0f);
  return m;
}

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// A small model whose metadata key holds each of bad in turn: every one refused naming the file
/// and the key.
void expect_refused(const std::string& key, std::initializer_list<std::string> bad) {
  for (const std::string& v : bad) {
    motion::MotionModel b = small_model();
    b.store_metadata();
    b.net.metadata[key] = v;
    const auto f = temp("bad_metadata.dkfm");
    io::write_model_file(f, b.net);
    const std::string e = error_of([&] { io::read_motion_model(f); });
    EXPECT_NE(e.find(f.string()), std::string::npos) << key << " = " << v;
    EXPECT_NE(e.find(key), std::string::npos) << key << " = " << v;
  }
}

}  // namespace

TEST(MotionModelFile, RoundTripKeepsEverything) {
  const auto path = temp("m.dkfm");
  const motion::MotionModel m = small_model();
  io::write_motion_model(path, m);
  const motion::MotionModel r = io::read_motion_model(path);
  EXPECT_EQ(r.net.parameters(), m.net.parameters());
  EXPECT_EQ(r.net.input_normalizer.std, m.net.input_normalizer.std);
  EXPECT_LT((r.C_bv - m.C_bv).norm(), 1e-15);
  EXPECT_EQ(r.lever_b_m, m.lever_b_m);
  EXPECT_EQ(r.head.speed_std_mps, 3.25);
  EXPECT_EQ(r.imu_rate_hz, 100.0);
  EXPECT_EQ(r.net.receptive_field(), 17);
}

TEST(MotionModelFile, RefusesOtherKindsLayoutsAndRates) {
  // A conv net that is not a motion model.
  const auto plain = temp("plain.dkfm");
  learn::ConvNetSpec spec;
  spec.head_size = motion::kHeadSize;
  io::write_model_file(plain, learn::ConvNet<float>(spec, 1));
  EXPECT_NE(error_of([&] { io::read_motion_model(plain); }).find("not a motion model"),
            std::string::npos);
  // A recurrent model file.
  const auto rnn = temp("rnn.dkfm");
  io::write_model_file(rnn, learn::SequenceModel<float>(learn::ModelSpec{}, 1));
  EXPECT_NE(error_of([&] { io::read_motion_model(rnn); }).find(rnn.string()), std::string::npos);
  // Another input layout.
  motion::MotionModel m = small_model();
  m.store_metadata();
  m.net.metadata["motion.inputs"] = "gyro_x_radps,gyro_y_radps";
  const auto other = temp("other.dkfm");
  io::write_model_file(other, m.net);
  const std::string e = error_of([&] { io::read_motion_model(other); });
  EXPECT_NE(e.find(other.string()), std::string::npos);
  EXPECT_NE(e.find("trained for the inputs"), std::string::npos);
  // Another rate.
  const motion::MotionModel ok = small_model();
  EXPECT_NE(error_of([&] { ok.check_rate(10.0, "m.dkfm", "drive"); }).find("100 Hz"),
            std::string::npos);
  EXPECT_TRUE(error_of([&] { ok.check_rate(100.4, "m.dkfm", "drive"); }).empty());
}

TEST(MotionModelFile, SigmaCalibrationTravelsAndBadOnesAreRefused) {
  const auto path = temp("calibrated.dkfm");
  motion::MotionModel m = small_model();
  m.nhc_calibration.log_scale = Eigen::Vector2d(1.25, -0.5);
  m.nhc_calibration.exponent = Eigen::Vector2d(0.375, 0.0);
  io::write_motion_model(path, m);
  const motion::MotionModel r = io::read_motion_model(path);
  EXPECT_EQ(r.nhc_calibration.log_scale, m.nhc_calibration.log_scale);
  EXPECT_EQ(r.nhc_calibration.exponent, m.nhc_calibration.exponent);
  // A model without one reads as the identity (files written before calibrations existed).
  const auto plain = temp("uncalibrated.dkfm");
  io::write_motion_model(plain, small_model());
  EXPECT_TRUE(io::read_motion_model(plain).nhc_calibration.identity());
  // Out of range or malformed: refused naming the file and the key.
  expect_refused("motion.nhc_calibration",
                 {"1,1,1", "9,1,0,1", "0,-0.5,0,1", "0,1,0,4", "0,1,0,nan"});
}

TEST(MotionModelFile, FilterNoiseFactorsTravelAndBadOnesAreRefused) {
  const auto path = temp("noise_calibrated.dkfm");
  motion::MotionModel m = small_model();
  m.filter_noise.log_scale = Eigen::Vector4d(0.75, -1.5, 2.25, -0.125);
  io::write_motion_model(path, m);
  EXPECT_EQ(io::read_motion_model(path).filter_noise.log_scale, m.filter_noise.log_scale);
  const auto plain = temp("noise_uncalibrated.dkfm");
  io::write_motion_model(plain, small_model());
  EXPECT_TRUE(io::read_motion_model(plain).filter_noise.identity());
  expect_refused("motion.filter_noise_calibration",
                 {"0,0,0", "0,0,0,0,0", "6,0,0,0", "0,0,-5.5,0", "0,x,0,0"});
}

TEST(MotionModelFile, LeverArmIsOptionalAndBadOnesAreRefused) {
  // Files written before the constrained point was estimated read with the IMU as that point.
  motion::MotionModel old = small_model();
  old.store_metadata();
  old.net.metadata.erase("motion.lever_b_m");
  const auto path = temp("no_lever.dkfm");
  io::write_model_file(path, old.net);
  EXPECT_EQ(io::read_motion_model(path).lever_b_m, Eigen::Vector3d::Zero());
  expect_refused("motion.lever_b_m", {"1,2", "0.5,0,0,1", "12,0,0", "0,inf,0", "0,x,0"});
}
