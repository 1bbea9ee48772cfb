// The KITTI timestamp parser ("YYYY-MM-DD HH:MM:SS.nnnnnnnnn"), one line of timestamps.txt.
#include <cmath>

#include "fuzz_common.hpp"
#include "io/formats/kitti.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dkf::fuzz::expect_input_error_only([&] {
    const double t =
        dkf::io::parse_kitti_timestamp(dkf::fuzz::as_text(data, size), {"timestamps.txt", 1});
    // Years are limited to 1900..2200, so an accepted timestamp is a finite number of seconds.
    if (!std::isfinite(t)) __builtin_trap();
  });
  return 0;
}
