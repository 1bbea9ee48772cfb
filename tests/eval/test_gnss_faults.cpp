// GNSS fault injection: each kind moves the fixes it should by the offset it should, and a bad
// --gnss-fault text is refused with a message that names the part that is wrong.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "geodesy/wgs84.hpp"
#include "pipeline/prepare/gnss_faults.hpp"

using namespace dkf;
using namespace dkf::pipeline;

namespace {

std::vector<GnssFix> track() {
  std::vector<GnssFix> v;
  for (int k = 0; k <= 100; ++k) {
    GnssFix f;
    f.t_s = 0.1 * k;
    f.lat_rad = 0.855 + 1e-7 * k;
    f.lon_rad = 0.148;
    f.h_m = 120.0;
    v.push_back(f);
  }
  return v;
}

/// The offset of b from a in metres, north, east, down.
Eigen::Vector3d ned(const GnssFix& a, const GnssFix& b) {
  const geodesy::Radii R = geodesy::radii(a.lat_rad);
  return {(b.lat_rad - a.lat_rad) * (R.R_M_m + a.h_m),
          (b.lon_rad - a.lon_rad) * (R.R_N_m + a.h_m) * std::cos(a.lat_rad), -(b.h_m - a.h_m)};
}

}  // namespace

TEST(GnssFaults, JumpMovesOneFixStepAWindowRampGrows) {
  const auto clean = track();
  const std::vector<GnssFault> faults = {
      {GnssFault::Kind::kJump, 1.05, 0.0, Eigen::Vector3d(20.0, 0.0, 0.0)},
      {GnssFault::Kind::kStep, 3.0, 2.0, Eigen::Vector3d(0.0, -10.0, 1.0)},
      {GnssFault::Kind::kRamp, 6.0, 3.0, Eigen::Vector3d(6.0, 6.0, 0.0)}};
  const auto out = inject_gnss_faults(clean, faults);
  ASSERT_EQ(out.size(), clean.size());
  for (std::size_t k = 0; k < clean.size(); ++k) {
    const double t = clean[k].t_s;
    Eigen::Vector3d want = Eigen::Vector3d::Zero();
    if (k == 11) want += faults[0].offset_ned_m;  // the first fix at or after 1.05 s
    if (t >= 3.0 - 1e-12 && t < 5.0 - 1e-12) want += faults[1].offset_ned_m;
    if (t >= 6.0 - 1e-12 && t < 9.0 - 1e-12) want += faults[2].offset_ned_m * ((t - 6.0) / 3.0);
    EXPECT_LT((ned(clean[k], out[k]) - want).norm(), 1e-6) << "fix " << k << " at " << t << " s";
  }
  GnssFaultInjector inj(faults);
  for (const auto& f : clean) inj.apply(f);
  EXPECT_EQ(inj.fixes_moved(), 1u + 20u + 29u);  // the ramp's first fix is moved by zero
}

TEST(GnssFaults, ParsesTheOptionAndNamesWhatIsWrong) {
  const GnssFault f = parse_gnss_fault("step,100,10,10,0,-2", "--gnss-fault");
  EXPECT_EQ(f.kind, GnssFault::Kind::kStep);
  EXPECT_EQ(f.start_s, 100.0);
  EXPECT_EQ(f.duration_s, 10.0);
  EXPECT_EQ(f.offset_ned_m, Eigen::Vector3d(10.0, 0.0, -2.0));
  const auto message = [](const std::string& text) {
    try {
      parse_gnss_fault(text, "--gnss-fault");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("spike,1,0,1,0,0").find("unknown kind 'spike'"), std::string::npos);
  EXPECT_NE(message("jump,1,0,1,0").find("5 fields"), std::string::npos);
  EXPECT_NE(message("jump,1,0,x,0,0").find("north_m 'x'"), std::string::npos);
  EXPECT_NE(message("ramp,1,0,1,0,0").find("positive duration_s"), std::string::npos);
  EXPECT_NE(message("jump,-1,0,1,0,0").find("start_s is negative"), std::string::npos);
  EXPECT_NE(message("jump,1,0,nan,0,0").find("north_m"), std::string::npos);
  EXPECT_NE(message("jump,1,0,1,0,0").find("accepted"), std::string::npos);
}
