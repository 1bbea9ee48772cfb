#include "app/motion/motion_factory.hpp"

#include "io/model/motion_model_file.hpp"

namespace dkf::app {

MotionFactory learned_motion_factory(const std::filesystem::path& model_name_or_path,
                                     const motion::MotionUse& use, double imu_rate_hz,
                                     const std::string& data_name,
                                     motion::FilterNoiseCalibration* filter_noise) {
  auto model =
      std::make_shared<const motion::MotionModel>(io::read_motion_model(model_name_or_path));
  model->check_rate(imu_rate_hz, model_name_or_path.string(), data_name);
  if (filter_noise) *filter_noise = model->filter_noise;
  const std::string model_name = model_name_or_path.string();
  return [model, use, model_name, data_name]() {
    auto source = std::make_unique<motion::LearnedMotion>(*model, use);
    source->check_inputs(model_name, data_name);
    return source;
  };
}

}  // namespace dkf::app
