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
  // Its own stream, so that the white noise of a run is the same with and without it.
  Rng rng_gm(seed, Stream::kGnssCorrelated);
  const bool gm = (spec.gm_sigma_ned_m.array() > 0.0).any();
  Eigen::Vector3d gm_n_m = Eigen::Vector3d::Zero();
  double gm_t_s = 0.0;
  if (gm) gm_n_m = spec.gm_sigma_ned_m.cwiseProduct(rng_gm.normal3());
  bool first = true;
  for (const NavState& s : truth) {
    const double k = s.t_s * spec.rate_hz;
    if (std::abs(k - std::round(k)) > 1e-6 * spec.rate_hz) continue;
    // Draw the noise for every epoch, outage or not, so an outage does not shift the noise of later
    // fixes.
    Eigen::Vector3d noise_n = spec.sigma_ned_m.cwiseProduct(rng.normal3());
    if (gm) {
      // Exact discrete form of dg/dt = -g / tau + w: g <- phi g + sigma sqrt(1 - phi^2) n.
      const double dt_s = first ? 0.0 : s.t_s - gm_t_s;
      const Eigen::Vector3d n = rng_gm.normal3();
      for (int i = 0; i < 3; ++i) {
        const double phi = std::exp(-dt_s / spec.gm_tau_s(i));
        gm_n_m(i) = phi * gm_n_m(i) + spec.gm_sigma_ned_m(i) * std::sqrt(1.0 - phi * phi) * n(i);
      }
      gm_t_s = s.t_s;
      noise_n += gm_n_m;
    }
    first = false;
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
