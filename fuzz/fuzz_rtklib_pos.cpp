// RTKLIB position solutions (.pos): with and without velocity columns, either time form.
#include "fuzz_common.hpp"
#include "io/formats/rtklib_pos.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = dkf::fuzz::write_temp("sol.pos", dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_rtklib_pos(file, {}); });
  return 0;
}
