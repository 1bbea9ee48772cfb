#include "filter/runner.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/error.hpp"
#include "geodesy/wgs84.hpp"

namespace dkf::filter {

FilterRunner::FilterRunner(std::shared_ptr<const std::vector<ImuSample>> imu,
                           std::shared_ptr<const std::vector<GnssFix>> gnss,
                           const NavState& initial, const RunOptions& options)
    : imu_(std::move(imu)), gnss_(std::move(gnss)), opt_(options), ekf_(initial, options.ekf) {
  if (imu_->size() < 2) throw InputError("the data set has fewer than two IMU records");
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
  ekf_.set_track_transition(opt_.record_smoother_nodes);
}

FilterRunner::FilterRunner(const FilterRunner& o)
    : imu_(o.imu_),
      gnss_(o.gnss_),
      opt_(o.opt_),
      ekf_(o.ekf_),
      builder_(o.builder_),
      model_(o.model_ ? o.model_->clone() : nullptr),
      k_(o.k_),
      j_(o.j_),
      rec_(o.rec_),
      stats_(o.stats_),
      nodes_(o.nodes_),
      pending_(o.pending_) {}

FilterRunner& FilterRunner::operator=(const FilterRunner& o) {
  if (this != &o) {
    FilterRunner tmp(o);
    *this = std::move(tmp);
  }
  return *this;
}

void FilterRunner::inflate_for_gap(double dt) {
  const double sa = opt_.gap_accel_sigma_mps2, sw = opt_.gap_rate_sigma_radps;
  Vec15 add = Vec15::Zero();
  for (int i = 0; i < 3; ++i) {
    add(kPos + i) = std::pow(0.5 * sa * dt * dt, 2);
    add(kVel + i) = std::pow(sa * dt, 2);
    add(kAtt + i) = std::pow(sw * dt, 2);
  }
  ekf_.inflate(add);
}

void FilterRunner::bridge_gap(const ImuSample& prev, const ImuSample& s, double dt) {
  stats_.gaps.push_back({prev.t_s, dt});
  if (s.kind == ImuSample::Kind::kRate && prev.kind == ImuSample::Kind::kRate) {
    // A vehicle keeps turning and accelerating through a dropout: interpolate the rates across it.
    const int n = std::max(1, static_cast<int>(std::ceil(dt / std::max(opt_.nominal_dt_s, 1e-4))));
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
    builder_.reset();
    builder_.push(s);
  }
  inflate_for_gap(dt);
}

void FilterRunner::check_health() const {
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

void FilterRunner::begin_node() {
  if (!opt_.record_smoother_nodes) return;
  pending_.record_index = k_ - 1;
  pending_.t_s = rec_.t_s;
  pending_.P_prior = ekf_.covariance();
  pending_.dx_prior = ekf_.error_state();
}

void FilterRunner::end_node(bool gnss) {
  if (!opt_.record_smoother_nodes) return;
  pending_.gnss = gnss;
  pending_.Phi_from_prev = ekf_.take_transition();
  pending_.P_post = ekf_.covariance();
  pending_.dx_post = ekf_.error_state();
  nodes_.push_back(pending_);
}

const EpochRecord& FilterRunner::step() {
  const ImuSample& s = (*imu_)[k_];
  rec_ = EpochRecord{};
  rec_.index = k_;
  rec_.t_s = s.t_s;
  if (k_ == 0) {
    builder_.push(s);
  } else {
    const double dt = s.t_s - (*imu_)[k_ - 1].t_s;
    if (!(dt > 0.0))
      throw InputError(
          fmt::format("IMU record {} (t = {} s) is not after the previous one", k_, s.t_s));
    if (dt > opt_.max_imu_gap_s) {
      bridge_gap((*imu_)[k_ - 1], s, dt);
    } else if (auto inc = builder_.push(s)) {
      ekf_.predict(*inc);
    }
  }
  ++k_;
  ++stats_.epochs;
  if (opt_.nhc_sigma_mps > 0.0 && s.t_s - last_nhc_t_ >= opt_.nhc_interval_s - 1e-9) {
    last_nhc_t_ = s.t_s;
    begin_node();
    ekf_.update_nonholonomic(opt_.nhc_sigma_mps, opt_.nhc_sigma_mps);
    end_node(false);
    ekf_.feedback();
  }

  // GNSS fixes that belong to this epoch: at or before it, within the tolerance. Older ones are
  // stale.
  const auto& gnss = *gnss_;
  while (j_ < gnss.size() && gnss[j_].t_s < s.t_s - opt_.gnss_time_tolerance_s) {
    ++j_;
    ++stats_.gnss_stale;
  }
  if (j_ < gnss.size() && gnss[j_].t_s <= s.t_s + 1e-9) {
    const GnssFix& fix = gnss[j_++];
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
    } else {
      const UpdateResult r = ekf_.update_position(fix, s.t_s - fix.t_s);
      rec_.nis = r.nis;
      rec_.gnss_used = r.accepted;
      rec_.gnss_rejected = !r.accepted;
      if (r.accepted)
        ++stats_.gnss_used;
      else
        ++stats_.gnss_rejected;
      bool vel_used = false;
      if (opt_.gnss_velocity && fix.has_velocity())
        vel_used = ekf_.update_velocity(fix.v_n, fix.sigma_v_mps).accepted;
      rec_.dx_posterior = ekf_.error_state();
      if (r.accepted || vel_used || pred) end_node(r.accepted);
      ekf_.feedback();
    }
  }
  rec_.nav = ekf_.nav();
  rec_.nav.t_s = s.t_s;
  rec_.bias = ekf_.bias();
  rec_.sigma = ekf_.covariance().diagonal().cwiseSqrt();
  rec_.f_b = ekf_.last_f_b();
  rec_.omega_b = ekf_.last_omega_b();
  check_health();
  if (model_ && rec_.gnss_used) model_->observe(rec_);
  return rec_;
}

}  // namespace dkf::filter
