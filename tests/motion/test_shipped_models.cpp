// Shipped motion models: a bare name is looked up among them ($DKF_MODELS_DIR first, then the
// source tree's models/), an unknown one is refused listing the shipped names; the shipped KITTI
// car model loads by name and carries its rate, axes and mean specific force; an input of another
// rate, axes or units is refused naming both the model's and the data's values.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "../io/test_util.hpp"
#include "common/error.hpp"
#include "io/model/model_file.hpp"
#include "io/model/motion_model_file.hpp"
#include "io/model/shipped_models.hpp"
#include "motion/learned_source.hpp"

using namespace dkf;

namespace shipped_models_test {

const std::filesystem::path& models_dir() {
  static const test::TempDir dir;
  return dir.path();
}

/// A small model trained, as it were, on a level FRD IMU at rate_hz (gravity along -z).
motion::MotionModel level_model(double rate_hz) {
  learn::ConvNetSpec spec;
  spec.input_channels = 6;
  spec.head_size = motion::kHeadSize;
  spec.layers = {{4, 3, 1}};
  motion::MotionModel m;
  m.net = learn::ConvNet<float>(spec, 3);
  m.imu_rate_hz = rate_hz;
  m.net.input_normalizer.mean.resize(6);
  m.net.input_normalizer.mean << 0.0f, 0.0f, 0.0f, 0.1f, 0.0f, -9.8f;
  m.net.input_normalizer.std = learn::Vec<float>::Constant(6, 1.0f);
  return m;
}

template <class F>
std::string shipped_error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class ShippedModels : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("DKF_MODELS_DIR", models_dir().c_str(), 1);
    io::write_motion_model(models_dir() / "test_car_50hz.dkfm", level_model(50.0));
  }
};

}  // namespace shipped_models_test

using namespace shipped_models_test;

TEST_F(ShippedModels, ABareNameIsLookedUpFirstInDkfModelsDir) {
  EXPECT_EQ(io::resolve_motion_model("test_car_50hz"), models_dir() / "test_car_50hz.dkfm");
  EXPECT_EQ(io::read_motion_model("test_car_50hz").imu_rate_hz, 50.0);
  // A path is left as it is, whether or not it exists (its reader says what is wrong).
  EXPECT_EQ(io::resolve_motion_model("some/dir/test_car_50hz"), "some/dir/test_car_50hz");
  EXPECT_EQ(io::resolve_motion_model("test_car_50hz.dkfm"), "test_car_50hz.dkfm");
}

TEST_F(ShippedModels, AnUnknownNameIsRefusedListingTheShippedNames) {
  const std::string e = shipped_error_of([] { io::read_motion_model("kitti_truck_100hz"); });
  EXPECT_TRUE(has(e, "kitti_truck_100hz")) << e;
  EXPECT_TRUE(has(e, "test_car_50hz")) << e;
  EXPECT_TRUE(has(e, "kitti_car_100hz")) << e;  // the source tree's
  EXPECT_TRUE(has(e, models_dir().string())) << e;
}

TEST_F(ShippedModels, TheKittiCarModelLoadsByNameWithWhatItWasTrainedFor) {
  const auto p = io::resolve_motion_model("kitti_car_100hz");
  EXPECT_EQ(p.filename(), "kitti_car_100hz.dkfm");
  const motion::MotionModel m = io::read_motion_model("kitti_car_100hz");
  EXPECT_NEAR(m.imu_rate_hz, 100.0, 1e-6);
  EXPECT_EQ(m.imu_axes, "FRD");
  const auto f = m.mean_specific_force_b_mps2();
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->norm(), 9.8, 0.2);
  EXPECT_LT((*f)(2), -9.7);  // z down, the IMU nearly level in the car
  // A 10 Hz input is refused naming both rates, the model and the data.
  const std::string e =
      shipped_error_of([&] { m.check_rate(10.0, "kitti_car_100hz", "drive.csv"); });
  EXPECT_TRUE(has(e, "100 Hz") && has(e, "10 Hz") && has(e, "drive.csv")) << e;
  EXPECT_NO_THROW(m.check_rate(100.2, "kitti_car_100hz", "drive.csv"));
}

TEST_F(ShippedModels, AnotherAxesConventionIsRefusedAndOldFilesReadAsUnknown) {
  motion::MotionModel m = level_model(100.0);
  m.store_metadata();
  m.net.metadata["motion.imu_axes"] = "FLU";
  const auto flu = models_dir() / "flu.dkfm";
  io::write_model_file(flu, m.net);
  const std::string e = shipped_error_of([&] { io::read_motion_model(flu); });
  EXPECT_TRUE(has(e, flu.string()) && has(e, "'FLU'") && has(e, "'FRD'")) << e;
  m.net.metadata.erase("motion.imu_axes");
  const auto old = models_dir() / "old.dkfm";
  io::write_model_file(old, m.net);
  EXPECT_EQ(io::read_motion_model(old).imu_axes, "unknown");
}

TEST_F(ShippedModels, TheDatasSpecificForceMustMatchTheModelsAxesAndUnits) {
  const motion::MotionModel m = level_model(100.0);
  // A car accelerating at 3 m/s^2 and turning: still the model's axes.
  EXPECT_NO_THROW(m.check_specific_force({3.0, 1.0, -9.6}, "model.dkfm", "data.csv"));
  // z up (an FLU file read as FRD): refused naming both values and both names.
  std::string e = shipped_error_of([&] {
    m.check_specific_force({0.1, 0.0, 9.8}, "model.dkfm", "data.csv");
  });
  EXPECT_TRUE(has(e, "model.dkfm") && has(e, "data.csv") && has(e, "-9.80") && has(e, "9.80") &&
              has(e, "axes"))
      << e;
  // The IMU mounted on its side (y down).
  e = shipped_error_of([&] { m.check_specific_force({0.0, 9.8, 0.0}, "model.dkfm", "data.csv"); });
  EXPECT_TRUE(has(e, "mounting")) << e;
  // g read as m/s^2.
  e = shipped_error_of([&] { m.check_specific_force({0.0, 0.0, -1.0}, "model.dkfm", "data.csv"); });
  EXPECT_TRUE(has(e, "units") && has(e, "-1.00")) << e;
}

TEST_F(ShippedModels, TheLearnedSourceChecksItsFirstSecondsWhenAsked) {
  const motion::MotionModel m = level_model(100.0);
  const auto feed = [&](motion::LearnedMotion& s, double f_z, int records) {
    for (int k = 0; k < records; ++k) {
      ImuSample r;
      r.t_s = 0.01 * k;
      r.accel_b = Eigen::Vector3d(0.0, 0.0, f_z);
      s.observe(r);
    }
  };
  motion::LearnedMotion unchecked(m, {});
  EXPECT_NO_THROW(feed(unchecked, 9.8, 600));
  motion::LearnedMotion level(m, {});
  level.check_inputs("model.dkfm", "level.csv");
  EXPECT_NO_THROW(feed(level, -9.8, 600));
  motion::LearnedMotion flipped(m, {});
  flipped.check_inputs("model.dkfm", "flipped.csv");
  EXPECT_NO_THROW(feed(flipped, 9.8, 499));  // not yet 5 s
  const std::string e = shipped_error_of([&] {
    ImuSample r;
    r.t_s = 5.0;
    r.accel_b = Eigen::Vector3d(0.0, 0.0, 9.8);
    flipped.observe(r);
  });
  EXPECT_TRUE(has(e, "flipped.csv") && has(e, "model.dkfm")) << e;
}
