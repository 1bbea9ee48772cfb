#include "io/model/motion_model_file.hpp"

#include "io/model/model_file.hpp"
#include "io/model/shipped_models.hpp"

namespace dkf::io {

void write_motion_model(const std::filesystem::path& path, motion::MotionModel model) {
  model.store_metadata();
  write_model_file(path, model.net);
}

motion::MotionModel read_motion_model(const std::filesystem::path& name_or_path) {
  const std::filesystem::path path = resolve_motion_model(name_or_path);
  return motion::MotionModel::from_network(read_conv_net_file(path), path.string());
}

}  // namespace dkf::io
