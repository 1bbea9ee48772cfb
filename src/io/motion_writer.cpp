#include "io/motion_writer.hpp"

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace dkf::io {

std::string motion_csv(const eval::JobResult& r) {
  std::string out =
      "t_s,stationary,p_stationary,sigma_lat_mps,sigma_up_mps,speed_mps,sigma_speed_mps,"
      "ins_speed_mps,ref_speed_mps\n";
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    const filter::EpochRecord& rec = r.records[i];
    if (!rec.motion.applied) continue;
    const filter::MotionDiag& m = rec.motion;
    const double ins_speed = (rec.nav.C_bn().transpose() * rec.nav.v_n).x();
    // The reference's forward speed is the INS's minus the velocity error along the body x axis.
    double ref_speed = std::numeric_limits<double>::quiet_NaN();
    if (i < r.errors.size() && r.errors[i].valid && r.errors[i].vel_ned_mps.allFinite())
      ref_speed = (rec.nav.C_bn().transpose() * (rec.nav.v_n - r.errors[i].vel_ned_mps)).x();
    fmt::format_to(std::back_inserter(out), "{:.3f},{},{:.4g},{:.4g},{:.4g},{:.4f},{:.4g},{:.4f},{:.4f}\n",
                   rec.t_s, m.stationary ? 1 : 0, m.p_stationary, m.sigma_lat_mps, m.sigma_up_mps,
                   m.forward_speed_mps, m.sigma_forward_mps, ins_speed, ref_speed);
  }
  return out;
}

void write_motion_csv(const std::filesystem::path& dir, const eval::JobResult& r) {
  write_file_atomic(dir / "motion.csv", motion_csv(r));
}

}  // namespace dkf::io
