#pragma once
// The report folder of `dkf experiment` (docs/dkf.md): summary.json, summary.md, outages.csv,
// one_step_windows.csv, training_history.csv and the trained models under models/.
#include <filesystem>
#include <string>

#include "dkf/deep_job.hpp"

namespace dkf::io {

void write_deep_report(const std::filesystem::path& dir, const deep::DeepJobResult& r,
                       const std::string& dataset, const std::string& config,
                       const std::string& command_line);
std::string deep_summary_text(const deep::DeepJobResult& r, const std::string& dataset);

}  // namespace dkf::io
