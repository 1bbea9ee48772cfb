#include "filter/time_screen.hpp"

#include <algorithm>

namespace dkf::filter {

std::vector<ImuSample> screen_imu_times(const std::vector<ImuSample>& in, double max_gap_s, TimeReport& report) {
  report = TimeReport{};
  report.input_records = in.size();
  std::vector<ImuSample> out;
  out.reserve(in.size());
  std::vector<double> dts;
  dts.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const ImuSample& s = in[i];
    if (!out.empty()) {
      const double dt = s.t_s - out.back().t_s;
      if (dt < 0.0) {
        ++report.backward;
        report.events.push_back({TimeEvent::Kind::kBackward, i, s.t_s, dt});
        continue;
      }
      if (dt == 0.0) {
        ++report.duplicate;
        report.events.push_back({TimeEvent::Kind::kDuplicate, i, s.t_s, dt});
        continue;
      }
      if (dt > max_gap_s) {
        ++report.gaps;
        report.longest_gap_s = std::max(report.longest_gap_s, dt);
        report.events.push_back({TimeEvent::Kind::kGap, i, s.t_s, dt});
      }
      dts.push_back(dt);
    }
    out.push_back(s);
  }
  report.kept_records = out.size();
  if (!dts.empty()) {
    std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2), dts.end());
    report.median_dt_s = dts[dts.size() / 2];
  }
  return out;
}

}  // namespace dkf::filter
