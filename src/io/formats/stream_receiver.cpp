#include "io/formats/stream_receiver.hpp"

#include <string>

namespace dkf::io {

StreamReceiverInput::StreamReceiverInput(const NmeaOptions& nmea, const UbxOptions& ubx,
                                         double t0_gps_s)
    : nmea_(nmea),
      ubx_(ubx),
      scanner_([this](std::uint8_t cls, std::uint8_t id, std::string_view payload,
                      std::size_t offset) { ubx_.frame(cls, id, payload, offset, ubx_out_); },
               [this](std::string_view body, std::size_t offset) {
                 nmea_.sentence(body, offset, nmea_out_);
                 nmea_open_ = true;
               }),
      t0_gps_s_(t0_gps_s) {}

void StreamReceiverInput::collect(ReceiverData& d, std::size_t& used) {
  const bool is_ubx = &d == &ubx_out_;
  for (; used < d.fixes.size(); ++used) {
    if (is_ubx) {
      ubx_fix_seen_ = true;
    } else if (ubx_fix_seen_) {
      ++nmea_duplicates_;
      continue;
    }
    GnssFix f = d.fixes[used];
    f.t_s -= t0_gps_s_;
    ready_.push_back(f);
    ++fixes_;
  }
  // Only the last fix is needed (the readers check that times increase): memory must not grow
  // with the stream.
  if (d.fixes.size() > 1) {
    d.fixes.erase(d.fixes.begin(), d.fixes.end() - 1);
    d.info.clear();
    used = d.fixes.size();
  }
}

void StreamReceiverInput::ubx_frame(std::string_view bytes) {
  close_epoch();
  scanner_.feed(bytes);
  collect(ubx_out_, ubx_used_);
}

void StreamReceiverInput::nmea_line(std::string_view line) {
  scanner_.feed(line);
  scanner_.feed("\r\n");
  collect(nmea_out_, nmea_used_);  // a sentence of a new time closes the epoch before it
}

void StreamReceiverInput::close_epoch() {
  if (!nmea_open_) return;
  nmea_.finish(nmea_out_);
  nmea_open_ = false;
  collect(nmea_out_, nmea_used_);
}

void StreamReceiverInput::finish() {
  scanner_.finish();
  close_epoch();
  collect(ubx_out_, ubx_used_);
}

std::vector<GnssFix> StreamReceiverInput::take_fixes() {
  std::vector<GnssFix> out;
  out.swap(ready_);
  return out;
}

ReceiverReport StreamReceiverInput::report() const {
  ReceiverReport r = ubx_out_.report;
  const ReceiverReport& n = nmea_out_.report;
  r.scan = scanner_.report();
  for (const auto& [name, count] : n.messages) r.messages[name] = count;  // disjoint names
  r.epochs += n.epochs;
  r.no_fix += n.no_fix;
  r.no_time += n.no_time;
  r.without_position += n.without_position;
  r.no_sigma += n.no_sigma;
  r.bad_fields += n.bad_fields;
  r.not_after_previous += n.not_after_previous;
  r.dropped_by_quality += n.dropped_by_quality;
  for (std::size_t q = 0; q < r.count_by_quality.size(); ++q)
    r.count_by_quality[q] += n.count_by_quality[q];
  r.fixes = fixes_;
  return r;
}

}  // namespace dkf::io
