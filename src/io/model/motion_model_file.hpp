#pragma once
// Motion model files: the conv-net kind of the dkf model format (docs/model-format.md) whose
// metadata says it is a motion model (motion/motion_model.hpp), written atomically.
#include <filesystem>

#include "motion/motion_model.hpp"

namespace dkf::io {

/// Stores the model's metadata and writes it; throws InputError naming the path.
void write_motion_model(const std::filesystem::path& path, motion::MotionModel model);
/// A file, or the name of a shipped model (io/model/shipped_models.hpp). Throws InputError naming
/// the path and what is wrong: not a model file, another kind of model, another input or output
/// layout or IMU axes, a damaged file, an unknown shipped name.
motion::MotionModel read_motion_model(const std::filesystem::path& name_or_path);

}  // namespace dkf::io
