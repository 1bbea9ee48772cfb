#include "io/stream_records.hpp"

#include <fmt/format.h>

#include "common/units.hpp"

namespace dkf::io {

std::optional<StreamRecord> parse_stream_line(std::string_view line, const Location& loc) {
  line = trim(line);
  if (line.empty() || line.front() == '#') return std::nullopt;
  const std::vector<std::string_view> f = split_fields(line, ',');
  std::vector<double> v;
  v.reserve(f.size());
  for (std::size_t i = 1; i < f.size(); ++i)
    v.push_back(parse_double(f[i], loc, fmt::format("field {}", i + 1)));
  StreamRecord r;
  auto need = [&](std::size_t n, const char* layout) {
    if (v.size() != n)
      fail(loc,
           fmt::format("a {} record has {} numbers ({}), this one {}", f[0], n, layout, v.size()));
  };
  using units::kDegToRad;
  if (f[0] == "imu") {
    need(7, "t_s, 3 rates rad/s, 3 specific forces m/s^2");
    r.kind = StreamRecord::Kind::kImu;
    r.imu.t_s = v[0];
    r.imu.kind = ImuSample::Kind::kRate;
    r.imu.gyro_b = Eigen::Vector3d(v[1], v[2], v[3]);
    r.imu.accel_b = Eigen::Vector3d(v[4], v[5], v[6]);
  } else if (f[0] == "gnss") {
    if (v.size() != 7 && v.size() != 13)
      fail(loc, fmt::format("a gnss record has 7 numbers (t_s, lat_deg, lon_deg, h_m, 3 sigmas "
                            "m) or 13 (with NED velocity and its sigmas), this one {}",
                            v.size()));
    r.kind = StreamRecord::Kind::kGnss;
    r.gnss.t_s = v[0];
    r.gnss.lat_rad = v[1] * kDegToRad;
    r.gnss.lon_rad = v[2] * kDegToRad;
    r.gnss.h_m = v[3];
    r.gnss.sigma_ned_m = Eigen::Vector3d(v[4], v[5], v[6]);
    if (!(r.gnss.sigma_ned_m.minCoeff() > 0.0)) fail(loc, "GNSS sigmas must be positive");
    if (v.size() == 13) {
      r.gnss.v_n = Eigen::Vector3d(v[7], v[8], v[9]);
      r.gnss.sigma_v_mps = Eigen::Vector3d(v[10], v[11], v[12]);
      if (!(r.gnss.sigma_v_mps.minCoeff() > 0.0))
        fail(loc, "GNSS velocity sigmas must be positive");
    }
    if (std::abs(v[1]) > 90.0) fail(loc, "latitude outside +-90 deg");
  } else if (f[0] == "init") {
    need(10, "t_s, lat_deg, lon_deg, h_m, vn, ve, vd m/s, roll, pitch, yaw deg");
    r.kind = StreamRecord::Kind::kInit;
    NavState& s = r.init;
    s.t_s = v[0];
    s.lat_rad = v[1] * kDegToRad;
    s.lon_rad = v[2] * kDegToRad;
    s.h_m = v[3];
    s.v_n = Eigen::Vector3d(v[4], v[5], v[6]);
    s.q_bn = Quaterniond(dcm_from_euler(Eigen::Vector3d(v[7], v[8], v[9]) * kDegToRad));
    if (std::abs(v[1]) > 90.0) fail(loc, "latitude outside +-90 deg");
  } else {
    fail(loc, fmt::format("'{}' is not a record kind (init, imu, gnss)", f[0]));
  }
  return r;
}

}  // namespace dkf::io
