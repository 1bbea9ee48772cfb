#include "ins/increments.hpp"

namespace dkf::ins {

std::optional<ImuIncrement> IncrementBuilder::push(const ImuSample& s) {
  std::optional<ImuIncrement> out;
  if (prev_) {
    ImuIncrement inc;
    inc.t_s = s.t_s;
    inc.dt_s = s.t_s - prev_->t_s;
    if (s.kind == ImuSample::Kind::kRate) {
      inc.dtheta_b = 0.5 * (prev_->gyro_b + s.gyro_b) * inc.dt_s;
      inc.dv_b = 0.5 * (prev_->accel_b + s.accel_b) * inc.dt_s;
    } else {
      inc.dtheta_b = s.gyro_b;
      inc.dv_b = s.accel_b;
    }
    out = inc;
  }
  prev_ = s;
  return out;
}

}  // namespace dkf::ins
