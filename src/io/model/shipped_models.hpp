#pragma once
// The motion models shipped with dkf (models/ in the source tree, share/dkf/models once installed),
// named in a configuration by their name (`motion: model: kitti_car_100hz`) instead of a path.
#include <filesystem>
#include <string>
#include <vector>

namespace dkf::io {

/// Where shipped models are looked for, in order: $DKF_MODELS_DIR (when set), share/dkf/models
/// beside the running program's bin/ (an installed tree), the source tree's models/ (the program
/// in the build tree).
std::vector<std::filesystem::path> shipped_model_dirs();
/// The names (file stems of NAME.dkfm) found in shipped_model_dirs(), sorted, without repeats.
std::vector<std::string> shipped_model_names();
/// A model as the user gave it: an existing file as it is; else a bare name (no folder, no
/// extension) as the shipped model of that name. Throws InputError naming the value, the folders
/// searched and the shipped names when a bare name is not one of them. Any other value comes back
/// unchanged (its reader says what is wrong with it).
std::filesystem::path resolve_motion_model(const std::filesystem::path& name_or_path);

}  // namespace dkf::io
