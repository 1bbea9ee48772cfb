#include "arrays.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/error.hpp"
#include "common/units.hpp"

namespace dkf::python {

std::string shape_text(const InputArray& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

Eigen::Vector3d vec3(const InputArray& a, const char* where, const char* arg) {
  if (a.ndim() != 1 || a.shape(0) != 3)
    throw InputError(
        fmt::format("{}: {}: expected 3 values, got shape {}", where, arg, shape_text(a)));
  const double* d = a.data();
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(d[k]))
      throw InputError(fmt::format("{}: {}[{}]: not finite ({})", where, arg, k, d[k]));
  return {d[0], d[1], d[2]};
}

void check_finite(double v, const char* where, const char* arg) {
  if (!std::isfinite(v)) throw InputError(fmt::format("{}: {}: not finite ({})", where, arg, v));
}

std::vector<ImuSample> imu_records_of(const InputArray& imu, ImuSample::Kind kind,
                                      const std::string& where, const std::string& layout) {
  if (imu.ndim() != 2 || imu.shape(1) != 7)
    throw InputError(fmt::format("{}: imu: expected an N x 7 array ({}), got shape {}", where,
                                 layout, shape_text(imu)));
  const auto n = static_cast<std::size_t>(imu.shape(0));
  std::vector<ImuSample> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = imu.data() + i * 7;
    for (std::size_t j = 0; j < 7; ++j)
      if (!std::isfinite(r[j]))
        throw InputError(
            fmt::format("{}: imu: row {}, column {}: not finite ({})", where, i, j, r[j]));
    ImuSample& s = out[i];
    s.t_s = r[0];
    s.kind = kind;
    s.gyro_b = Eigen::Vector3d(r[1], r[2], r[3]);
    s.accel_b = Eigen::Vector3d(r[4], r[5], r[6]);
  }
  return out;
}

GnssFix fix_of_row(const double* r, std::size_t cols, std::size_t row, const std::string& where) {
  GnssFix f;
  f.t_s = r[0];
  f.lat_rad = r[1] * units::kDegToRad;
  f.lon_rad = r[2] * units::kDegToRad;
  f.h_m = r[3];
  if (cols >= 7) {
    f.sigma_ned_m = Eigen::Vector3d(r[4], r[5], r[6]);
    if (!(f.sigma_ned_m.minCoeff() > 0.0))
      throw InputError(fmt::format(
          "{}: gnss: row {}: position sigmas (columns 4-6) must be positive", where, row));
  }
  if (cols == 13) {
    f.v_n = Eigen::Vector3d(r[7], r[8], r[9]);
    f.sigma_v_mps = Eigen::Vector3d(r[10], r[11], r[12]);
    if (f.sigma_v_mps.minCoeff() < 0.0)
      throw InputError(fmt::format(
          "{}: gnss: row {}: velocity sigmas (columns 10-12) must not be negative (0: no velocity)",
          where, row));
  }
  return f;
}

}  // namespace dkf::python
