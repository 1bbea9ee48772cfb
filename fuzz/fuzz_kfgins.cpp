// KF-GINS text files: IMU increments, GNSS positions, navigation results (each reader gets the same
// input).
#include "fuzz_common.hpp"
#include "io/formats/kfgins.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = dkf::fuzz::write_temp("kfgins.txt", dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_kfgins_imu(file); });
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_kfgins_gnss(file); });
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_kfgins_nav(file); });
  return 0;
}
