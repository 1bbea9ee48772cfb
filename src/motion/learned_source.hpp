#pragma once
// The learned vehicle-motion measurements as a filter motion source: every raw IMU record is pushed
// through the motion network's stream; at the filter's motion cadence its latest output becomes a
// zero lateral/vertical velocity with learned sigmas, a forward speed with a learned mean and
// sigma, or a stop (zero velocity and zero rate), as `MotionUse` selects.
#include <memory>
#include <optional>
#include <string>

#include "filter/motion_source.hpp"
#include "motion/motion_model.hpp"

namespace dkf::motion {

/// Which learned measurements the filter uses (the ablations), and how a stop is applied.
struct MotionUse {
  bool nhc = true;  ///< zero lateral and vertical velocity with the learned sigmas
  /// The learned forward speed: off by default, as it hurt on every drive measured
  /// (docs/motion.md, "The learned forward speed hurts").
  bool speed = false;
  bool stops = true;  ///< zero-velocity and zero-rate updates when p_stationary > threshold
  double stationary_threshold = 0.5;
  double sigma_zupt_mps = 0.02;
  double sigma_zaru_radps = 2e-3;
  /// Multiplies the learned sigmas (1: as learned); chosen on validation drives if at all.
  double nhc_sigma_scale = 1.0;
  double speed_sigma_scale = 1.0;
  /// Chi-square gate (1 dof) on the learned speed's innovation; 0: none.
  double speed_gate_chi2 = 9.0;
  /// A longer step between records resets the network's window (it is silent until refilled).
  double max_gap_s = 0.25;
  /// The vehicle frame's lever arm: from the IMU to the point whose lateral and vertical velocity
  /// is zero, IMU body frame, m. Unset: the model's (MotionModel::lever_b_m, estimated in
  /// training, where its targets were taken).
  std::optional<Eigen::Vector3d> lever_b_m;
};

class LearnedMotion final : public filter::MotionSource {
 public:
  LearnedMotion(MotionModel model, const MotionUse& use);

  void observe(const ImuSample& raw) override;
  std::optional<filter::MotionMeasurement> measure(const filter::MotionContext& ctx) override;
  const filter::VehicleFrame& vehicle_frame() const override { return vf_; }
  std::unique_ptr<filter::MotionSource> clone() const override {
    return std::make_unique<LearnedMotion>(*this);
  }
  /// Records at which the window could not be used (non-finite values, a gap restarting it).
  std::size_t resets() const { return resets_; }
  /// From now on, the first MotionModel::kForceCheckSeconds of records are checked against the
  /// model's axes and units (MotionModel::check_specific_force; observe throws InputError naming
  /// both). Off unless asked: the commands that know the model's and the data's names ask.
  void check_inputs(std::string model_name, std::string data_name);

 private:
  MotionModel model_;
  MotionUse use_;
  filter::VehicleFrame vf_;
  std::optional<double> prev_t_;
  bool ready_ = false;
  Head head_{};
  std::size_t resets_ = 0;
  struct InputCheck {
    std::string model_name, data_name;
    Eigen::Vector3d sum_f_b_mps2 = Eigen::Vector3d::Zero();
    int records = 0;
    bool done = false;
  };
  std::optional<InputCheck> check_;
};

}  // namespace dkf::motion
