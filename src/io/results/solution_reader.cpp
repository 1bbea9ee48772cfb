#include "io/results/solution_reader.hpp"

#include <fmt/format.h>

#include "common/units.hpp"
#include "io/common/csv_table.hpp"
#include "io/common/validate.hpp"

namespace dkf::io {

using units::kDegToRad;

namespace {

double check_angle_deg(double a_deg, const Location& loc, const char* column, double limit) {
  if (!(std::abs(a_deg) <= limit))
    fail(loc, fmt::format("{} = {} deg is outside [-{}, {}]", column, a_deg, limit, limit));
  return a_deg;
}

}  // namespace

std::vector<NavState> parse_solution_csv(std::string_view text, const std::string& source_name) {
  const CsvTable t = parse_csv_table(text, source_name);
  const std::size_t ct = t.col("time_s"), cla = t.col("lat_deg"), clo = t.col("lon_deg"),
                    ch = t.col("h_m");
  const std::size_t cr = t.col("roll_deg"), cp = t.col("pitch_deg"), cy = t.col("yaw_deg");
  const bool has_v = t.has("vn_mps") && t.has("ve_mps") && t.has("vd_mps");
  std::vector<NavState> out;
  out.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    const Location loc = t.loc(i);
    NavState s;
    s.t_s = r[ct];
    s.lat_rad = check_latitude(r[cla], loc) * kDegToRad;
    s.lon_rad = check_longitude(r[clo], loc) * kDegToRad;
    s.h_m = check_height(r[ch], loc);
    if (has_v) s.v_n = Vector3d(r[t.col("vn_mps")], r[t.col("ve_mps")], r[t.col("vd_mps")]);
    // Euler angles z-y-x of C_bn, as the writer takes them (euler_from_dcm): roll and yaw within
    // +-180 deg, pitch within +-90 deg.
    const Vector3d rpy_deg(check_angle_deg(r[cr], loc, "roll_deg", 180.0),
                           check_angle_deg(r[cp], loc, "pitch_deg", 90.0),
                           check_angle_deg(r[cy], loc, "yaw_deg", 180.0));
    s.q_bn = Quaterniond(dcm_from_euler(rpy_deg * kDegToRad));
    if (!out.empty() && s.t_s <= out.back().t_s)
      fail(loc,
           fmt::format("time_s {} is not after the previous epoch's ({})", s.t_s, out.back().t_s));
    out.push_back(s);
  }
  return out;
}

std::vector<NavState> read_solution_csv(const std::filesystem::path& file) {
  return parse_solution_csv(read_file(file), file.string());
}

}  // namespace dkf::io
