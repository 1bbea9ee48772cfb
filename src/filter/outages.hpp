#pragma once
// Simulated GNSS outages: windows during which the filter only predicts.
#include <cmath>
#include <string>
#include <vector>

namespace dkf::filter {

/// A fix is applied at the first IMU epoch at or after its time, up to this rounding (Filter).
inline constexpr double kFixTimeSlack_s = 1e-9;

struct Outage {
  double start_s;  ///< on the data's time axis t_s (the KITTI readers start it at 0 at the first
                   ///< record)
  double length_s;
  double end_s() const { return start_s + length_s; }
  /// Whether the epoch at t_s is scored as inside the outage: fixes on [start, end) are hidden,
  /// and the first returning fix (t >= end) is applied at the first epoch at or after its time,
  /// so the epochs scored are those before end, and the error "at the outage end" is the last
  /// epoch's before GNSS returns. One rule for the run's outages and the outage study.
  bool scores_epoch(double t_s) const { return t_s >= start_s && t_s < end_s() - kFixTimeSlack_s; }
};

struct OutageSchedule {
  std::vector<Outage> list;
  /// Periodic pattern: every period_s, length_s long, from start_s (disabled when period_s <= 0).
  double periodic_start_s = 0.0;
  double periodic_period_s = 0.0;
  double periodic_length_s = 0.0;

  bool in_outage(double t_s) const {
    for (const Outage& o : list)
      if (t_s >= o.start_s && t_s < o.end_s()) return true;
    if (periodic_period_s > 0.0 && t_s >= periodic_start_s) {
      const double phase = std::fmod(t_s - periodic_start_s, periodic_period_s);
      if (phase < periodic_length_s) return true;
    }
    return false;
  }
  /// The outages within [0, duration_s] as explicit windows (periodic ones expanded).
  std::vector<Outage> windows(double duration_s) const {
    std::vector<Outage> w = list;
    if (periodic_period_s > 0.0)
      for (double s = periodic_start_s; s < duration_s; s += periodic_period_s)
        w.push_back({s, periodic_length_s});
    return w;
  }
};

}  // namespace dkf::filter
