#pragma once
// Online adaptation of the vehicle-motion measurements (the paper's simultaneous modelling, applied
// to them): a decorator of any motion source (the fixed constraint, the learned measurements) that,
// while GNSS fixes are accepted, learns on the current drive what is specific to this vehicle and
// this mounting, causally and in fixed memory, and uses it once GNSS is gone:
//  - a forward-speed model of this car: the vibration features of the raw IMU
//    (motion/speed_features.hpp) regressed by recursive least squares with forgetting on the
//    GNSS-aided INS forward speed; in an outage it emits that speed with a sigma from the residuals
//    of the model as it was extrapolation_s before (an outage uses a model that old: the fit's own
//    residuals tell nothing of how it extrapolates), inflated for their time correlation;
//  - the calibration of the constraint's sigmas: a running scale that brings the lateral and
//    vertical vehicle velocities the GNSS-aided INS shows to one sigma, applied in outages.
// Without a usable signature the residuals stay large and the speed model stays silent.
#include <array>
#include <functional>
#include <memory>
#include <optional>

#include "filter/cloned.hpp"
#include "filter/motion_source.hpp"
#include "motion/recursive_least_squares.hpp"
#include "motion/speed_features.hpp"

namespace dkf::motion {

/// The motion_adapt: section (docs/motion.md, "Online adaptation"). Off by default.
struct AdaptOptions {
  bool enabled = false;
  /// The forward-speed model (learned and used) and the constraint's sigma calibration (off: it
  /// hurt on the validation drive, docs/results/online_adaptation.md).
  bool speed = true;
  bool calibrate_nhc = false;
  /// Learn while the last accepted fix is at most this old; use what was learned once it is older
  /// than outage_after_s.
  double learn_within_s = 1.5;
  double outage_after_s = 2.0;
  /// Time constant of the forgetting (of learning time, GNSS available), s.
  double memory_s = 600.0;
  /// Averaging time of the vibration features, s.
  double feature_window_s = 0.5;
  /// The speed model keeps its first model for the delayed residuals after this much learning time,
  /// s (those before are the prior's more than the data's), and speaks once it has their
  /// statistics (extrapolation_s later) and while its sigma is at most
  /// max_speed_sigma_mps; its sigma is never below min_speed_sigma_mps.
  double warmup_s = 20.0;
  double max_speed_sigma_mps = 5.0;
  double min_speed_sigma_mps = 0.05;
  /// The age of the model whose residuals give the speed's sigma, s: the outage length it is to
  /// bridge.
  double extrapolation_s = 30.0;
  /// Chi-square gate (1 dof) on the speed's innovation; 0: none.
  double speed_gate_chi2 = 9.0;
  /// Bounds of the constraint's sigma scale.
  double nhc_scale_min = 0.5;
  double nhc_scale_max = 3.0;
  /// A longer step between IMU records restarts the feature windows.
  double max_gap_s = 0.25;
};

/// What the speed model would say now (diagnostics and tests).
struct SpeedModelState {
  double learned_s = 0.0;           ///< learning time so far
  double residual_sigma_mps = 0.0;  ///< of the model as it was extrapolation_s before
  double correlation = 0.0;  ///< lag-1 autocorrelation of the residuals at the motion cadence
  std::optional<double> speed_mps, sigma_mps;  ///< the prediction for the current features
};

class AdaptiveMotion final : public filter::MotionSource {
 public:
  AdaptiveMotion(std::unique_ptr<filter::MotionSource> base, const AdaptOptions& opt);

  void observe(const ImuSample& raw) override;
  std::optional<filter::MotionMeasurement> measure(const filter::MotionContext& ctx) override;
  const filter::VehicleFrame& vehicle_frame() const override;
  std::unique_ptr<filter::MotionSource> clone() const override {
    return std::make_unique<AdaptiveMotion>(*this);
  }

  SpeedModelState speed_model() const;
  /// The scales applied to the constraint's lateral and vertical sigmas in outages.
  Eigen::Vector2d nhc_scale() const;

 private:
  using Rls = RecursiveLeastSquares<SpeedFeatures::kSize>;
  void learn(const filter::MotionContext& ctx, const std::optional<filter::MotionMeasurement>& m,
             const Eigen::Vector3d& v_v_mps, const SpeedFeatures::Vec& x, double dt_s);
  std::optional<SpeedFeatures::Vec> normalised_features();

  /// Models kept for the delayed residuals: one every extrapolation_s / (kSnapshots - 1).
  static constexpr int kSnapshots = 4;

  filter::Cloned<filter::MotionSource> base_;
  AdaptOptions opt_;
  SpeedFeatures features_;
  Rls rls_;
  std::optional<SpeedFeatures::Vec> feature_scale_;
  double learned_s_ = 0.0;
  double last_learn_t_ = -1e300;
  /// Ring of past parameter vectors (the oldest at snap_next_ once full).
  std::array<SpeedFeatures::Vec, kSnapshots> snaps_{};
  int snap_count_ = 0, snap_next_ = 0;
  double next_snap_s_ = 0.0;  ///< learning time of the next snapshot
  /// Forgetting averages of the delayed residual's square and lag-1 product.
  double res_sq_ = 0.0, res_lag_ = 0.0, res_weight_ = 0.0;
  std::optional<double> prev_res_;
  std::optional<SpeedFeatures::Vec> last_x_;
  /// Forgetting average of (v / sigma)^2 for the lateral and vertical vehicle velocity.
  Eigen::Vector2d nhc_nis_ = Eigen::Vector2d::Zero();
  double nhc_weight_ = 0.0;
};

/// Wraps make_base's sources (or, when it is empty and nhc_sigma_mps > 0, the fixed constraint of
/// that sigma) in AdaptiveMotion when opt.enabled; otherwise returns make_base.
using MotionFactory = std::function<std::unique_ptr<filter::MotionSource>()>;
MotionFactory with_adaptation(MotionFactory make_base, const AdaptOptions& opt,
                              double nhc_sigma_mps);

}  // namespace dkf::motion
