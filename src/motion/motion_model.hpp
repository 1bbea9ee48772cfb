#pragma once
// A learned vehicle-motion model: the 1-D convolutional network over raw IMU windows
// (learn/conv_net.hpp), how its head reads (motion_head.hpp), the vehicle frame its targets were
// expressed in, and the IMU rate and channel layout it was trained for. Everything but the
// network's tensors travels in the model file's metadata, so a file says what it is for.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "learn/conv_net.hpp"
#include "motion/filter_noise_calibration.hpp"
#include "motion/motion_head.hpp"
#include "motion/sigma_calibration.hpp"

namespace dkf::motion {

/// The input layout every motion model is trained on (model metadata "motion.inputs").
inline constexpr const char* kInputLayout =
    "gyro_x_radps,gyro_y_radps,gyro_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2";
inline constexpr const char* kOutputLayout =
    "log_sigma_lat,log_sigma_up,speed,log_sigma_speed,logit_stationary";
/// The IMU axes every dkf reader delivers (common/rotation.hpp), and so the ones a model is trained
/// in (metadata "motion.imu_axes"; files written before it say nothing: "unknown").
inline constexpr const char* kImuAxes = "FRD";

struct MotionModel {
  learn::ConvNet<float> net;
  HeadSpec head;
  Eigen::Matrix3d C_bv = Eigen::Matrix3d::Identity();  ///< IMU to vehicle axes
  /// From the IMU to the point whose lateral and vertical velocity the targets were taken at, IMU
  /// body frame, m (metadata "motion.lever_b_m"; optional, zero in files written before it).
  Eigen::Vector3d lever_b_m = Eigen::Vector3d::Zero();
  static constexpr double kMaxLeverM = 10.0;  ///< |each component| on reading
  double imu_rate_hz = 100.0;
  /// How the filter reads the lateral/vertical sigmas (identity unless `dkf motion tune` set it;
  /// metadata "motion.nhc_calibration", optional).
  SigmaCalibration nhc_calibration;
  /// Scale factors of the filter's IMU error model that go with this model (identity unless
  /// `dkf motion tune` with experimental.tune_mode filter_noise set them; metadata
  /// "motion.filter_noise_calibration", optional). The commands that run a filter with the model
  /// apply them to the run's options.
  FilterNoiseCalibration filter_noise;
  std::string imu_axes = kImuAxes;  ///< "unknown" for a file written before the key
  /// How far the data's mean specific force (over its first kForceCheckSeconds) may turn away from
  /// the training drives' before the input is refused: a car's mean acceleration over 5 s tilts
  /// it by well under 20 deg; another axis convention or mounting (a swapped or flipped axis) by
  /// 90-180 deg.
  static constexpr double kMaxForceAngleDeg = 30.0;
  /// The ratio of the two magnitudes beyond which the units differ (g read as m/s^2: 9.8).
  static constexpr double kMaxForceRatio = 1.25;
  static constexpr double kForceCheckSeconds = 5.0;

  /// Writes head, C_bv, lever, rate and layouts into net.metadata (before saving).
  void store_metadata();
  /// Reads them back from a loaded network; throws InputError naming source_name and the key when
  /// the file is not a motion model or holds another layout.
  static MotionModel from_network(learn::ConvNet<float> net, const std::string& source_name);
  /// Throws InputError naming both when the data's IMU rate is not the model's (within 10 %).
  void check_rate(double data_rate_hz, const std::string& model_name,
                  const std::string& data_name) const;
  /// The training drives' mean specific force in the IMU axes, m/s^2 (the input standardisation's
  /// mean); none when the network has no standardisation.
  std::optional<Eigen::Vector3d> mean_specific_force_b_mps2() const;
  /// Throws InputError naming both (values, model and data) when the data's mean specific force is
  /// turned from the model's by more than kMaxForceAngleDeg (other axes or another mounting) or
  /// differs in magnitude by more than kMaxForceRatio (other units). Nothing to check: no throw.
  void check_specific_force(const Eigen::Vector3d& data_f_b_mps2, const std::string& model_name,
                            const std::string& data_name) const;
};

}  // namespace dkf::motion
