#pragma once
// The sections of a run configuration, one parser each (parse_run_config calls them in this order;
// data_sections.cpp, filter_sections.cpp, run_sections.cpp). Internal to app/config, apart for
// size. Each takes its section's mapping and sets what the section gives in c; an unknown key or
// a value out of range is an InputError naming the file, the line and the key.
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "app/config/config.hpp"
#include "io/common/yaml_reader.hpp"

namespace dkf::app {

/// data: the format and its readers' options; the data.format files paths relative to base (the
/// configuration's folder).
void parse_data_section(const io::YamlReader& r, const YAML::Node& d,
                        const std::filesystem::path& base, RunConfig& c);
/// imu: the IMU error model and the gyro lag.
void parse_imu_section(const io::YamlReader& r, const YAML::Node& m, RunConfig& c);
/// filter: the filter's options.
void parse_filter_section(const io::YamlReader& r, const YAML::Node& f, RunConfig& c);
/// experimental:, read after filter: (its adapter keys override filter.gnss_adapt_tau_s).
void parse_experimental_section(const io::YamlReader& r, const YAML::Node& x, RunConfig& c);
/// outages: the list and the periodic outages.
void parse_outages_section(const io::YamlReader& r, const YAML::Node& o, RunConfig& c);
/// study: the outage study's plan.
void parse_study_section(const io::YamlReader& r, const YAML::Node& s, RunConfig& c);
/// align: mounting, IMU time offset and alignment (parse_run_config then gives it
/// filter.lever_arm_m).
void parse_align_section(const io::YamlReader& r, const YAML::Node& a, RunConfig& c);
/// gnss_faults: the list of faults injected into the fixes.
void parse_gnss_faults_section(const io::YamlReader& r, const YAML::Node& g, RunConfig& c);
/// motion: the learned motion measurements, after filter: (its max_imu_gap_s).
void parse_motion_section(const io::YamlReader& r, const YAML::Node& m, RunConfig& c);
/// output: the results folder and its extra layouts.
void parse_output_section(const io::YamlReader& r, const YAML::Node& out, RunConfig& c);

}  // namespace dkf::app
