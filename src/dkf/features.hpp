#pragma once
// What the modelling step sees and predicts at each GNSS epoch t (docs/dkf.md):
//   input u_t  = [x+_t restricted to the modelled states]                         (the paper: Eq.
//   18)
//                (+ bias-corrected specific force and angular rate, speed, roll, pitch  -- "imu"
//                inputs)
//   target y_t = x+_{t+1}  (absolute)  or  x+_{t+1} - x+_t  (increment)
// x+ is the posterior error state of the closed-loop EKF: the correction applied at that epoch.
#include <string>
#include <vector>

#include "filter/epoch_record.hpp"

namespace dkf::deep {

enum class Inputs { kErrors, kErrorsImuNav };
enum class Target { kAbsolute, kIncrement };
/// Which error states are modelled (fed in and predicted): position; position and velocity;
/// position, velocity and attitude; or all 15 (the biases' per-epoch corrections too).
enum class Outputs { kPos3, kPosVel6, kNav9, kAll15 };
/// Where the training targets come from: the forward filter's x+ (the paper), or the fixed-interval
/// RTS smoother's estimate of the same error (filter/rts_smoother.hpp), which also uses the GNSS
/// after each epoch. Inputs are always the filter's x+: that is what the model sees when deployed.
enum class TargetSource { kFilter, kSmoother };

struct FeatureOptions {
  Inputs inputs = Inputs::kErrors;
  Target target = Target::kAbsolute;
  Outputs outputs = Outputs::kNav9;
  TargetSource targets_from = TargetSource::kFilter;

  int state_count() const {
    return outputs == Outputs::kPos3      ? 3
           : outputs == Outputs::kPosVel6 ? 6
           : outputs == Outputs::kNav9    ? 9
                                          : 15;
  }
  int input_size() const { return state_count() + (inputs == Inputs::kErrorsImuNav ? 9 : 0); }
  int output_size() const { return state_count(); }
  /// Names, for the model file's metadata.
  std::vector<std::string> input_names() const;
  std::vector<std::string> output_names() const;
};

/// The input vector at an epoch, with x+ as given (the filter's posterior, or the model's own
/// prediction while it bridges an outage).
Eigen::VectorXf input_vector(const FeatureOptions& o, const filter::Vec15& x_plus,
                             const filter::EpochRecord& rec);

/// The target for the epoch after `now`.
Eigen::VectorXf target_vector(const FeatureOptions& o, const filter::Vec15& x_plus_next,
                              const filter::Vec15& x_plus_now);

/// Turns a model output back into a 15-state x+- (unmodelled states zero).
filter::Vec15 to_error_state(const FeatureOptions& o, const Eigen::VectorXf& y,
                             const filter::Vec15& x_plus_now);

std::string to_string(Inputs v);
std::string to_string(Target v);
std::string to_string(Outputs v);
std::string to_string(TargetSource v);

}  // namespace dkf::deep
