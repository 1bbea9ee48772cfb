#include "pipeline/prepare/preparation.hpp"

#include <algorithm>

namespace dkf::pipeline {

ImuPreparation::ImuPreparation(const PreparationOptions& opt)
    : opt_(opt), screener_(opt.max_imu_gap_s, opt.drop_interpolated_imu ? 4 : 0) {}

void ImuPreparation::push(const ImuSample& raw) {
  screener_.push(raw);
}

void ImuPreparation::finish() {
  if (finished_) return;
  finished_ = true;
  screener_.finish();
}

// pipeline::shift_gyro on the stream: the gyro of record k is the screened gyro interpolated
// linearly at t_k + lag (unchanged outside the screened records' span), from the first record at or
// after that time and the one before it. A record waits until a screened record at or after its
// target time has come (or the input has ended).
bool ImuPreparation::pop_lagged(ImuSample& out) {
  const double lag = opt_.gyro_lag_s;
  if (lag == 0.0) return screener_.pop(out);
  ImuSample s;
  while (screener_.pop(s)) {
    if (!first_t_) first_t_ = s.t_s;
    win_.push_back(s);
  }
  if (out_pos_ >= win_.size()) return false;
  const double target = win_[out_pos_].t_s + lag;
  if (win_.back().t_s < target && !finished_) return false;
  while (out_pos_ > 0 && win_.size() >= 2 && win_[1].t_s < target) {
    win_.pop_front();
    --out_pos_;
  }
  out = win_[out_pos_++];
  if (out.kind == ImuSample::Kind::kRate && target >= *first_t_ && target <= win_.back().t_s) {
    const auto it = std::lower_bound(win_.begin(), win_.end(), target,
                                     [](const ImuSample& r, double v) { return r.t_s < v; });
    if (it == win_.begin()) {
      out.gyro_b = it->gyro_b;
    } else {
      const ImuSample& b = *it;
      const ImuSample& a = *(it - 1);
      const double w = (target - a.t_s) / (b.t_s - a.t_s);
      out.gyro_b = (1.0 - w) * a.gyro_b + w * b.gyro_b;
    }
  }
  return true;
}

bool ImuPreparation::pop(ImuSample& out) {
  while (pop_lagged(out)) {
    // An alignment starts the filter later than the data: the records before it are not used.
    if (!trimmed_ && opt_.start_t_s && out.t_s < *opt_.start_t_s - 1e-9) continue;
    trimmed_ = true;
    return true;
  }
  return false;
}

RecordPreparation::RecordPreparation(io::RecordSource& src, const PreparationOptions& opt)
    : src_(src), gnss_stage_(opt.gnss_stage), imu_(opt) {}

bool RecordPreparation::next_imu(ImuSample& out) {
  while (!imu_.pop(out)) {
    if (src_done_) return false;
    ImuSample s;
    if (src_.next_imu(s)) {
      imu_.push(s);
    } else {
      src_done_ = true;
      imu_.finish();
    }
  }
  return true;
}

bool RecordPreparation::next_gnss(GnssFix& out) {
  while (src_.next_gnss(out))
    if (!gnss_stage_ || gnss_stage_(out)) return true;
  return false;
}

}  // namespace dkf::pipeline
