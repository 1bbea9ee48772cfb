// dkf's own data-set tables: imu.csv, gnss.csv, truth.csv (each reader gets the same input).
#include "fuzz_common.hpp"
#include "io/formats/dkf_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = dkf::fuzz::write_temp("table.csv", dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_imu_csv(file); });
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_gnss_csv(file); });
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_truth_csv(file); });
  return 0;
}
