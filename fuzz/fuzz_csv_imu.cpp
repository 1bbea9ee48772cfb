// The YAML-described CSV IMU reader, in the raw MEMS layout of the rtklibexplorer drive (g, deg/s,
// a millisecond tick, axes turned) and as increments in seconds; the tag-timed form is covered by
// the time-tag target and the tests.
#include "fuzz_common.hpp"
#include "io/formats/csv_imu.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = dkf::fuzz::write_temp("imu.csv", dkf::fuzz::as_text(data, size));
  dkf::io::CsvImuFormat raw;
  raw.accel_columns = {0, 1, 2};
  raw.gyro_columns = {3, 4, 5};
  raw.time_column = 6;
  raw.accel_unit = dkf::io::CsvImuFormat::AccelUnit::kG;
  raw.gyro_unit = dkf::io::CsvImuFormat::GyroUnit::kDps;
  raw.time_unit_s = 1e-3;
  raw.axes = {-1, 2, -3};
  raw.skip_malformed_lines = true;
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_csv_imu(file, raw); });
  dkf::io::CsvImuFormat inc;
  inc.kind = dkf::ImuSample::Kind::kIncrement;
  inc.accel_unit = dkf::io::CsvImuFormat::AccelUnit::kMps;
  inc.gyro_unit = dkf::io::CsvImuFormat::GyroUnit::kRad;
  inc.header_lines = 1;
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_csv_imu(file, inc); });
  return 0;
}
