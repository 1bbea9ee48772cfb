#pragma once
// The data.format: files section of a run configuration (docs/configuration.md): which file holds
// each stream and in which format. Internal to app/config/config.cpp, apart for size.
#include <filesystem>

#include "app/config/config.hpp"
#include "io/common/yaml_reader.hpp"

namespace dkf::app {

/// Parses data.imu / data.gnss / data.reference / data.gps_week of mapping d into fc; relative
/// paths are taken relative to base (the YAML file's folder).
void parse_files_section(const io::YamlReader& r, const YAML::Node& d, io::FilesConfig& fc,
                         const std::filesystem::path& base);

}  // namespace dkf::app
