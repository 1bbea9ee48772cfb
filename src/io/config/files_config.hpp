#pragma once
// The data.format: files section of a run configuration (docs/configuration.md): which file holds
// each stream and in which format. Internal to io/config/config.cpp, apart for size.
#include <filesystem>

#include "io/common/yaml_reader.hpp"
#include "io/config/config.hpp"

namespace dkf::io {

/// Parses data.imu / data.gnss / data.reference / data.gps_week of mapping d into fc; relative
/// paths are taken relative to base (the YAML file's folder).
void parse_files_section(const YamlReader& r, const YAML::Node& d, FilesConfig& fc,
                         const std::filesystem::path& base);

}  // namespace dkf::io
