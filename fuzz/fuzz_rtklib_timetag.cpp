// RTKLIB binary time-tag files (.tag): header, start time, (tick, file position) pairs.
#include "fuzz_common.hpp"
#include "io/formats/rtklib_timetag.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = dkf::fuzz::write_temp("log.tag", dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_rtklib_timetag(file); });
  return 0;
}
