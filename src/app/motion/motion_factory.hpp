#pragma once
// The learned motion measurements of a run from a model file, for every consumer that runs the
// filter on a recording (dkf ekf / dkf run through cli/motion_plugin, Python's run_ekf): the model
// read once and checked against the data's IMU rate, and a factory that gives every filter (and
// every outage-study branch) its own source.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "filter/motion_source.hpp"
#include "motion/filter_noise_calibration.hpp"
#include "motion/learned_source.hpp"

namespace dkf::app {

using MotionFactory = std::function<std::unique_ptr<filter::MotionSource>()>;

/// Reads the model (a file or a shipped name; InputError naming it for a wrong kind or layout, or
/// a rate other than the data's imu_rate_hz, the data named data_name) and returns the factory.
/// filter_noise (when given) receives the IMU error model's factors the model carries.
MotionFactory learned_motion_factory(const std::filesystem::path& model_name_or_path,
                                     const motion::MotionUse& use, double imu_rate_hz,
                                     const std::string& data_name,
                                     motion::FilterNoiseCalibration* filter_noise = nullptr);

}  // namespace dkf::app
