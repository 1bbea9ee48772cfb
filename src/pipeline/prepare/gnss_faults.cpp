#include "pipeline/prepare/gnss_faults.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <memory>

#include "common/error.hpp"
#include "geodesy/wgs84.hpp"

namespace dkf::pipeline {

const char* fault_kind_name(GnssFault::Kind k) {
  switch (k) {
    case GnssFault::Kind::kJump:
      return "jump";
    case GnssFault::Kind::kStep:
      return "step";
    case GnssFault::Kind::kRamp:
      return "ramp";
  }
  return "?";
}

GnssFaultInjector::GnssFaultInjector(std::vector<GnssFault> faults)
    : faults_(std::move(faults)), jump_done_(faults_.size(), false) {}

GnssFix GnssFaultInjector::apply(const GnssFix& fix) {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const GnssFault& f = faults_[i];
    if (fix.t_s < f.start_s) continue;
    switch (f.kind) {
      case GnssFault::Kind::kJump:
        if (!jump_done_[i]) {
          d += f.offset_ned_m;
          jump_done_[i] = true;
        }
        break;
      case GnssFault::Kind::kStep:
        if (fix.t_s < f.start_s + f.duration_s) d += f.offset_ned_m;
        break;
      case GnssFault::Kind::kRamp:
        if (fix.t_s < f.start_s + f.duration_s)
          d += f.offset_ned_m * ((fix.t_s - f.start_s) / f.duration_s);
        break;
    }
  }
  if (d.isZero(0.0)) return fix;
  ++moved_;
  // Small offsets to geodetic coordinates with the local radii (Groves 2013, Eq. 2.119).
  const geodesy::Radii R = geodesy::radii(fix.lat_rad);
  GnssFix out = fix;
  out.lat_rad += d.x() / (R.R_M_m + fix.h_m);
  out.lon_rad += d.y() / ((R.R_N_m + fix.h_m) * std::cos(fix.lat_rad));
  out.h_m -= d.z();
  return out;
}

std::vector<GnssFix> inject_gnss_faults(const std::vector<GnssFix>& fixes,
                                        const std::vector<GnssFault>& faults) {
  GnssFaultInjector inj(faults);
  std::vector<GnssFix> out;
  out.reserve(fixes.size());
  for (const GnssFix& f : fixes) out.push_back(inj.apply(f));
  return out;
}

GnssFault parse_gnss_fault(const std::string& text, const std::string& what) {
  std::vector<std::string> parts;
  std::size_t p = 0;
  while (true) {
    const std::size_t q = text.find(',', p);
    parts.push_back(text.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  const auto fail = [&](const std::string& why) {
    throw InputError(fmt::format(
        "{}: '{}': {} (expected kind,start_s,duration_s,north_m,east_m,down_m with kind jump, step "
        "or ramp)",
        what, text, why));
  };
  if (parts.size() != 6) fail(fmt::format("{} fields", parts.size()));
  GnssFault f;
  if (parts[0] == "jump")
    f.kind = GnssFault::Kind::kJump;
  else if (parts[0] == "step")
    f.kind = GnssFault::Kind::kStep;
  else if (parts[0] == "ramp")
    f.kind = GnssFault::Kind::kRamp;
  else
    fail(fmt::format("unknown kind '{}'", parts[0]));
  double v[5];
  static const char* const kName[] = {"start_s", "duration_s", "north_m", "east_m", "down_m"};
  for (int i = 0; i < 5; ++i) {
    const std::string& s = parts[i + 1];
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v[i]);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v[i]))
      fail(fmt::format("{} '{}' is not a number", kName[i], s));
  }
  if (v[0] < 0.0) fail("start_s is negative");
  if (v[1] < 0.0) fail("duration_s is negative");
  if (f.kind != GnssFault::Kind::kJump && !(v[1] > 0.0))
    fail(fmt::format("a {} needs a positive duration_s", parts[0]));
  f.start_s = v[0];
  f.duration_s = v[1];
  f.offset_ned_m = Eigen::Vector3d(v[2], v[3], v[4]);
  return f;
}

std::string describe_gnss_faults(const std::vector<GnssFault>& faults) {
  if (faults.empty()) return {};
  std::string s = "GNSS faults injected:";
  for (const GnssFault& f : faults)
    s += fmt::format(
        " {} at {:.1f} s{} by [{:.2f}, {:.2f}, {:.2f}] m NED;", fault_kind_name(f.kind), f.start_s,
        f.kind == GnssFault::Kind::kJump ? "" : fmt::format(" for {:.1f} s", f.duration_s),
        f.offset_ned_m.x(), f.offset_ned_m.y(), f.offset_ned_m.z());
  s.pop_back();
  return s;
}

GnssFixStage gnss_fault_stage(const std::vector<GnssFault>& faults) {
  if (faults.empty()) return {};
  auto inj = std::make_shared<GnssFaultInjector>(faults);
  return [inj](GnssFix& f) {
    f = inj->apply(f);
    return true;
  };
}

}  // namespace dkf::pipeline
