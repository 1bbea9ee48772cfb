// The KITTI 100 Hz extract reader (read_kitti_csv), column mapping, range checks and GNSS
// decimation.
#include "fuzz_common.hpp"
#include "io/formats/kitti.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = dkf::fuzz::write_temp("kitti.csv", dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] {
    dkf::io::KittiOptions opt;
    const auto ds = dkf::io::read_kitti_csv(file, opt);
    // Every data row that parses becomes an IMU sample; the GNSS fixes are a subset of the rows.
    if (ds.gnss.size() > ds.imu.size()) __builtin_trap();
  });
  return 0;
}
