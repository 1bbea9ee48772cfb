#include "pipeline/preparation.hpp"

#include <algorithm>

namespace dkf::pipeline {

RecordPreparation::RecordPreparation(RecordSource& src, const PreparationOptions& opt)
    : src_(src), opt_(opt), screener_(opt.max_imu_gap_s, opt.drop_interpolated_imu ? 4 : 0) {}

bool RecordPreparation::next_screened(ImuSample& out) {
  while (!screener_.pop(out)) {
    if (src_done_) return false;
    ImuSample s;
    if (src_.next_imu(s)) {
      screener_.push(s);
    } else {
      src_done_ = true;
      screener_.finish();
    }
  }
  return true;
}

// ins::shift_gyro on the stream: the gyro of record k is the screened gyro interpolated linearly at
// t_k + lag (unchanged outside the screened records' span), from the first record at or after that
// time and the one before it.
bool RecordPreparation::next_lagged(ImuSample& out) {
  const double lag = opt_.gyro_lag_s;
  if (lag == 0.0) return next_screened(out);
  for (;;) {
    if (out_pos_ >= win_.size()) {
      ImuSample s;
      if (!next_screened(s)) return false;
      if (!first_t_) first_t_ = s.t_s;
      win_.push_back(s);
      continue;
    }
    const double target = win_[out_pos_].t_s + lag;
    if (win_.back().t_s < target && !screened_done_) {
      ImuSample s;
      if (next_screened(s))
        win_.push_back(s);
      else
        screened_done_ = true;
      continue;
    }
    while (out_pos_ > 0 && win_.size() >= 2 && win_[1].t_s < target) {
      win_.pop_front();
      --out_pos_;
    }
    out = win_[out_pos_++];
    if (out.kind == ImuSample::Kind::kRate && target >= *first_t_ && target <= win_.back().t_s) {
      const auto it = std::lower_bound(win_.begin(), win_.end(), target,
                                       [](const ImuSample& s, double v) { return s.t_s < v; });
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
}

bool RecordPreparation::next_imu(ImuSample& out) {
  while (next_lagged(out)) {
    // An alignment starts the filter later than the data: the records before it are not used.
    if (!trimmed_ && opt_.start_t_s && out.t_s < *opt_.start_t_s - 1e-9) continue;
    trimmed_ = true;
    return true;
  }
  return false;
}

bool RecordPreparation::next_gnss(GnssFix& out) {
  while (src_.next_gnss(out))
    if (!opt_.gnss_stage || opt_.gnss_stage(out)) return true;
  return false;
}

}  // namespace dkf::pipeline
