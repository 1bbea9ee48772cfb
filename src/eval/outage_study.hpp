#pragma once
// GNSS-outage evaluation: where the outages of a study go, what each one's result is, and their
// summary per length. The runs themselves are the pipeline's (pipeline/outage_branches.hpp).
#include <vector>

#include "eval/reference_track.hpp"
#include "filter/outages.hpp"
#include "filter/time_screen.hpp"

namespace dkf::eval {

struct OutageResult {
  filter::Outage window;
  double horiz_end_m = 0.0;   ///< horizontal error at the outage end
  double err3d_end_m = 0.0;   ///< 3D error at the outage end
  double rmse_horiz_m = 0.0;  ///< RMS of the horizontal error over the outage
  std::vector<double>
      t_since_start_s;  ///< error curve inside the outage (every epoch with a reference)
  std::vector<double> horiz_m;
};

/// Outage windows of each length spread evenly over [t_first, t_last]: per_length of each, none
/// closer than margin_s to an IMU data gap (from the time report), all inside the reference's span.
std::vector<filter::Outage> plan_outages(const std::vector<double>& lengths_s, int per_length,
                                         double t_first_s, double t_last_s,
                                         const filter::TimeReport& gaps, double margin_s = 2.0);

struct OutageSummary {
  double length_s;
  std::size_t count;
  double median_m, mean_m, p95_m, max_m;
};
/// Horizontal error at the outage end, per outage length.
std::vector<OutageSummary> summarize_outages(const std::vector<OutageResult>& results);

}  // namespace dkf::eval
