#pragma once
// The YAML configuration of a filter run (docs/configuration.md lists every key, its unit and
// default). Unknown keys and values of the wrong type are errors that name the file, the line and
// the key.
#include <filesystem>
#include <string>
#include <vector>

#include "filter/runner.hpp"
#include "io/kitti.hpp"

namespace dkf::io {

struct DataConfig {
  std::string format = "kitti_oxts";  ///< kitti_oxts | kitti_csv | dkf_csv
  std::filesystem::path path;
  KittiOptions kitti;
};

struct StudyConfig {
  bool enabled = true;
  std::vector<double> lengths_s{10.0, 20.0, 30.0, 60.0};
  int per_length = 10;
  double first_start_s =
      30.0;  ///< no outage starts before the filter has had this long to converge
};

struct RunConfig {
  std::filesystem::path source;  ///< the YAML file (empty: defaults)
  DataConfig data;
  filter::RunOptions run;
  StudyConfig study;
  std::filesystem::path output_dir = "results/ekf";
};

/// Defaults: OXTS RT3003-class noise (data/kitti/extract_100hz/NOTES-consistency.md).
RunConfig default_run_config();

/// Loads a YAML file over the defaults. Relative data paths are taken relative to the current
/// directory.
RunConfig load_run_config(const std::filesystem::path& file);
RunConfig parse_run_config(const std::string& yaml_text, const std::string& source_name);

/// "100:30,250:30" (start_s:length_s, comma-separated) -> outages; throws InputError naming the
/// option.
std::vector<filter::Outage> parse_outage_list(const std::string& text,
                                              const std::string& option_name);

/// Loads the data set a configuration names.
Dataset load_dataset(const DataConfig& cfg);

}  // namespace dkf::io
