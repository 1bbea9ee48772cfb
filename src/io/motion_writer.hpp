#pragma once
// motion.csv: the motion pseudo-measurements a run applied, one row per update (docs/formats.md).
#include <filesystem>
#include <string>

#include "eval/ekf_job.hpp"

namespace dkf::io {

std::string motion_csv(const eval::JobResult& r);
/// Writes dir/motion.csv atomically.
void write_motion_csv(const std::filesystem::path& dir, const eval::JobResult& r);

}  // namespace dkf::io
