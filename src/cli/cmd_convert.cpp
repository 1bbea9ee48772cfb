// dkf convert: GNSS fixes (an RTKLIB .pos) written as a receiver's log, NMEA 0183 or UBX NAV-PVT,
// optionally with seeded faults, to make receiver-input fixtures (docs/formats.md); or a configured
// data set written as the record stream `dkf stream` reads, to replay a recording as a live system
// would receive it.
#include <fmt/core.h>

#include <sstream>

#include "app/config/config.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "eval/reference_track.hpp"
#include "io/common/atomic_file.hpp"
#include "io/formats/receiver_writer.hpp"
#include "io/formats/rtklib_pos.hpp"
#include "io/formats/stream_records.hpp"
#include "pipeline/job.hpp"
#include "pipeline/prepare/gnss_faults.hpp"

namespace cmd_convert {
namespace {

struct Options {
  std::string pos;
  std::string out;
  std::string format;
  std::string faults;
  long long seed = 1;
  std::string config;
  std::vector<std::string> sets;
  double gnss_delay_s = 0.0;
  bool no_init = false;
};

// The data set as the files hold it (the stream does its own alignment), its fixes with the
// configured faults, and the init line dkf ekf would start from: the reference at the first
// prepared IMU record, unless the run aligns on the track.
void write_stream(const Options& o) {
  if (!o.pos.empty() || !o.faults.empty())
    throw dkf::InputError("--format stream takes -c CONFIG, not --pos or --faults");
  if (o.config.empty()) throw dkf::InputError("--format stream needs -c CONFIG (the data set)");
  const dkf::app::RunConfig cfg =
      dkf::app::load_run_config(o.config, dkf::app::parse_set_options(o.sets));
  dkf::Dataset ds = dkf::io::read_dataset(cfg.data);
  if (!cfg.gnss_faults.empty())
    ds.gnss = dkf::pipeline::inject_gnss_faults(ds.gnss, cfg.gnss_faults);
  using A = dkf::pipeline::PrepareOptions::Align;
  const bool track =
      cfg.align.align == A::kTrack || (cfg.align.align == A::kAuto && !ds.reference_has_attitude);
  std::optional<dkf::NavState> init;
  if (!track && !o.no_init) {
    dkf::filter::TimeReport rep;
    const std::vector<dkf::ImuSample> prepared = dkf::pipeline::prepare_imu(ds, cfg.run, rep);
    if (prepared.empty() || ds.reference.empty())
      throw dkf::InputError(
          "--format stream: no reference to write the init line from (use --no-init: the stream "
          "then aligns on the GNSS track)");
    init = dkf::eval::ReferenceTrack(ds.reference).at(prepared.front().t_s);
    if (!init)
      throw dkf::InputError("--format stream: the reference does not cover the first IMU record");
  }
  const std::string text = dkf::io::record_stream(ds.imu, ds.gnss, init, o.gnss_delay_s);
  dkf::io::write_file_atomic(o.out, text);
  fmt::print(
      "convert: {} IMU records and {} GNSS fixes of {} written as a record stream to {} "
      "({} bytes{}{})\n",
      ds.imu.size(), ds.gnss.size(), ds.name, o.out, text.size(),
      init ? ", with the init line dkf ekf starts from" : ", no init line",
      o.gnss_delay_s > 0.0 ? fmt::format(", each fix {:g} s late", o.gnss_delay_s) : "");
}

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
  if (o.format == "stream") return write_stream(o);
  if (o.pos.empty()) throw dkf::InputError("--format nmea|ubx needs --pos FILE");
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
      "NAV-PVT, with seeded faults for testing the receiver readers; or a configured data set as "
      "the record stream dkf stream reads (--format stream -c CONFIG)");
  c->add_option("--pos", o->pos, "RTKLIB .pos solution to convert (nmea, ubx)");
  c->add_option("--out", o->out, "output file")->required();
  c->add_option("--format", o->format, "nmea, ubx or stream")
      ->required()
      ->check(CLI::IsMember({"nmea", "ubx", "stream"}));
  c->add_option("-c,--config", o->config, "stream: the configuration whose data set is written")
      ->check(CLI::ExistingFile);
  c->add_option("--gnss-delay", o->gnss_delay_s,
                "stream: each fix placed this many seconds after its time (a receiver's latency)")
      ->check(CLI::Range(0.0, 10.0));
  c->add_flag("--no-init", o->no_init,
              "stream: no init line even where the data set has a reference (dkf stream aligns "
              "on the GNSS track)");
  dkf::cli::add_set_option(c, o->sets);
  c->add_option("--faults", o->faults,
                "faults to inject, e.g. bad_checksum=3,truncated=2,garbage=4,foreign=5");
  c->add_option("--seed", o->seed, "seed of the fault placement (default 1)");
  c->callback([o] { run(*o); });
});

}  // namespace
}  // namespace cmd_convert
