#include "io/formats/receiver_data.hpp"

#include <fmt/format.h>

#include "io/formats/rtklib_pos.hpp"

namespace dkf::io {

std::size_t skipped_total(const ReceiverReport& r) {
  const ScanReport& s = r.scan;
  return s.ubx_bad_checksum + s.nmea_bad_checksum + s.nmea_malformed + s.truncated_at_end +
         r.no_fix + r.no_time + r.without_position + r.no_sigma + r.bad_fields +
         r.not_after_previous;
}

std::string describe_receiver_report(const ReceiverReport& r, const std::string& file_name) {
  std::string q;
  for (int k = 1; k <= 6; ++k)
    if (r.count_by_quality[k] > 0)
      q +=
          fmt::format("{}{} {}", q.empty() ? "" : ", ", rtk_quality_name(k), r.count_by_quality[k]);
  std::string m;
  for (const auto& [name, n] : r.messages)
    m += fmt::format("{}{} {}", m.empty() ? "" : ", ", name, n);
  const ScanReport& s = r.scan;
  return fmt::format(
      "{}: {} fixes of {} epochs (usable by quality: {}); messages: {}; skipped: {} no fix, {} no "
      "date/week, {} "
      "without GGA, {} without sigma, {} bad fields, {} not after the previous, {} by quality; "
      "framing: {} UBX bad checksum, {} NMEA bad checksum, {} NMEA malformed, {} cut short at the "
      "end, {} garbage bytes",
      file_name, r.fixes, r.epochs, q.empty() ? "none" : q, m.empty() ? "none" : m, r.no_fix,
      r.no_time, r.without_position, r.no_sigma, r.bad_fields, r.not_after_previous,
      r.dropped_by_quality, s.ubx_bad_checksum, s.nmea_bad_checksum, s.nmea_malformed,
      s.truncated_at_end, s.garbage_bytes);
}

std::vector<NavState> receiver_reference_track(const ReceiverData& d) {
  return reference_track_of_fixes(d.fixes, false);
}

}  // namespace dkf::io
