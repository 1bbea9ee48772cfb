// dkf stream: the filter behind a logger or a ROS bridge. Records (io/formats/stream_records.hpp)
// come in on standard input, one per line, as they are produced; each IMU record closes an epoch
// whose solution row (solution.csv's layout) goes to standard output at once. The per-epoch latency
// (reading the line to the row written) is reported on standard error at the end. A receiver's
// NMEA sentences and UBX frames may be mixed in (io/formats/stream_receiver.hpp).
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/config/config.hpp"
#include "cli/commands.hpp"
#include "cli/motion_plugin.hpp"
#include "common/error.hpp"
#include "filter/filter.hpp"
#include "io/formats/stream_receiver.hpp"
#include "io/formats/stream_records.hpp"
#include "io/model/motion_model_file.hpp"
#include "io/results/results_rows.hpp"
#include "motion/adaptive_source.hpp"
#include "pipeline/live_run.hpp"

namespace cmd_stream {
namespace {

/// Standard input line by line through read(2): a line is handed out as soon as its newline has
/// arrived (a pipe from a logger delivers records one by one; stdio or iostreams would wait for a
/// full buffer or copy every character).
class StdinLines {
 public:
  /// The next line without its newline (and \r), or a UBX frame (sync 0xB5 0x62 at the start of a
  /// record: binary, it may hold newlines, so it is cut by its length; frame = true); false at the
  /// end of the input.
  bool next(std::string_view& line, bool& frame) {
    frame = false;
    for (;;) {
      const std::size_t have = end_ - pos_;
      if (have >= 1 && static_cast<unsigned char>(buf_[pos_]) == 0xB5) {
        if (have < 2 && !eof_) {
          fill();
          continue;
        }
        if (have >= 2 && static_cast<unsigned char>(buf_[pos_ + 1]) == 0x62) {
          const std::size_t need =
              have < 6 ? 6
                       : 8 + (static_cast<unsigned char>(buf_[pos_ + 4]) |
                              (static_cast<std::size_t>(static_cast<unsigned char>(buf_[pos_ + 5]))
                               << 8));
          if (have < need && !eof_) {
            fill();
            continue;
          }
          const std::size_t take = std::min(have, need);  // cut short by the end: as it is
          line = std::string_view(buf_.data() + pos_, take);
          pos_ += take;
          frame = true;
          return true;
        }
      }
      const char* nl = static_cast<const char*>(std::memchr(buf_.data() + pos_, '\n', end_ - pos_));
      if (nl) {
        line =
            std::string_view(buf_.data() + pos_, static_cast<std::size_t>(nl - buf_.data()) - pos_);
        pos_ = static_cast<std::size_t>(nl - buf_.data()) + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        return true;
      }
      if (eof_) {
        if (pos_ == end_) return false;
        line = std::string_view(buf_.data() + pos_, end_ - pos_);  // a last line without newline
        pos_ = end_;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        return true;
      }
      fill();
    }
  }

  /// Whether a whole line is already read and waiting (next() will not block for it).
  bool line_waiting() const {
    return std::memchr(buf_.data() + pos_, '\n', end_ - pos_) != nullptr;
  }

 private:
  void fill() {
    // Keep the unread tail at the front; grow only for a line longer than the buffer.
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    end_ -= pos_;
    pos_ = 0;
    if (end_ == buf_.size()) buf_.resize(2 * buf_.size());
    ssize_t n;
    do n = ::read(0, buf_.data() + end_, buf_.size() - end_);
    while (n < 0 && errno == EINTR);
    if (n < 0) throw dkf::InputError(fmt::format("stdin: read error ({})", std::strerror(errno)));
    if (n == 0) eof_ = true;
    end_ += static_cast<std::size_t>(n);
  }
  std::vector<char> buf_ = std::vector<char>(1 << 16);
  std::size_t pos_ = 0, end_ = 0;
  bool eof_ = false;
};

/// All of out to standard output in as few write(2) calls as the pipe takes (one, normally).
void write_stdout(const std::string& out) {
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::write(1, out.data() + done, out.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error(fmt::format("stdout: write failed ({})", std::strerror(errno)));
    done += static_cast<std::size_t>(n);
  }
}

struct Args {
  std::string config, motion_model;
  double receiver_t0_gps_s = 0.0;
  int flush_every = 1;
  double fix_history_s = 1.0;
  bool quiet = false;
  std::vector<std::string> sets;
};

void run(const Args& a) {
  dkf::app::RunConfig cfg =
      dkf::app::load_run_config_or_defaults(a.config, dkf::app::parse_set_options(a.sets));
  std::optional<dkf::motion::MotionModel> model;
  std::string model_path = a.motion_model;
  if (model_path.empty() && cfg.motion) model_path = cfg.motion->model.string();
  if (!model_path.empty()) {
    model = dkf::io::read_motion_model(model_path);
    // On stderr: stdout carries the solution.
    if (!model->filter_noise.identity())
      fmt::print(stderr, "dkf stream: {}\n", dkf::cli::describe_filter_noise(model->filter_noise));
    model->filter_noise.apply(cfg.run.filter);
  }
  dkf::motion::MotionUse use = cfg.motion ? cfg.motion->use : dkf::motion::MotionUse{};

  dkf::pipeline::MotionFactory make_motion;
  if (model)
    make_motion = [&model, &model_path, use]() -> std::unique_ptr<dkf::filter::MotionSource> {
      auto source = std::make_unique<dkf::motion::LearnedMotion>(*model, use);
      source->check_inputs(model_path, "the IMU on standard input");
      return source;
    };
  // Online adaptation (motion_adapt:) wraps the learned source, or the fixed constraint.
  if (const auto adapted =
          dkf::motion::with_adaptation(make_motion, cfg.motion_adapt, cfg.run.filter.nhc_sigma_mps))
    make_motion = adapted;

  std::string out = dkf::io::kSolutionCsvHeader;
  write_stdout(out);
  out.clear();
  std::size_t epochs = 0, pending_rows = 0;
  const auto flush_rows = [&] {
    write_stdout(out);
    out.clear();
    pending_rows = 0;
  };
  dkf::pipeline::LiveOptions live;
  live.replay.history_s = a.fix_history_s;
  // The same preparation as dkf ekf (time screening, gyro lag, a given mounting and clock offset),
  // the start from an init record or from the GNSS track, late fixes applied at their time.
  dkf::pipeline::LiveRun run(
      cfg.run, cfg.align, live,
      [&](const dkf::filter::EpochRecord& e) {
        dkf::io::append_solution_row(out, e);
        ++epochs;
        if (++pending_rows >= static_cast<std::size_t>(a.flush_every)) flush_rows();
      },
      make_motion);
  // Latency quantiles from a fixed histogram (0.05 us bins up to 200 us): memory must not grow
  // with the stream.
  constexpr double kBinUs = 0.05;
  std::vector<std::size_t> hist(4000, 0);
  std::size_t timed = 0;
  double max_us = 0.0;
  std::vector<double> dts;
  std::optional<double> last_t;
  StdinLines lines;
  std::string_view line;
  bool frame = false;
  dkf::io::Location loc{"stdin", 0};
  std::size_t& n = loc.line;
  // Receiver messages among the records: options from data.gnss.nmea / data.gnss.ubx.
  dkf::io::StreamReceiverInput receiver(cfg.data.files.gnss.nmea, cfg.data.files.gnss.ubx,
                                        a.receiver_t0_gps_s);
  auto feed_receiver_fixes = [&] {
    for (const auto& f : receiver.take_fixes()) run.push_gnss(f);
  };
  using clock = std::chrono::steady_clock;
  for (;;) {
    // Rows held (--flush-every N > 1) go out before the stream would wait for its next line: a
    // live logger's rows leave as each line arrives, a replayed file's in batches of N.
    if (pending_rows > 0 && !lines.line_waiting()) flush_rows();
    if (!lines.next(line, frame)) break;
    ++n;
    const auto t0 = clock::now();
    if (frame || (!line.empty() && line.front() == '$')) {
      if (frame)
        receiver.ubx_frame(line);
      else
        receiver.nmea_line(line);
      feed_receiver_fixes();
      continue;
    }
    receiver.close_epoch();
    feed_receiver_fixes();
    const auto rec = dkf::io::parse_stream_line(line, loc);
    if (!rec) continue;
    using K = dkf::io::StreamRecord::Kind;
    try {
      if (rec->kind == K::kInit) {
        if (run.started())
          dkf::io::fail({"stdin", n}, "a second init record (the filter is running)");
        run.start_at(rec->init);
        continue;
      }
      if (rec->kind == K::kGnss) {
        run.push_gnss(rec->gnss);
        continue;
      }
      run.push_imu(rec->imu);
    } catch (const dkf::InputError& err) {
      dkf::io::fail({"stdin", n}, err.what());
    }
    // The model's rate is checked once the stream has shown its own (median of 50 intervals).
    if (model) {
      if (last_t) dts.push_back(rec->imu.t_s - *last_t);
      last_t = rec->imu.t_s;
      if (dts.size() == 50) {
        std::nth_element(dts.begin(), dts.begin() + 25, dts.end());
        model->check_rate(1.0 / dts[25], model_path, "the IMU on standard input");
        dts.push_back(0.0);  // checked: never again
      }
    }
    const double us = std::chrono::duration<double, std::micro>(clock::now() - t0).count();
    ++hist[std::min(hist.size() - 1, static_cast<std::size_t>(us / kBinUs))];
    ++timed;
    max_us = std::max(max_us, us);
  }
  receiver.finish();
  feed_receiver_fixes();
  run.finish();
  flush_rows();
  if (!a.quiet) fmt::print(stderr, "dkf stream: {}\n", run.start_note());
  if (!a.quiet && receiver.seen_any())
    fmt::print(stderr, "dkf stream: receiver messages: {}{}\n",
               dkf::io::describe_receiver_report(receiver.report(), "stdin"),
               receiver.nmea_duplicates() > 0
                   ? fmt::format("; {} NMEA fixes not used (NAV-PVT gives the same solution)",
                                 receiver.nmea_duplicates())
                   : std::string());
  if (!a.quiet && timed > 0) {
    auto q = [&](double p) {
      const auto want = static_cast<std::size_t>(p * static_cast<double>(timed));
      std::size_t seen = 0;
      for (std::size_t b = 0; b < hist.size(); ++b)
        if ((seen += hist[b]) > want) return (static_cast<double>(b) + 0.5) * kBinUs;
      return max_us;
    };
    const auto& st = run.filter().stats();
    fmt::print(stderr,
               "dkf stream: {} epochs, {} GNSS fixes used ({} stale, {} rejected; {} arrived late "
               "and were applied at their time); latency per line (read to row {}) median "
               "{:.2f} us, p99 {:.2f} us, max {:.2f} us\n",
               epochs, st.gnss_used, st.gnss_stale, st.gnss_rejected, run.replay().late_applied(),
               a.flush_every == 1 ? "written" : "formatted", q(0.5), q(0.99), max_us);
  }
  if (run.replay().late_dropped() > 0) {
    fmt::print(stderr,
               "dkf stream: warning: {} GNSS fixes arrived more than {:g} s late (--fix-history) "
               "and were not used\n",
               run.replay().late_dropped(), a.fix_history_s);
  }
}

dkf::cli::RegisterCommand reg("stream", [](CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "stream",
      "Run the filter on records from standard input (imu / gnss lines and an optional init line, "
      "docs/formats.md; NMEA and UBX mixed in) and write a solution row to standard output as "
      "each IMU epoch closes. The same preparation as dkf ekf; without an init line it aligns on "
      "the GNSS track");
  cmd->add_option("-c,--config", args->config,
                  "YAML configuration: the filter, imu, align and motion sections (of data: only "
                  "data.gnss.nmea / ubx for receiver messages)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--motion-model", args->motion_model,
                  "learned motion measurements (a model from 'dkf motion train')")
      ->check(dkf::cli::motion_model_check());
  cmd->add_option("--flush-every", args->flush_every,
                  "hold up to this many rows while more input is already waiting (written at "
                  "once whenever the stream would wait for input; 1: write every row)")
      ->check(dkf::cli::kPositive);
  cmd->add_option("--receiver-t0", args->receiver_t0_gps_s,
                  "GPS time (s since 1980-01-06) of the stream's t_s = 0, for the fixes of NMEA "
                  "sentences and UBX NAV-PVT frames mixed into the input (default 0: the records' "
                  "t_s are GPS seconds)");
  cmd->add_option(
         "--fix-history", args->fix_history_s,
         "a GNSS fix arriving up to this late (s after IMU records newer than its time) is "
         "applied at its own time, the filter re-run from a copy kept before it; later "
         "ones are counted and not used (0: none is)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  cmd->add_flag("-q,--quiet", args->quiet, "no latency report on standard error");
  dkf::cli::add_set_option(cmd, args->sets);
  cmd->callback([args]() { run(*args); });
});

}  // namespace
}  // namespace cmd_stream
