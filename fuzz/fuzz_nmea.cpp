// NMEA 0183 logs (GGA, RMC, VTG, ZDA, GST among other sentences and UBX frames), with and without
// a start date.
#include "fuzz_common.hpp"
#include "io/formats/nmea.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = dkf::fuzz::write_temp("log.nmea", dkf::fuzz::as_text(data, size));
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_nmea(file, {}); });
  dkf::io::NmeaOptions dated;
  dated.date = dkf::io::CivilDate{2025, 8, 28};
  dated.velocity = dkf::io::NmeaOptions::Velocity::kNone;
  dkf::fuzz::expect_input_error_only([&] { (void)dkf::io::read_nmea(file, dated); });
  return 0;
}
