#include "cli/motion_plugin.hpp"

#include <fmt/format.h>

#include <system_error>

#include "app/motion/motion_factory.hpp"
#include "common/error.hpp"
#include "io/model/motion_model_file.hpp"
#include "io/model/shipped_models.hpp"

namespace dkf::cli {

CLI::Validator motion_model_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          std::error_code ec;
          if (!std::filesystem::is_regular_file(io::resolve_motion_model(s), ec))
            return "File does not exist: " + s;
        } catch (const InputError& e) {
          return e.what();
        }
        return "";
      },
      "FILE|NAME");
}

void set_motion_model(app::RunConfig& cfg, const std::string& path) {
  if (path.empty()) return;
  if (!cfg.motion) {
    cfg.motion = app::MotionConfig{};
    cfg.motion->use.max_gap_s = cfg.run.filter.max_imu_gap_s;
  }
  cfg.motion->model = path;
}

MotionFactory learned_motion(const app::RunConfig& cfg, double imu_rate_hz,
                             const std::string& data_name,
                             motion::FilterNoiseCalibration* filter_noise) {
  if (!cfg.motion) return {};
  return app::learned_motion_factory(cfg.motion->model, cfg.motion->use, imu_rate_hz, data_name,
                                     filter_noise);
}

std::string describe_filter_noise(const motion::FilterNoiseCalibration& c) {
  const Eigen::Vector4d f = c.factors();
  return fmt::format(
      "IMU error model scaled by the motion model's factors: ARW x{:.3g}, VRW x{:.3g}, gyro bias "
      "x{:.3g}, accelerometer bias x{:.3g}",
      f(0), f(1), f(2), f(3));
}

}  // namespace dkf::cli
