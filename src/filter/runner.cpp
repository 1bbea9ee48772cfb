#include "filter/runner.hpp"

#include "common/error.hpp"

namespace dkf::filter {

FilterRunner::FilterRunner(std::shared_ptr<const std::vector<ImuSample>> imu,
                           std::shared_ptr<const std::vector<GnssFix>> gnss,
                           const NavState& initial, const RunOptions& options)
    : imu_(std::move(imu)), gnss_(std::move(gnss)), filter_(initial, options) {
  if (imu_->size() < 2) throw InputError("the data set has fewer than two IMU records");
}

const EpochRecord& FilterRunner::step() {
  const ImuSample& s = (*imu_)[k_++];
  const auto& gnss = *gnss_;
  while (j_ < gnss.size() && gnss[j_].t_s <= s.t_s + 1e-9) filter_.feed(gnss[j_++]);
  return filter_.feed(s);
}

}  // namespace dkf::filter
