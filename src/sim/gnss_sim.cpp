#include "sim/gnss_sim.hpp"

#include <cmath>
#include <stdexcept>

#include "geodesy/wgs84.hpp"
#include "sim/rng.hpp"

namespace dkf::sim {

bool in_outage(const std::vector<Outage>& outages, double t_s) {
  for (const Outage& o : outages)
    if (t_s >= o.start_s && t_s < o.start_s + o.duration_s) return true;
  return false;
}

std::vector<GnssFix> simulate_gnss(const std::vector<NavState>& truth, const GnssSpec& spec,
                                   std::uint64_t seed) {
  std::vector<GnssFix> fixes;
  if (!spec.enabled) return fixes;
  if (!(spec.rate_hz > 0.0)) throw std::invalid_argument("simulate_gnss: rate must be positive");
  Rng rng(seed, Stream::kGnss);
  for (const NavState& s : truth) {
    const double k = s.t_s * spec.rate_hz;
    if (std::abs(k - std::round(k)) > 1e-6 * spec.rate_hz) continue;
    // Draw the noise for every epoch, outage or not, so an outage does not shift the noise of later
    // fixes.
    const Eigen::Vector3d noise_n = spec.sigma_ned_m.cwiseProduct(rng.normal3());
    if (in_outage(spec.outages, s.t_s)) continue;
    const geodesy::Radii R = geodesy::radii(s.lat_rad);
    const Eigen::Vector3d off_n = s.C_bn() * spec.lever_arm_b_m + noise_n;
    GnssFix f;
    f.t_s = s.t_s;
    f.lat_rad = s.lat_rad + off_n.x() / (R.R_M_m + s.h_m);
    f.lon_rad = s.lon_rad + off_n.y() / ((R.R_N_m + s.h_m) * std::cos(s.lat_rad));
    f.h_m = s.h_m - off_n.z();
    f.sigma_ned_m = spec.sigma_ned_m;
    fixes.push_back(f);
  }
  return fixes;
}

}  // namespace dkf::sim
