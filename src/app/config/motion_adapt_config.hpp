#pragma once
// The motion_adapt: section of a run configuration (docs/motion.md, "Online adaptation"): the
// online adaptation of the motion measurements, off by default.
#include <yaml-cpp/yaml.h>

#include "io/common/yaml_reader.hpp"
#include "motion/adaptive_source.hpp"

namespace dkf::app {

/// Parses section n into opt (keys it does not give keep opt's values); InputError naming the file,
/// line and key for an unknown key or a value out of range.
void parse_motion_adapt(const YAML::Node& n, const io::YamlReader& r, motion::AdaptOptions& opt);

}  // namespace dkf::app
