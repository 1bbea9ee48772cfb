#include "motion/learned_source.hpp"

#include <cmath>

#include "motion/motion_data.hpp"

namespace dkf::motion {

LearnedMotion::LearnedMotion(MotionModel model, const MotionUse& use)
    : model_(std::move(model)), use_(use) {
  vf_.C_bv = model_.C_bv;
  vf_.lever_b_m = use_.lever_b_m.value_or(model_.lever_b_m);
  model_.net.reset_stream();
}

void LearnedMotion::check_inputs(std::string model_name, std::string data_name) {
  check_ = InputCheck{std::move(model_name), std::move(data_name)};
}

void LearnedMotion::observe(const ImuSample& raw) {
  const double nominal_dt = 1.0 / model_.imu_rate_hz;
  const double dt = prev_t_ ? raw.t_s - *prev_t_ : nominal_dt;
  prev_t_ = raw.t_s;
  if (dt > use_.max_gap_s || !(dt > 0.0)) {
    model_.net.reset_stream();
    ready_ = false;
    ++resets_;
    if (!(dt > 0.0)) return;
  }
  const Channels c = imu_channels(raw, dt);
  if (!c.allFinite()) {
    // A broken record would poison the window for its whole length: start it again.
    model_.net.reset_stream();
    ready_ = false;
    ++resets_;
    return;
  }
  if (check_ && !check_->done) {
    check_->sum_f_b_mps2 += c.tail<3>();
    if (++check_->records >= std::lround(MotionModel::kForceCheckSeconds * model_.imu_rate_hz)) {
      check_->done = true;
      model_.check_specific_force(check_->sum_f_b_mps2 / check_->records, check_->model_name,
                                  check_->data_name);
    }
  }
  float x[kChannels];
  for (int i = 0; i < kChannels; ++i) x[i] = static_cast<float>(c(i));
  const learn::Vec<float>* out = model_.net.push(x);
  ready_ = out != nullptr;
  if (ready_)
    for (int i = 0; i < kHeadSize; ++i) head_[static_cast<std::size_t>(i)] = (*out)(i);
}

std::optional<filter::MotionMeasurement> LearnedMotion::measure(const filter::MotionContext&) {
  if (!ready_) return std::nullopt;
  for (double z : head_)
    if (!std::isfinite(z)) return std::nullopt;
  const HeadOutput o = decode(model_.head, head_);
  filter::MotionMeasurement m;
  m.p_stationary = o.p_stationary;
  if (use_.stops && o.p_stationary > use_.stationary_threshold) {
    m.stationary = true;
    m.sigma_zupt_mps = use_.sigma_zupt_mps;
    m.sigma_zaru_radps = use_.sigma_zaru_radps;
    return m;
  }
  if (use_.nhc)
    m.sigma_lat_up_mps =
        model_.nhc_calibration.apply(Eigen::Vector2d(o.sigma_lat_mps, o.sigma_up_mps)) *
        use_.nhc_sigma_scale;
  if (use_.speed) {
    m.forward_speed_mps = o.forward_speed_mps;
    m.sigma_forward_mps = o.sigma_forward_mps * use_.speed_sigma_scale;
    m.speed_gate_chi2 = use_.speed_gate_chi2;
  }
  if (!m.sigma_lat_up_mps && !m.forward_speed_mps) return std::nullopt;
  return m;
}

}  // namespace dkf::motion
