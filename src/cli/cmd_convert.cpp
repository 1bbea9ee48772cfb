// dkf convert: GNSS fixes (an RTKLIB .pos) written as a receiver's log, NMEA 0183 or UBX NAV-PVT,
// optionally with seeded faults, to make receiver-input fixtures (docs/formats.md).
#include <fmt/core.h>

#include <sstream>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "io/formats/receiver_writer.hpp"
#include "io/formats/rtklib_pos.hpp"

namespace cmd_convert {
namespace {

struct Options {
  std::string pos;
  std::string out;
  std::string format;
  std::string faults;
  long long seed = 1;
};

// "bad_checksum=3,truncated=2,garbage=4,foreign=5"
dkf::io::ReceiverFaults parse_faults(const std::string& text) {
  dkf::io::ReceiverFaults f;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    std::size_t used = 0;
    long long n = -1;
    if (eq != std::string::npos) try {
        n = std::stoll(item.substr(eq + 1), &used);
      } catch (const std::exception&) {
        n = -1;
      }
    if (eq == std::string::npos || n < 0 || used != item.size() - eq - 1)
      throw dkf::InputError(
          fmt::format("--faults: '{}' is not KIND=COUNT (a whole number >= 0)", item));
    const std::string kind = item.substr(0, eq);
    const auto count = static_cast<std::size_t>(n);
    if (kind == "bad_checksum")
      f.bad_checksum = count;
    else if (kind == "truncated")
      f.truncated = count;
    else if (kind == "garbage")
      f.garbage = count;
    else if (kind == "foreign")
      f.foreign = count;
    else
      throw dkf::InputError(fmt::format(
          "--faults: '{}' is not one of bad_checksum, truncated, garbage, foreign", kind));
  }
  return f;
}

void run(const Options& o) {
  // The file's own sigmas (factor 1, no floors): the receiver reader applies its weights.
  dkf::io::RtklibPosOptions raw;
  raw.quality_factor.fill(1.0);
  raw.floor_m.setZero();
  raw.floor_v_mps.setZero();
  const dkf::io::RtklibPosData pos = dkf::io::read_rtklib_pos(o.pos, raw);
  dkf::io::ReceiverFaults faults =
      o.faults.empty() ? dkf::io::ReceiverFaults{} : parse_faults(o.faults);
  faults.seed = static_cast<std::uint64_t>(o.seed);
  const auto format =
      o.format == "nmea" ? dkf::io::ReceiverFormat::kNmea : dkf::io::ReceiverFormat::kUbx;
  const dkf::io::ReceiverWriteReport r =
      dkf::io::write_receiver_log(o.out, pos.fixes, format, faults);
  fmt::print(
      "convert: {} epochs of {} written as {} to {} ({} bytes)\n"
      "convert: injected {} bad checksums, {} cut-short messages ({} epochs lost their position), "
      "{} garbage runs ({} bytes expected as garbage), {} foreign UBX frames, {} foreign NMEA "
      "sentences (seed {})\n",
      r.epochs, o.pos, o.format, o.out, r.bytes, r.bad_checksum, r.truncated, r.position_lost,
      r.garbage_runs, r.expected_garbage_bytes, r.foreign_ubx, r.foreign_nmea, o.seed);
}

const dkf::cli::RegisterCommand reg("convert", [](CLI::App& root) {
  auto o = std::make_shared<Options>();
  auto* c = root.add_subcommand(
      "convert",
      "Write GNSS fixes (an RTKLIB .pos) as a receiver log, NMEA 0183 (GGA RMC VTG GST) or UBX "
      "NAV-PVT, with seeded faults for testing the receiver readers");
  c->add_option("--pos", o->pos, "RTKLIB .pos solution to convert")->required();
  c->add_option("--out", o->out, "output log")->required();
  c->add_option("--format", o->format, "nmea or ubx")
      ->required()
      ->check(CLI::IsMember({"nmea", "ubx"}));
  c->add_option("--faults", o->faults,
                "faults to inject, e.g. bad_checksum=3,truncated=2,garbage=4,foreign=5");
  c->add_option("--seed", o->seed, "seed of the fault placement (default 1)");
  c->callback([o] { run(*o); });
});

}  // namespace
}  // namespace cmd_convert
