#pragma once
// Files only a simulation can write: the hidden truth of the IMU errors beside the data set.
#include <filesystem>
#include <vector>

#include "sim/imu_errors.hpp"

namespace dkf::io {

/// hidden.csv: t_s,temperature_C,bgx_radps,bgy_radps,bgz_radps,bax_mps2,bay_mps2,baz_mps2, one row
/// per IMU record: the temperature and the total additive bias (every bias term, thermal included;
/// not the white noise) that the record carries. Written atomically.
void write_hidden_csv(const std::vector<sim::ImuErrorTrace>& trace,
                      const std::filesystem::path& file);

}  // namespace dkf::io
