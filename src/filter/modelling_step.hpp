#pragma once
// The plug-in point of the deep Kalman filter's modelling step (the paper's Figure 3): the runner
// shows it every posterior error state while GNSS is available, and during an outage asks it for
// the predicted posterior x+-_t (Eq. 19), which replaces the EKF's prior x-_t and is fed back into
// the INS.
#include <memory>
#include <optional>

#include "filter/epoch_record.hpp"

namespace dkf::filter {

/// The modelling step's prediction of the posterior error state, and optionally its variance (a
/// model trained with the Gaussian negative log-likelihood predicts one); the runner adds the
/// variance to the covariance while the model bridges an outage, so the filter stays honest about
/// what it does not know.
struct ModelPrediction {
  Vec15 dx = Vec15::Zero();
  Vec15 variance = Vec15::Zero();
};

class ModellingStep {
 public:
  virtual ~ModellingStep() = default;
  /// After each epoch at which a GNSS fix was due and used, in time order (rec.dx_posterior is
  /// x+_t).
  virtual void observe(const EpochRecord& rec) = 0;
  /// At each epoch at which a fix is due and the model is asked for x+-_t (during an outage; with
  /// pipeline::Options::model_prior_with_gnss also before each GNSS update): the prediction, or
  /// nothing to keep the EKF's prior x-_t. `rec` holds this epoch's IMU and navigation state
  /// (before any feedback).
  virtual std::optional<ModelPrediction> predict(const EpochRecord& rec) = 0;
  /// Deep copy (the outage study branches the whole filter, model state included).
  virtual std::unique_ptr<ModellingStep> clone() const = 0;
};

}  // namespace dkf::filter
