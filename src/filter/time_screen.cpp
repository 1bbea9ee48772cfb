#include "filter/time_screen.hpp"

#include <algorithm>

namespace dkf::filter {

namespace {

// Is record i's value on the straight line through its neighbours (in time), on all six channels?
bool on_line(const ImuSample& a, const ImuSample& b, const ImuSample& c) {
  const double w = (b.t_s - a.t_s) / (c.t_s - a.t_s);
  Eigen::Matrix<double, 6, 1> va, vb, vc;
  va << a.gyro_b, a.accel_b;
  vb << b.gyro_b, b.accel_b;
  vc << c.gyro_b, c.accel_b;
  for (int k = 0; k < 6; ++k) {
    const double lin = va(k) + w * (vc(k) - va(k));
    const double scale = std::max({std::abs(va(k)), std::abs(vb(k)), std::abs(vc(k)), 1e-3});
    // Rounding of the values (1e-9 relative) and of the time tags (1 ns in 0.1 s, i.e. 1e-8 of the
    // change).
    if (std::abs(vb(k) - lin) > 1e-9 * scale + 1e-6 * std::abs(vc(k) - va(k))) return false;
  }
  return true;
}

// Marks records inside runs of at least min_run collinear records (the run's two ends are real
// samples that the resampler interpolated between, so they are kept).
std::vector<bool> synthetic_records(const std::vector<ImuSample>& in, int min_run) {
  std::vector<bool> synth(in.size(), false);
  if (min_run <= 0 || in.size() < 3) return synth;
  std::size_t i = 1;
  while (i + 1 < in.size()) {
    std::size_t j = i;
    while (j + 1 < in.size() && in[j + 1].t_s > in[j].t_s && in[j].t_s > in[j - 1].t_s &&
           on_line(in[j - 1], in[j], in[j + 1]))
      ++j;
    if (static_cast<int>(j - i) >= min_run)
      for (std::size_t k = i; k < j; ++k) synth[k] = true;
    i = j + 1;
  }
  return synth;
}

}  // namespace

std::vector<ImuSample> screen_imu_times(const std::vector<ImuSample>& in, double max_gap_s,
                                        TimeReport& report, int min_synthetic_run) {
  report = TimeReport{};
  report.input_records = in.size();
  const std::vector<bool> synth = synthetic_records(in, min_synthetic_run);
  std::vector<ImuSample> out;
  out.reserve(in.size());
  std::vector<double> dts;
  dts.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const ImuSample& s = in[i];
    if (synth[i]) {
      ++report.synthetic;
      report.events.push_back(
          {TimeEvent::Kind::kSynthetic, i, s.t_s, out.empty() ? 0.0 : s.t_s - out.back().t_s});
      continue;
    }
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
    std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2),
                     dts.end());
    report.median_dt_s = dts[dts.size() / 2];
  }
  return out;
}

}  // namespace dkf::filter
