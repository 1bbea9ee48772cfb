#include "filter/filter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "filter/gnss_downweight.hpp"
#include "geodesy/wgs84.hpp"

namespace dkf::filter {

Filter::Filter(const NavState& initial, const FilterOptions& options)
    : opt_(options),
      ekf_(initial, options.ekf),
      pos_noise_(options.gnss_pos_adapt),
      vel_noise_(options.gnss_vel_adapt) {
  // A zero variance would stop the run at its first epoch with a numerical-health message that
  // hides the cause: an error model left at zero (e.g. a default-constructed ImuErrorModel).
  static const char* const kBlock[] = {"position", "velocity", "attitude", "accelerometer bias",
                                       "gyro bias"};
  const Mat15& P0 = ekf_.covariance();
  for (int i = 0; i < kStates; ++i)
    if (!(P0(i, i) > 0.0) || !std::isfinite(P0(i, i)))
      throw InputError(fmt::format(
          "the filter's initial {} variance is {} (state {}): give positive initial sigmas and "
          "IMU bias sigmas (imu.gyro_bias_deg_h, imu.acc_bias_mgal, filter.init_sigma_*)",
          kBlock[i / 3], P0(i, i), i));
  // The smoother's nodes hold the 15-state covariance only: with the GNSS correlated-error block
  // they would leave out P_xg, and the smoothed errors would ignore what the block explains.
  if (opt_.record_smoother_nodes && opt_.ekf.gnss_gm.enabled())
    throw InputError(
        "the RTS smoother (smoothed training targets) does not support the GNSS correlated-error "
        "state: leave experimental.gnss_gm_sigma_m at 0 for it");
  ekf_.set_track_transition(opt_.record_smoother_nodes);
  set_motion_source(nullptr);
}

void Filter::set_motion_source(std::unique_ptr<MotionSource> m) {
  if (!m && opt_.nhc_sigma_mps > 0.0)
    m = std::make_unique<FixedNhc>(opt_.nhc_sigma_mps, opt_.nhc_sigma_mps);
  motion_ = std::move(m);
}

bool Filter::navigate_without_covariance() {
  const bool ok = !motion_ && !model_ && !opt_.record_smoother_nodes;
  ekf_.set_navigation_only(ok);
  return ok;
}

void Filter::inflate_for_gap(double dt) {
  const double sa = opt_.gap_accel_sigma_mps2, sw = opt_.gap_rate_sigma_radps;
  Vec15 add = Vec15::Zero();
  for (int i = 0; i < 3; ++i) {
    add(kPos + i) = std::pow(0.5 * sa * dt * dt, 2);
    add(kVel + i) = std::pow(sa * dt, 2);
    add(kAtt + i) = std::pow(sw * dt, 2);
  }
  ekf_.inflate(add);
}

void Filter::bridge_gap(const ImuSample& prev, const ImuSample& s, double dt) {
  stats_.gaps.push_back({prev.t_s, dt});
  if (s.kind == ImuSample::Kind::kRate && prev.kind == ImuSample::Kind::kRate) {
    // A vehicle keeps turning and accelerating through a dropout: interpolate the rates across it.
    const int n = std::max(1, static_cast<int>(std::ceil(dt / std::max(opt_.gap_substep_s, 1e-4))));
    for (int i = 1; i <= n; ++i) {
      const double w = static_cast<double>(i) / n;
      ImuSample mid = s;
      mid.t_s = prev.t_s + w * dt;
      mid.gyro_b = (1.0 - w) * prev.gyro_b + w * s.gyro_b;
      mid.accel_b = (1.0 - w) * prev.accel_b + w * s.accel_b;
      if (i == n) mid = s;
      if (auto inc = builder_.push(mid)) ekf_.predict(*inc);
    }
  } else {
    // No IMU data: carry the position on at the last velocity.
    NavState nav = ekf_.nav();
    const geodesy::Radii R = geodesy::radii(nav.lat_rad);
    nav.lat_rad += nav.v_n.x() * dt / (R.R_M_m + nav.h_m);
    nav.lon_rad += nav.v_n.y() * dt / ((R.R_N_m + nav.h_m) * std::cos(nav.lat_rad));
    nav.h_m -= nav.v_n.z() * dt;
    nav.t_s = s.t_s;
    ekf_.set_nav(nav);
    ekf_.propagate_gnss_error(dt);
    builder_.reset();
    builder_.push(s);
  }
  inflate_for_gap(dt);
}

void Filter::check_health() const {
  const NavState& n = ekf_.nav();
  const Mat15& P = ekf_.covariance();
  bool ok = std::isfinite(n.lat_rad) && std::isfinite(n.lon_rad) && std::isfinite(n.h_m) &&
            n.v_n.allFinite() && n.q_bn.coeffs().allFinite();
  for (int i = 0; ok && i < kStates; ++i)
    ok = std::isfinite(P(i, i)) && P(i, i) > 0.0 && P(i, i) < 1e12;
  if (!ok)
    throw NumericalError(
        fmt::format("epoch {} (t = {:.3f} s): the solution or its covariance is no longer finite "
                    "and positive; stopping "
                    "instead of writing NaN (position sigma {:.3g} m)",
                    rec_.index, rec_.t_s, std::sqrt(std::abs(P(0, 0)))));
}

void Filter::begin_node() {
  if (!opt_.record_smoother_nodes) return;
  pending_node_.record_index = k_ - 1;
  pending_node_.t_s = rec_.t_s;
  pending_node_.P_prior = ekf_.covariance();
  pending_node_.dx_prior = ekf_.error_state();
}

void Filter::end_node(bool gnss) {
  if (!opt_.record_smoother_nodes) return;
  pending_node_.gnss = gnss;
  pending_node_.Phi_from_prev = ekf_.take_transition();
  pending_node_.P_post = ekf_.covariance();
  pending_node_.dx_post = ekf_.error_state();
  nodes_.push_back(pending_node_);
}

namespace {

bool finite_positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

/// A measurement the filter can use: every value present is finite and every sigma positive.
bool usable(const MotionMeasurement& m) {
  if (m.sigma_lat_up_mps &&
      !(finite_positive(m.sigma_lat_up_mps->x()) && finite_positive(m.sigma_lat_up_mps->y())))
    return false;
  if (m.forward_speed_mps &&
      !(std::isfinite(*m.forward_speed_mps) && finite_positive(m.sigma_forward_mps)))
    return false;
  if (m.stationary && !(finite_positive(m.sigma_zupt_mps) && finite_positive(m.sigma_zaru_radps)))
    return false;
  if (!m.lat_up_mps.allFinite()) return false;
  if (m.v_n_mps && !(m.v_n_mps->allFinite() && finite_positive(m.sigma_v_n_mps))) return false;
  if (m.yaw_rad && !(std::isfinite(*m.yaw_rad) && finite_positive(m.sigma_yaw_rad))) return false;
  return true;
}

}  // namespace

void Filter::apply_motion(double t_s) {
  if (!motion_ || t_s - last_motion_t_ < opt_.motion_interval_s - 1e-9) return;
  last_motion_t_ = t_s;
  const MotionContext ctx{t_s, &ekf_.nav(), &ekf_.bias(), opt_.outages.in_outage(t_s),
                          t_s - last_accepted_t_};
  const std::optional<MotionMeasurement> m = motion_->measure(ctx);
  if (!m || !usable(*m)) {
    ++stats_.motion_silent;
    return;
  }
  MotionDiag& d = rec_.motion;
  d.p_stationary = m->p_stationary;
  const VehicleFrame& vf = motion_->vehicle_frame();
  begin_node();
  const ConsiderStates consider{!opt_.motion_corrects_position, !opt_.motion_corrects_heading};
  if (m->stationary) {
    ekf_.update_zero_velocity(m->sigma_zupt_mps);
    ekf_.update_zero_rate(m->sigma_zaru_radps);
    d.stationary = true;
    ++stats_.zero_velocity_updates;
  } else {
    // The constraint and the speed are independent measurements (diagonal noise): one after the
    // other, so that the speed alone can be gated.
    if (m->sigma_lat_up_mps)
      ekf_.update_vehicle_velocity<2>(vf, {1, 2}, m->lat_up_mps, *m->sigma_lat_up_mps, 0.0,
                                      consider);
    if (m->forward_speed_mps) {
      const UpdateResult r = ekf_.update_vehicle_velocity<1>(
          vf, {0}, Eigen::Matrix<double, 1, 1>(*m->forward_speed_mps),
          Eigen::Matrix<double, 1, 1>(m->sigma_forward_mps), m->speed_gate_chi2, consider);
      d.speed_rejected = !r.accepted;
      if (!r.accepted) ++stats_.motion_speed_rejected;
    }
  }
  if (m->v_n_mps)
    ekf_.update_velocity(*m->v_n_mps, Eigen::Vector3d::Constant(m->sigma_v_n_mps), 0.0);
  if (m->yaw_rad) ekf_.update_heading(*m->yaw_rad, m->sigma_yaw_rad);
  if (m->sigma_lat_up_mps) {
    d.sigma_lat_mps = m->sigma_lat_up_mps->x();
    d.sigma_up_mps = m->sigma_lat_up_mps->y();
  }
  if (m->forward_speed_mps) {
    d.forward_speed_mps = *m->forward_speed_mps;
    d.sigma_forward_mps = m->sigma_forward_mps;
  }
  d.applied = true;
  ++stats_.motion_updates;
  end_node(false);
  ekf_.feedback();
}

void Filter::apply_gnss(const ImuSample& s) {
  // The fixes that belong to this epoch: at or before it, within the tolerance. Older ones are
  // stale.
  while (!pending_.empty() && pending_.front().t_s < s.t_s - opt_.gnss_time_tolerance_s) {
    pending_.pop_front();
    ++stats_.gnss_stale;
  }
  if (pending_.empty() || pending_.front().t_s > s.t_s + kFixTimeSlack_s) return;
  const GnssFix fix = pending_.front();
  pending_.pop_front();
  rec_.gnss_due = true;
  ++stats_.gnss_due;
  rec_.nav = ekf_.nav();
  rec_.bias = ekf_.bias();
  rec_.f_b = ekf_.last_f_b();
  rec_.omega_b = ekf_.last_omega_b();
  const bool outage = opt_.outages.in_outage(fix.t_s);
  std::optional<ModelPrediction> pred;
  if (model_ && (outage || opt_.model_prior_with_gnss)) pred = model_->predict(rec_);
  if (pred) {
    // x+-_t replaces the prior x-_t (the paper's section 3).
    ekf_.set_error_state(pred->dx);
    ekf_.inflate(pred->variance);
    rec_.model_prior = true;
  }
  // An injected model prior is a known input to the smoother: the node's prior is what the
  // update started from.
  begin_node();
  if (outage) {
    rec_.in_outage = true;
    ++stats_.gnss_hidden;
    if (pred) {
      rec_.dx_posterior = pred->dx;
      end_node(false);
      ekf_.feedback();
    }
    return;
  }
  const UpdateResult r = update_gnss_position(fix, s.t_s - fix.t_s);
  bool vel_used = false;
  if (opt_.gnss_velocity && fix.has_velocity()) {
    update_gnss_velocity(fix);
    vel_used = !rec_.gnss_vel_rejected;
  }
  rec_.dx_posterior = ekf_.error_state();
  if (r.accepted || vel_used || pred) end_node(r.accepted);
  ekf_.feedback();
}

bool Filter::should_reacquire(double t_s) const {
  const int n = std::min(opt_.gnss_reacquire_fixes, kReacquireMax);
  if (n < 1 || rejected_run_ < static_cast<std::size_t>(n)) return false;
  // The ring holds the newest rejected innovation at rejected_run_ - 1.
  const auto innov = [&](int back) {
    return rejected_innov_[(rejected_run_ - 1 - static_cast<std::size_t>(back)) % kReacquireMax];
  };
  if (opt_.gnss_reacquire_drift_mps > 0.0 && rejected_run_ <= kReacquireMax) {
    // Only the newest fix's time is kept: the budget at t_s bounds the older fixes' too.
    const double budget =
        opt_.gnss_reacquire_spread_m + opt_.gnss_reacquire_drift_mps * (t_s - last_accepted_t_);
    bool drift = true;
    for (int i = 0; i < n && drift; ++i) drift = (innov(i) - last_accepted_innov_).norm() <= budget;
    if (drift) return true;
  }
  // After this long on the INS alone GNSS is the better bet, whatever the innovations do (a MEMS
  // INS drifts so fast that they never settle).
  return opt_.gnss_reacquire_after_s > 0.0 &&
         t_s - rejecting_since_t_ >= opt_.gnss_reacquire_after_s;
}

UpdateResult Filter::update_gnss_position(const GnssFix& given, double dt_since_fix_s) {
  GnssFix fix = given;
  fix.sigma_ned_m = pos_noise_.sigma(given.sigma_ned_m);
  if (fix.t_s - last_fix_tried_t_ >= 5.0) {
    // GNSS resumes (after an outage or a gap): rejections before it are not part of a run now.
    resumed_t_ = fix.t_s;
    rejected_run_ = 0;
  }
  last_fix_tried_t_ = fix.t_s;
  const double gate = opt_.ekf.innovation_gate_chi2;
  UpdateResult r = ekf_.update_position(fix, dt_since_fix_s, gate);
  stats_.nis_pos.add(r.nis);
  const std::size_t q = static_cast<std::size_t>(std::clamp(fix.quality, 0, 7));
  ++stats_.gnss_tried_by_quality[q];
  if (fix.t_s - resumed_t_ < 10.0) stats_.nis_pos_resumed.add(r.nis);
  rec_.nis = r.nis;
  rec_.gnss_innovation_m = r.innovation;
  rec_.gnss_innovation_sigma_m = r.innovation_var.cwiseSqrt();
  rec_.gnss_gate_chi2 = gate;
  bool downweighted = false;
  // Only from a fix that was used: a step or a jump starts with a fix far beyond the limit, and
  // the fixes after it, in the run of rejections, are rejected as before even when the INS's
  // growing covariance brings their NIS under the limit (a MEMS INS after a few rejected fixes).
  if (!r.accepted && rejected_run_ == 0 && opt_.gnss_downweight_below_chi2 > gate && gate > 0.0 &&
      r.nis <= opt_.gnss_downweight_below_chi2) {
    GnssFix wide = fix;
    wide.sigma_ned_m *=
        std::sqrt(downweight_factor(r.innovation, r.innovation_var, fix.sigma_ned_m, gate));
    r = ekf_.update_position(wide, dt_since_fix_s, 0.0);
    downweighted = rec_.gnss_downweighted = r.accepted;
    if (r.accepted) ++stats_.gnss_downweighted;
  }
  if (!r.accepted) {
    if (rejected_run_ == 0) rejecting_since_t_ = fix.t_s;
    rejected_innov_[rejected_run_ % kReacquireMax] = r.innovation;
    ++rejected_run_;
    if (should_reacquire(fix.t_s)) {
      // The INS drifted further than its covariance says: widen the position variances by the
      // squared innovation (which the fix then mostly corrects), and the velocity variances by the
      // squared drift rate since the last accepted fix (at most 1 s back counts: a drift built up
      // over an outage is a position error more than a velocity one), and apply it without the
      // gate.
      const double since_s = std::max(1.0, std::min(fix.t_s - last_accepted_t_, 1e6));
      Vec15 add = Vec15::Zero();
      add.head<3>() = r.innovation.cwiseAbs2();
      add.segment<3>(3) = (r.innovation / since_s).cwiseAbs2();
      ekf_.inflate(add);
      r = ekf_.update_position(fix, dt_since_fix_s, 0.0);
      rec_.gnss_reacquired = r.accepted;
      if (r.accepted) ++stats_.gnss_reacquired;
    }
  }
  if (r.accepted) {
    rejected_run_ = 0;
    last_accepted_t_ = fix.t_s;
    last_accepted_innov_ = r.innovation;
    // A down-weighted fix is an outlier to the noise statistics: its innovation would widen R.
    if (!downweighted)
      pos_noise_.observe(fix.t_s, r.innovation, r.innovation_var - fix.sigma_ned_m.cwiseAbs2());
    ++stats_.gnss_used;
  } else {
    ++stats_.gnss_rejected;
    ++stats_.gnss_rejected_by_quality[q];
  }
  rec_.gnss_quality = fix.quality;
  rec_.gnss_used = r.accepted;
  rec_.gnss_rejected = !r.accepted;
  return r;
}

void Filter::update_gnss_velocity(const GnssFix& fix) {
  const Eigen::Vector3d sigma = vel_noise_.sigma(fix.sigma_v_mps);
  const UpdateResult r = ekf_.update_velocity(fix.v_n, sigma);
  stats_.nis_vel.add(r.nis);
  rec_.gnss_vel_rejected = !r.accepted;
  rec_.gnss_vel_tried = true;
  rec_.gnss_vel_innovation_mps = r.innovation;
  rec_.gnss_vel_innovation_sigma_mps = r.innovation_var.cwiseSqrt();
  rec_.gnss_vel_nis = r.nis;
  if (r.accepted) {
    vel_noise_.observe(fix.t_s, r.innovation, r.innovation_var - sigma.cwiseAbs2());
    ++stats_.gnss_vel_used;
  } else {
    ++stats_.gnss_vel_rejected;
  }
}

void Filter::select_imu_noise(double t_s) {
  const UnaidedImuNoise& u = opt_.unaided_imu;
  const bool unaided = t_s - last_accepted_t_ > u.after_s;
  if (unaided) ++stats_.unaided_imu_epochs;
  if (unaided == unaided_) return;
  unaided_ = unaided;
  const ImuErrorModel& m = opt_.ekf.imu;
  ekf_.set_white_noise(
      unaided && u.arw_rad_per_sqrt_s > 0.0 ? u.arw_rad_per_sqrt_s : m.arw_rad_per_sqrt_s,
      unaided && u.vrw_mps_per_sqrt_s > 0.0 ? u.vrw_mps_per_sqrt_s : m.vrw_mps_per_sqrt_s);
}

const EpochRecord& Filter::feed(const ImuSample& s) {
  rec_ = EpochRecord{};
  rec_.index = k_;
  rec_.t_s = s.t_s;
  if (!prev_) {
    builder_.push(s);
  } else {
    const double dt = s.t_s - prev_->t_s;
    if (!(dt > 0.0))
      throw InputError(fmt::format("IMU record {} (t = {} s) is not after the previous one ({} s)",
                                   k_, s.t_s, prev_->t_s));
    // The noise of the interval is decided at its start (the last accepted fix by then).
    if (opt_.unaided_imu.enabled()) select_imu_noise(prev_->t_s);
    if (dt > opt_.max_imu_gap_s) {
      bridge_gap(*prev_, s, dt);
    } else if (auto inc = builder_.push(s)) {
      ekf_.predict(*inc);
    }
  }
  prev_ = s;
  ++k_;
  ++stats_.epochs;
  if (motion_) motion_->observe(s);
  apply_motion(s.t_s);
  apply_gnss(s);
  rec_.nav = ekf_.nav();
  rec_.nav.t_s = s.t_s;
  rec_.bias = ekf_.bias();
  rec_.sigma = ekf_.covariance().diagonal().cwiseSqrt();
  rec_.f_b = ekf_.last_f_b();
  rec_.omega_b = ekf_.last_omega_b();
  check_health();
  if (model_ && rec_.gnss_used) model_->observe(rec_);
  if (sink_) sink_(rec_);
  return rec_;
}

}  // namespace dkf::filter
