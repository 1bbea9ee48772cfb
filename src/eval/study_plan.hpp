#pragma once
// The outage study's plan (eval/outage_study.hpp): which outages are simulated on top of a run. The
// configuration's study: section reads straight into it (app/config/config.hpp).
#include <vector>

#include "filter/outages.hpp"

namespace dkf::eval {

struct StudyPlan {
  bool enabled = true;
  std::vector<double> lengths_s{10.0, 20.0, 30.0, 60.0};
  int per_length = 10;
  double first_start_s =
      30.0;                 ///< no outage starts before the filter has had this long to converge
  double last_end_s = 0.0;  ///< no outage ends after this (0: the end of the reference)
  /// These outages instead of the planned ones (the deep filter's study plans its own on the test
  /// part of a drive); empty: planned from the fields above.
  std::vector<filter::Outage> windows;
};

}  // namespace dkf::eval
