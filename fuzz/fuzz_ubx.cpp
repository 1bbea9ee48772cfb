// u-blox UBX logs (NAV-PVT among other frames and NMEA): the file reader, and the scanner fed in
// chunks whose size the first byte picks (the frames then straddle the chunk boundaries).
#include "fuzz_common.hpp"
#include "io/formats/ubx.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto bytes = dkf::fuzz::as_text(data, size);
  const auto file = dkf::fuzz::write_temp("log.ubx", bytes);
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_ubx(file, {}); });
  dkf::io::ReceiverData out;
  dkf::io::UbxDecoder dec({});
  dkf::io::ReceiverScanner scanner(
      [&](std::uint8_t cls, std::uint8_t id, std::string_view payload, std::size_t offset) {
        dec.frame(cls, id, payload, offset, out);
      },
      [&](std::string_view body, std::size_t) { dec.sentence(body, out); });
  const std::size_t chunk = size > 0 ? 1 + data[0] % 64 : 1;
  for (std::size_t i = 0; i < size; i += chunk) scanner.feed(bytes.substr(i, chunk));
  scanner.finish();
  return 0;
}
