#include "pipeline/live_run.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "common/units.hpp"
#include "filter/outages.hpp"
#include "pipeline/run.hpp"

namespace dkf::pipeline {

LiveRun::LiveRun(const Options& opt, const pipeline::PrepareOptions& align, const LiveOptions& live,
                 Output out, MotionFactory make_motion, StepFactory make_step)
    : opt_(opt),
      live_(live),
      out_(std::move(out)),
      make_motion_(std::move(make_motion)),
      make_step_(std::move(make_step)),
      // No SourceInfo::initial: the start is decided on the stream (start()).
      prep_(preparation_options(io::SourceInfo{}, opt)) {
  using M = pipeline::PrepareOptions::Mounting;
  if (align.mounting == M::kEstimate)
    throw InputError(
        "align.mounting: estimate needs the whole data set, which a stream does not have: run "
        "'dkf ekf' once on a recording and give its estimate as align.mounting: given with "
        "align.mounting_rpy_deg");
  if (align.estimate_time_offset)
    throw InputError(
        "align.imu_time_offset_s: estimate needs the whole data set, which a stream does not "
        "have: give the offset 'dkf ekf' estimated on a recording (in seconds)");
  if (align.mounting == M::kGiven) C_bv_ = dcm_from_euler(align.mounting_rpy_rad);
  imu_offset_s_ = align.imu_time_offset_s;
  if (align.align != pipeline::PrepareOptions::Align::kReference)
    aligner_.emplace(align.lever_arm_b_m, align.min_speed_mps, live.align_buffer_s);
}

void LiveRun::start_at(const NavState& initial, const ImuBias& bias) {
  if (filter_ || any_imu_) throw InputError("an init record must come before the first IMU record");
  start(initial, bias, initial.t_s);
  start_note_ = fmt::format("started from the init record at t = {:.3f} s", initial.t_s);
}

void LiveRun::start(const NavState& initial, const ImuBias& bias, double t_first_s) {
  filter::FilterOptions fo = opt_.filter;
  fo.ekf.initial_bias = bias;
  // The gap sub-step: the data's median interval, as pipeline::run takes it from its planning pass
  // (here from the records seen before the start; the configured one without any).
  std::vector<double> dt;
  for (std::size_t k = 1; k < waiting_imu_.size(); ++k)
    dt.push_back(waiting_imu_[k].t_s - waiting_imu_[k - 1].t_s);
  if (!dt.empty()) {
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    fo.gap_substep_s = dt[dt.size() / 2];
  }
  filter::Filter f(initial, fo);
  if (make_step_) f.set_modelling_step(make_step_());
  if (make_motion_) f.set_motion_source(make_motion_());
  filter_.emplace(std::move(f), live_.replay);
  aligner_.reset();
  // What came before the start, in the order pipeline::run feeds it: every fix read (the filter
  // applies each at its epoch, or counts it stale), then the records from the start on.
  if (!opt_.imu_only)
    for (const GnssFix& fix : waiting_fixes_) filter_->feed(fix);
  waiting_fixes_.clear();
  for (const ImuSample& s : waiting_imu_)
    if (s.t_s >= t_first_s - 1e-9) feed_epoch(s);
  waiting_imu_.clear();
  waiting_imu_.shrink_to_fit();
}

void LiveRun::push_imu(const ImuSample& raw) {
  any_imu_ = true;
  ImuSample s = raw;
  s.t_s += imu_offset_s_;
  s.gyro_b = C_bv_ * s.gyro_b;
  s.accel_b = C_bv_ * s.accel_b;
  if (!filter_ && aligner_) aligner_->add_imu(s);
  prep_.push(s);
  drain();
}

void LiveRun::push_gnss(const GnssFix& fix) {
  if (filter_) {
    if (!opt_.imu_only) filter_->feed(fix);
    return;
  }
  if (aligner_) aligner_->add_gnss(fix);
  waiting_fixes_.push_back(fix);
}

void LiveRun::drain() {
  ImuSample s;
  while (prep_.pop(s)) {
    if (filter_) {
      feed_epoch(s);
      continue;
    }
    waiting_imu_.push_back(s);
    if (!aligner_) continue;
    if (waiting_imu_.size() > 2 &&
        waiting_imu_.back().t_s - waiting_imu_.front().t_s > live_.align_buffer_s * 1.25) {
      const double t_keep = waiting_imu_.back().t_s - live_.align_buffer_s;
      waiting_imu_.erase(std::remove_if(waiting_imu_.begin(), waiting_imu_.end(),
                                        [t_keep](const ImuSample& r) { return r.t_s < t_keep; }),
                         waiting_imu_.end());
    }
    if (const auto a = aligner_->try_align()) {
      const Eigen::Vector3d rpy = a->state.rpy() * units::kRadToDeg;
      start_note_ = fmt::format(
          "aligned on the GNSS track at t = {:.2f} s: roll {:.2f}, pitch {:.2f}, yaw {:.2f} deg, "
          "speed {:.2f} m/s",
          a->state.t_s, rpy.x(), rpy.y(), rpy.z(), a->state.v_n.norm());
      start(a->state, a->bias, a->state.t_s);
    }
  }
}

void LiveRun::feed_epoch(const ImuSample& s) {
  const filter::EpochRecord& rec = filter_->feed(s);
  if (out_) out_(rec);
}

void LiveRun::finish() {
  prep_.finish();
  drain();
  if (!filter_) {
    if (!aligner_)
      throw InputError("the stream ended without an init record (align.mode: reference needs one)");
    if (!any_imu_) throw InputError("the stream ended without an IMU record");
    throw InputError(fmt::format(
        "the stream ended before the filter could start: no init record, and the GNSS track "
        "never moved fast enough for an alignment (align.min_speed_mps) in {:.1f} s of records",
        aligner_->span_s()));
  }
}

}  // namespace dkf::pipeline
