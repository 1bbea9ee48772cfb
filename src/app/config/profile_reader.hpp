#pragma once
// YAML motion profiles and simulation configurations (docs/simulator.md lists every key and its
// unit). Errors name the file, the line and the key path (e.g. "city.yaml:14:
// segments[3].turn.radius_m: must be positive"); unknown keys are errors, so that a typo never
// silently keeps a default.
#include <filesystem>
#include <string>

#include "sim/motion_profile.hpp"
#include "sim/simulate.hpp"

namespace dkf::app {

/// A profile file: name, start {lat_deg, lon_deg, h_m, yaw_deg, speed_mps}, segments [...], repeat.
/// The profile is compiled once (sim::Trajectory) so that a segment that cannot be driven is
/// reported at its line.
sim::MotionProfile load_motion_profile(const std::filesystem::path& file);
sim::MotionProfile parse_motion_profile(const std::string& yaml_text,
                                        const std::string& source_name);

/// A simulation configuration: profile (a file, relative to the configuration's folder, or inline),
/// repeat, seed, duration_s, imu {...}, thermal {...}, gnss {...}.
sim::SimConfig load_sim_config(const std::filesystem::path& file);
sim::SimConfig parse_sim_config(const std::string& yaml_text, const std::string& source_name,
                                const std::filesystem::path& base_dir);

}  // namespace dkf::app
