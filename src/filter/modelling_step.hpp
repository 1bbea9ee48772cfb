#pragma once
// The plug-in point of the deep Kalman filter's modelling step (the paper's Figure 3): the runner shows it
// every posterior error state while GNSS is available, and during an outage asks it for the predicted
// posterior x+-_t (Eq. 19), which replaces the EKF's prior x-_t and is fed back into the INS.
#include <memory>
#include <optional>

#include "filter/epoch_record.hpp"

namespace dkf::filter {

class ModellingStep {
 public:
  virtual ~ModellingStep() = default;
  /// After each epoch at which a GNSS fix was due (used or not), in time order.
  virtual void observe(const EpochRecord& rec) = 0;
  /// During an outage, at each epoch at which a fix would have been due: x+-_t, or nothing to keep x-_t.
  virtual std::optional<Vec15> predict(const EpochRecord& rec) = 0;
  /// Deep copy (the outage study branches the whole filter, model state included).
  virtual std::unique_ptr<ModellingStep> clone() const = 0;
};

}  // namespace dkf::filter
