#pragma once
// One row of each per-epoch results file (docs/formats.md), appended to a buffer: the streaming
// ResultsWriter and the whole-file functions format through these, so both write the same bytes.
#include <optional>
#include <string>

#include "pipeline/job.hpp"

namespace dkf::io {

extern const char* const kSolutionCsvHeader;
/// solution.csv's header when the data set's times are on GPST: gps_week, gps_tow_s and utc_unix_s
/// (POSIX seconds, UTC) follow time_s (the rest as kSolutionCsvHeader).
extern const char* const kSolutionCsvHeaderGpsTime;
extern const char* const kBiasesCsvHeader;
extern const char* const kErrorsCsvHeader;

/// gps_origin_s: GPS seconds (since 1980-01-06) of t_s = 0; with it the row carries the GPS week
/// and time of week and the UTC after time_s (kSolutionCsvHeaderGpsTime).
void append_solution_row(std::string& out, const filter::EpochRecord& e,
                         std::optional<double> gps_origin_s = std::nullopt);
void append_biases_row(std::string& out, const filter::EpochRecord& e);
/// Nothing for an epoch without a reference (err.valid false).
void append_errors_row(std::string& out, const filter::EpochRecord& e,
                       const pipeline::EpochError& err);
/// KF-GINS's ImuErr.txt: time (seconds of week), gyro bias (deg/h) x y z, accel bias (mGal) x y z.
/// KF-GINS adds scale factors; dkf estimates none, so there are 7 columns.
void append_kfgins_imu_err_row(std::string& out, const filter::EpochRecord& e,
                               std::optional<double> gps_origin_s);

}  // namespace dkf::io
