#pragma once
// Reads a results folder's solution.csv (written by results_writer.cpp; docs/formats.md) back into
// navigation states, e.g. to evaluate a run after the fact (dkf eval odometry).
#include <filesystem>
#include <string_view>
#include <vector>

#include "common/nav_state.hpp"

namespace dkf::io {

/// The states of solution.csv: time_s, lat_deg, lon_deg, h_m, roll_deg, pitch_deg, yaw_deg are
/// required (vn_mps, ve_mps, vd_mps are read when present); other columns are ignored. Throws
/// InputError naming the file and line for a missing column, a non-numeric or out-of-range value,
/// or a time that does not increase.
std::vector<NavState> read_solution_csv(const std::filesystem::path& file);

/// Same, from text in memory (source_name is used in messages).
std::vector<NavState> parse_solution_csv(std::string_view text, const std::string& source_name);

}  // namespace dkf::io
