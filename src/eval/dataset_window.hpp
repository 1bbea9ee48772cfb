#pragma once
// A time window of a data set: what a protocol that splits one drive in time (train on its first
// part, validate on the next, test on the last) hands to each step.
#include <string>

#include "common/dataset.hpp"

namespace dkf::eval {

/// The records with t in [t_begin_s, t_end_s), on the same time axis; the reference keeps one state
/// either side, so that it still covers the first and last IMU records (the filter starts from the
/// reference interpolated at the first one). Throws InputError, naming `what`, when t_end_s is not
/// after t_begin_s or fewer than two IMU records fall inside.
Dataset slice_dataset(const Dataset& ds, double t_begin_s, double t_end_s,
                      const std::string& what = "slice");

}  // namespace dkf::eval
