#include "motion/motion_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

#include "common/error.hpp"
#include "common/units.hpp"

namespace dkf::motion {

namespace {

std::string join(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += fmt::format("{}{:.17g}", i ? "," : "", v[i]);
  return s;
}

std::vector<double> split_numbers(const std::string& text, const std::string& source,
                                  const std::string& key) {
  std::vector<double> out;
  std::size_t p = 0;
  while (p <= text.size()) {
    const std::size_t q = std::min(text.find(',', p), text.size());
    double v = 0.0;
    const auto r = std::from_chars(text.data() + p, text.data() + q, v);
    if (r.ec != std::errc() || r.ptr != text.data() + q || !std::isfinite(v))
      throw InputError(
          fmt::format("{}: metadata {}: '{}' is not a list of finite numbers", source, key, text));
    out.push_back(v);
    p = q + 1;
  }
  return out;
}

const std::string& need(const learn::ConvNet<float>& net, const std::string& key,
                        const std::string& source) {
  const auto it = net.metadata.find(key);
  if (it == net.metadata.end())
    throw InputError(
        fmt::format("{}: not a motion model (no metadata {}): train one with "
                    "'dkf motion train'",
                    source, key));
  return it->second;
}

}  // namespace

void MotionModel::store_metadata() {
  auto& m = net.metadata;
  m["dkf.kind"] = "motion";
  m["motion.inputs"] = kInputLayout;
  m["motion.outputs"] = kOutputLayout;
  m["motion.imu_rate_hz"] = fmt::format("{:.17g}", imu_rate_hz);
  m["motion.imu_axes"] = imu_axes;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> C = C_bv;
  m["motion.C_bv"] = join(C.data(), 9);
  m["motion.lever_b_m"] = join(lever_b_m.data(), 3);
  const double h[6] = {head.sigma_lat_min_mps, head.sigma_lat_max_mps, head.sigma_fwd_min_mps,
                       head.sigma_fwd_max_mps, head.speed_mean_mps,    head.speed_std_mps};
  m["motion.head"] = join(h, 6);
  if (nhc_calibration.identity()) {
    m.erase("motion.nhc_calibration");
  } else {
    const double c[4] = {nhc_calibration.log_scale(0), nhc_calibration.exponent(0),
                         nhc_calibration.log_scale(1), nhc_calibration.exponent(1)};
    m["motion.nhc_calibration"] = join(c, 4);
  }
  if (filter_noise.identity())
    m.erase("motion.filter_noise_calibration");
  else
    m["motion.filter_noise_calibration"] = join(filter_noise.log_scale.data(), 4);
}

MotionModel MotionModel::from_network(learn::ConvNet<float> net, const std::string& source) {
  if (need(net, "dkf.kind", source) != "motion")
    throw InputError(
        fmt::format("{}: a '{}' model, not a motion model", source, net.metadata.at("dkf.kind")));
  if (const std::string& in = need(net, "motion.inputs", source); in != kInputLayout)
    throw InputError(fmt::format("{}: trained for the inputs '{}'; this dkf feeds '{}'", source, in,
                                 kInputLayout));
  if (const std::string& out = need(net, "motion.outputs", source); out != kOutputLayout)
    throw InputError(
        fmt::format("{}: its outputs are '{}'; this dkf reads '{}'", source, out, kOutputLayout));
  if (net.spec().input_channels != 6 || net.spec().head_size != kHeadSize)
    throw InputError(
        fmt::format("{}: the network has {} inputs and {} outputs; a motion model has 6 and {}",
                    source, net.spec().input_channels, net.spec().head_size, kHeadSize));
  MotionModel mm;
  if (const auto it = net.metadata.find("motion.imu_axes"); it == net.metadata.end())
    mm.imu_axes = "unknown";
  else if (it->second != kImuAxes)
    throw InputError(fmt::format(
        "{}: metadata motion.imu_axes: trained in '{}' IMU axes; this dkf feeds '{}' (x forward, "
        "y right, z down)",
        source, it->second, kImuAxes));
  const auto rate =
      split_numbers(need(net, "motion.imu_rate_hz", source), source, "motion.imu_rate_hz");
  if (rate.size() != 1 || !(rate[0] > 0.0))
    throw InputError(
        fmt::format("{}: metadata motion.imu_rate_hz must be one positive number", source));
  mm.imu_rate_hz = rate[0];
  const auto C = split_numbers(need(net, "motion.C_bv", source), source, "motion.C_bv");
  if (C.size() != 9)
    throw InputError(fmt::format("{}: metadata motion.C_bv must hold 9 numbers", source));
  mm.C_bv = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(C.data());
  if (!(mm.C_bv * mm.C_bv.transpose()).isIdentity(1e-6))
    throw InputError(fmt::format("{}: metadata motion.C_bv is not a rotation", source));
  if (const auto it = net.metadata.find("motion.lever_b_m"); it != net.metadata.end()) {
    const auto l = split_numbers(it->second, source, "motion.lever_b_m");
    if (l.size() != 3 || std::abs(l[0]) > kMaxLeverM || std::abs(l[1]) > kMaxLeverM ||
        std::abs(l[2]) > kMaxLeverM)
      throw InputError(
          fmt::format("{}: metadata motion.lever_b_m must hold 3 numbers (m) within +-{} m", source,
                      kMaxLeverM));
    mm.lever_b_m = Eigen::Vector3d(l[0], l[1], l[2]);
  }
  const auto h = split_numbers(need(net, "motion.head", source), source, "motion.head");
  if (h.size() != 6 || !(h[0] > 0 && h[1] > h[0] && h[2] > 0 && h[3] > h[2] && h[5] > 0))
    throw InputError(
        fmt::format("{}: metadata motion.head must hold 0 < sigma_lat_min < "
                    "sigma_lat_max, 0 < sigma_fwd_min < sigma_fwd_max, speed mean and "
                    "a positive speed spread",
                    source));
  mm.head = {h[0], h[1], h[2], h[3], h[4], h[5]};
  if (const auto it = net.metadata.find("motion.nhc_calibration"); it != net.metadata.end()) {
    const auto c = split_numbers(it->second, source, "motion.nhc_calibration");
    using SC = SigmaCalibration;
    if (c.size() != 4 || std::abs(c[0]) > SC::kMaxAbsLogScale ||
        std::abs(c[2]) > SC::kMaxAbsLogScale || c[1] < 0.0 || c[1] > SC::kMaxExponent ||
        c[3] < 0.0 || c[3] > SC::kMaxExponent)
      throw InputError(
          fmt::format("{}: metadata motion.nhc_calibration must hold log_scale_lat, exponent_lat, "
                      "log_scale_up, exponent_up with |log_scale| <= {} and 0 <= exponent <= {}",
                      source, SC::kMaxAbsLogScale, SC::kMaxExponent));
    mm.nhc_calibration.log_scale = Eigen::Vector2d(c[0], c[2]);
    mm.nhc_calibration.exponent = Eigen::Vector2d(c[1], c[3]);
  }
  if (const auto it = net.metadata.find("motion.filter_noise_calibration");
      it != net.metadata.end()) {
    const auto c = split_numbers(it->second, source, "motion.filter_noise_calibration");
    constexpr double kMax = FilterNoiseCalibration::kMaxAbsLogScale;
    if (c.size() != 4 || std::abs(c[0]) > kMax || std::abs(c[1]) > kMax || std::abs(c[2]) > kMax ||
        std::abs(c[3]) > kMax)
      throw InputError(fmt::format(
          "{}: metadata motion.filter_noise_calibration must hold the log scales of ARW, VRW, "
          "gyro bias and accelerometer bias, each within +-{}",
          source, kMax));
    mm.filter_noise.log_scale = Eigen::Vector4d(c[0], c[1], c[2], c[3]);
  }
  mm.net = std::move(net);
  return mm;
}

void MotionModel::check_rate(double data_rate_hz, const std::string& model_name,
                             const std::string& data_name) const {
  if (!(std::abs(data_rate_hz - imu_rate_hz) <= 0.1 * imu_rate_hz))
    throw InputError(fmt::format(
        "{}: the motion model was trained on {:.4g} Hz IMU data, but {} is {:.4g} Hz: train one "
        "for this rate",
        model_name, imu_rate_hz, data_name, data_rate_hz));
}

}  // namespace dkf::motion

namespace dkf::motion {

std::optional<Eigen::Vector3d> MotionModel::mean_specific_force_b_mps2() const {
  const auto& mean = net.input_normalizer.mean;
  if (mean.size() != 6) return std::nullopt;
  return Eigen::Vector3d(mean(3), mean(4), mean(5));  // kInputLayout: gyro x, y, z, then acc
}

void MotionModel::check_specific_force(const Eigen::Vector3d& data_f_b_mps2,
                                       const std::string& model_name,
                                       const std::string& data_name) const {
  const auto model_f = mean_specific_force_b_mps2();
  if (!model_f || !(model_f->norm() > 0.0)) return;
  const double n_model = model_f->norm(), n_data = data_f_b_mps2.norm();
  const double cos_angle = model_f->dot(data_f_b_mps2) / (n_model * std::max(n_data, 1e-12));
  const double angle_deg = std::acos(std::clamp(cos_angle, -1.0, 1.0)) * units::kRadToDeg;
  const std::string both = fmt::format(
      "{} was trained on an IMU whose mean specific force is ({:.2f}, {:.2f}, {:.2f}) m/s^2 in its "
      "{} axes; the first {:.0f} s of {} give ({:.2f}, {:.2f}, {:.2f}) m/s^2",
      model_name, (*model_f)(0), (*model_f)(1), (*model_f)(2), imu_axes, kForceCheckSeconds,
      data_name, data_f_b_mps2(0), data_f_b_mps2(1), data_f_b_mps2(2));
  if (!std::isfinite(angle_deg) || angle_deg > kMaxForceAngleDeg)
    throw InputError(fmt::format(
        "{}, turned by {:.0f} deg: the data's axes or the IMU's mounting are not the model's "
        "(check the reader's axes option and align.mounting, or train a model for this sensor "
        "with 'dkf motion train')",
        both, angle_deg));
  const double ratio = n_data / n_model;
  if (!(ratio <= kMaxForceRatio && ratio >= 1.0 / kMaxForceRatio))
    throw InputError(fmt::format(
        "{}, {:.3g} times the magnitude: the accelerometer's units are not the model's m/s^2 "
        "(check the reader's accel_unit option)",
        both, ratio));
}

}  // namespace dkf::motion
