#include "motion/adaptive_source.hpp"

#include <algorithm>
#include <cmath>

namespace dkf::motion {

namespace {

// A weak prior on the normalised features' coefficients (speeds of tens of m/s on features of
// about one) and the bound on its wind-up.
constexpr double kRlsPrior = 1e3;
constexpr double kRlsTraceMax = 1e4 * SpeedFeatures::kSize;
// The lag-1 correlation is capped: at 1 the inflation (1 + rho) / (1 - rho) has no bound.
constexpr double kMaxCorrelation = 0.995;
// A pause in learning longer than this (an outage, a stop of the motion cadence) breaks the
// residuals' lag-1 pairs.
constexpr double kMaxLearnStep_s = 1.0;

const filter::VehicleFrame& identity_frame() {
  static const filter::VehicleFrame vf;
  return vf;
}

}  // namespace

AdaptiveMotion::AdaptiveMotion(std::unique_ptr<filter::MotionSource> base, const AdaptOptions& opt)
    : base_(std::move(base)),
      opt_(opt),
      features_(opt.feature_window_s, opt.max_gap_s),
      rls_(kRlsPrior, kRlsTraceMax) {}

const filter::VehicleFrame& AdaptiveMotion::vehicle_frame() const {
  return base_ ? base_->vehicle_frame() : identity_frame();
}

void AdaptiveMotion::observe(const ImuSample& raw) {
  if (base_) base_->observe(raw);
  features_.observe(raw);
}

std::optional<SpeedFeatures::Vec> AdaptiveMotion::normalised_features() {
  const std::optional<SpeedFeatures::Vec> f = features_.features();
  if (!f) return std::nullopt;
  // Each feature in units of its first value, so that one prior suits accelerometer and gyro
  // features of any sensor grade (the fit itself does not depend on the scale).
  if (!feature_scale_) {
    SpeedFeatures::Vec s = f->cwiseMax(1e-9);
    s(0) = 1.0;
    feature_scale_ = s;
  }
  return f->cwiseQuotient(*feature_scale_);
}

void AdaptiveMotion::learn(const filter::MotionContext& ctx,
                           const std::optional<filter::MotionMeasurement>& m,
                           const Eigen::Vector3d& v_v_mps, const SpeedFeatures::Vec& x,
                           double dt_s) {
  const double lambda = std::exp(-dt_s / opt_.memory_s);
  const double y = v_v_mps.x();
  if (snap_count_ == kSnapshots) {
    // The residual of the model as it was extrapolation_s ago: what an outage of that length gets.
    const double e = y - snaps_[static_cast<std::size_t>(snap_next_)].dot(x);
    res_weight_ = lambda * res_weight_ + 1.0;
    res_sq_ = lambda * res_sq_ + e * e;
    res_lag_ = lambda * res_lag_ + (prev_res_ ? e * *prev_res_ : 0.0);
    prev_res_ = e;
  }
  rls_.update(x, y, lambda);
  learned_s_ += dt_s;
  if (learned_s_ >= std::max(next_snap_s_, opt_.warmup_s)) {
    snaps_[static_cast<std::size_t>(snap_next_)] = rls_.theta();
    snap_next_ = (snap_next_ + 1) % kSnapshots;
    snap_count_ = std::min(snap_count_ + 1, kSnapshots);
    next_snap_s_ = learned_s_ + opt_.extrapolation_s / (kSnapshots - 1);
  }
  // The constraint's sigmas against the lateral and vertical velocity the aided INS shows: their
  // mean square in sigmas is 1 for a calibrated constraint.
  if (m && m->sigma_lat_up_mps && !m->stationary && m->sigma_lat_up_mps->minCoeff() > 0.0) {
    const Eigen::Vector2d z = v_v_mps.tail<2>().cwiseQuotient(*m->sigma_lat_up_mps);
    nhc_nis_ = lambda * nhc_nis_ + z.cwiseProduct(z);
    nhc_weight_ = lambda * nhc_weight_ + 1.0;
  }
  last_learn_t_ = ctx.t_s;
}

SpeedModelState AdaptiveMotion::speed_model() const {
  SpeedModelState s;
  s.learned_s = learned_s_;
  if (!(res_weight_ > 0.0) || !(res_sq_ > 0.0)) return s;
  s.residual_sigma_mps = std::sqrt(res_sq_ / res_weight_);
  s.correlation = std::clamp(res_lag_ / res_sq_, 0.0, kMaxCorrelation);
  if (!last_x_) return s;
  s.speed_mps = rls_.predict(*last_x_);
  s.sigma_mps = s.residual_sigma_mps * std::sqrt(1.0 + rls_.leverage(*last_x_));
  return s;
}

Eigen::Vector2d AdaptiveMotion::nhc_scale() const {
  if (!(nhc_weight_ > 0.0)) return Eigen::Vector2d::Ones();
  return (nhc_nis_ / nhc_weight_)
      .cwiseSqrt()
      .cwiseMax(opt_.nhc_scale_min)
      .cwiseMin(opt_.nhc_scale_max);
}

std::optional<filter::MotionMeasurement> AdaptiveMotion::measure(const filter::MotionContext& ctx) {
  std::optional<filter::MotionMeasurement> m =
      base_ ? base_->measure(ctx) : std::optional<filter::MotionMeasurement>{};
  last_x_ = normalised_features();
  if (!last_x_ || !ctx.nav) return m;
  // The INS velocity of the constrained point in the vehicle frame (filter/vehicle_measurement).
  const filter::VehicleFrame& vf = vehicle_frame();
  const Eigen::Vector3d b_g = ctx.bias ? ctx.bias->b_gyro_b : Eigen::Vector3d::Zero();
  const Eigen::Vector3d v_v_mps = vf.C_bv * (ctx.nav->C_bn().transpose() * ctx.nav->v_n +
                                             (features_.omega_b_radps() - b_g).cross(vf.lever_b_m));
  if (ctx.t_since_gnss_fix_s <= opt_.learn_within_s) {
    const double dt_s = ctx.t_s - last_learn_t_;
    if (!(dt_s > 0.0) || dt_s > kMaxLearnStep_s) {
      prev_res_.reset();
      last_learn_t_ = ctx.t_s;
    } else {
      learn(ctx, m, v_v_mps, *last_x_, dt_s);
    }
    return m;
  }
  if (!(ctx.t_since_gnss_fix_s > opt_.outage_after_s)) return m;
  if (m && m->stationary) return m;
  filter::MotionMeasurement out = m.value_or(filter::MotionMeasurement{});
  if (opt_.calibrate_nhc && out.sigma_lat_up_mps && learned_s_ >= opt_.warmup_s)
    out.sigma_lat_up_mps = out.sigma_lat_up_mps->cwiseProduct(nhc_scale());
  const SpeedModelState s = speed_model();
  if (opt_.speed && learned_s_ >= opt_.warmup_s && s.sigma_mps &&
      *s.sigma_mps <= opt_.max_speed_sigma_mps) {
    // Residuals correlated over the cadence carry less than their count of information: inflate
    // the variance by (1 + rho) / (1 - rho), the long-run variance of an AR(1) sequence's mean.
    const double inflation = (1.0 + s.correlation) / (1.0 - s.correlation);
    out.forward_speed_mps = *s.speed_mps;
    out.sigma_forward_mps = std::max(opt_.min_speed_sigma_mps, *s.sigma_mps * std::sqrt(inflation));
    out.speed_gate_chi2 = opt_.speed_gate_chi2;
  }
  if (!out.sigma_lat_up_mps && !out.forward_speed_mps) return m;
  return out;
}

MotionFactory with_adaptation(MotionFactory make_base, const AdaptOptions& opt,
                              double nhc_sigma_mps) {
  if (!opt.enabled) return make_base;
  if (!make_base && nhc_sigma_mps > 0.0)
    make_base = [nhc_sigma_mps]() {
      return std::make_unique<filter::FixedNhc>(nhc_sigma_mps, nhc_sigma_mps);
    };
  return [make_base, opt]() {
    return std::make_unique<AdaptiveMotion>(make_base ? make_base() : nullptr, opt);
  };
}

}  // namespace dkf::motion
