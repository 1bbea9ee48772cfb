#pragma once
// The learned motion measurements of a run, for the commands that run the filter (dkf ekf, dkf
// run): the model named by --motion-model or the motion: section, read once and checked against the
// data's IMU rate, and a factory that gives every filter (and every outage-study branch) its own
// source.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "app/config/config.hpp"
#include "filter/motion_source.hpp"
#include "motion/filter_noise_calibration.hpp"

namespace dkf::cli {

/// The check of a motion-model option: an existing file, or the name of a shipped model
/// (io/model/shipped_models.hpp), whose message lists the shipped names.
CLI::Validator motion_model_check();

using MotionFactory = std::function<std::unique_ptr<filter::MotionSource>()>;

/// --motion-model: sets cfg.motion->model (creating the section with its defaults); nothing for an
/// empty path.
void set_motion_model(app::RunConfig& cfg, const std::string& path);

/// With a motion section: reads the model (InputError naming the file for a wrong kind, layout, or
/// a rate other than the data's imu_rate_hz, named data_name) and returns the factory; an empty
/// factory without one.
/// filter_noise (when given) receives the factors of the IMU error model the model carries
/// (motion::FilterNoiseCalibration), which the caller applies to the run's options.
MotionFactory learned_motion(const app::RunConfig& cfg, double imu_rate_hz,
                             const std::string& data_name,
                             motion::FilterNoiseCalibration* filter_noise = nullptr);

/// One line for the summary and the terminal: the factors applied.
std::string describe_filter_noise(const motion::FilterNoiseCalibration& c);

}  // namespace dkf::cli
