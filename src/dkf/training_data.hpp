#pragma once
// The E step of `dkf train` on one or more data sets: the EKF with GNSS throughout on each, the
// posterior series split in time into training and validation parts (the last validation_fraction
// of each set, up to until_s), and the description a model file records of its training data.
// Windows never span two sets.
#include <string>
#include <vector>

#include "common/dataset.hpp"
#include "dkf/training.hpp"
#include "pipeline/options.hpp"

namespace dkf::deep {

struct TrainingData {
  PosteriorSeries train, val;
  struct Part {
    std::string dataset;
    double t_begin_s = 0.0, t_split_s = 0.0,
           t_end_s = 0.0;  ///< training [begin, split), val [split, end)
  };
  std::vector<Part> parts;
  /// "name t in [a, b) s; ... (EKF posteriors[; targets from the RTS smoother])"
  std::string description() const;
  bool smoothed_targets = false;
};

/// run: the filter settings (their outages are ignored: GNSS throughout); until_s <= 0: each set's
/// end. Throws InputError for a set with fewer than two IMU epochs.
TrainingData collect_training_data(const std::vector<const Dataset*>& sets,
                                   const pipeline::Options& run, const FeatureOptions& features,
                                   double validation_fraction, double until_s = 0.0);

}  // namespace dkf::deep
