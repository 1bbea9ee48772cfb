#include "pipeline/prepare/track_aligner.hpp"

#include "common/error.hpp"

namespace dkf::pipeline {

TrackAligner::TrackAligner(const Eigen::Vector3d& lever_arm_b_m, double min_speed_mps,
                           double buffer_s)
    : lever_arm_b_m_(lever_arm_b_m), min_speed_mps_(min_speed_mps), buffer_s_(buffer_s) {}

void TrackAligner::add_imu(const ImuSample& s_v) {
  imu_.push_back(s_v);
  if (imu_.size() % 1024 == 0) trim();
}

void TrackAligner::add_gnss(const GnssFix& fix) {
  gnss_.push_back(fix);
}

void TrackAligner::trim() {
  // Drop the oldest quarter of the allowance at once, so that trimming stays rare.
  const double t_keep = imu_.back().t_s - buffer_s_;
  if (imu_.front().t_s >= t_keep - 0.25 * buffer_s_) return;
  std::size_t k = 0;
  while (k < imu_.size() && imu_[k].t_s < t_keep) ++k;
  imu_.erase(imu_.begin(), imu_.begin() + static_cast<std::ptrdiff_t>(k));
  std::size_t j = 0;
  while (j + 2 < gnss_.size() && gnss_[j + 2].t_s < t_keep) ++j;
  gnss_.erase(gnss_.begin(), gnss_.begin() + static_cast<std::ptrdiff_t>(j));
  fixes_at_last_try_ = 0;
}

std::optional<ins::Alignment> TrackAligner::try_align() {
  if (result_) return result_;
  if (gnss_.size() < 3 || imu_.size() < 2 || gnss_.size() == fixes_at_last_try_) return {};
  // align_on_track skips fixes after the last IMU record: wait until the IMU covers them all.
  if (imu_.back().t_s < gnss_.back().t_s) return {};
  fixes_at_last_try_ = gnss_.size();
  const ins::GnssKinematics kin = ins::gnss_kinematics(gnss_);
  try {
    result_ = ins::align_on_track(imu_, gnss_, kin, lever_arm_b_m_, min_speed_mps_);
  } catch (const InputError&) {
    return {};  // not moving yet
  }
  // The fix it starts from needs two after it (velocity and acceleration from central
  // differences): with fewer, the next fixes may change its kinematics.
  if (result_->state.t_s > gnss_[gnss_.size() - 3].t_s) {
    result_.reset();
    return {};
  }
  imu_.clear();
  imu_.shrink_to_fit();
  gnss_.clear();
  gnss_.shrink_to_fit();
  return result_;
}

double TrackAligner::span_s() const {
  return imu_.size() < 2 ? 0.0 : imu_.back().t_s - imu_.front().t_s;
}

}  // namespace dkf::pipeline
