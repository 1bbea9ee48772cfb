#include "eval/filter_check.hpp"

#include <cmath>
#include <stdexcept>

#include "geodesy/wgs84.hpp"
#include "ins/increments.hpp"

namespace dkf::eval {

using Eigen::Vector3d;
namespace fi = dkf::filter;

fi::ImuErrorModel matching_filter_model(const sim::ImuErrorSpec& spec) {
  fi::ImuErrorModel m;
  m.arw_rad_per_sqrt_s = spec.gyro.white_density;
  m.vrw_mps_per_sqrt_s = spec.accel.white_density;
  m.gyro_bias_sigma_radps = spec.gyro.gm_sigma;
  m.acc_bias_sigma_mps2 = spec.accel.gm_sigma;
  m.gyro_bias_tau_s = spec.gyro.gm_tau_s;
  m.acc_bias_tau_s = spec.accel.gm_tau_s;
  return m;
}

NavError nav_error(const NavState& est, const NavState& truth) {
  NavError e;
  e.dp_m = geodesy::ned_offset_linear(truth.lat_rad, truth.lon_rad, truth.h_m, est.lat_rad,
                                      est.lon_rad, est.h_m);
  e.dv_mps = est.v_n - truth.v_n;
  // C_hat C' = I - [dtheta x] to first order, i.e. the rotation C_hat C' has rotation vector
  // -dtheta.
  e.dtheta_rad = -rotvec_from_quat(est.q_bn * truth.q_bn.conjugate());
  return e;
}

NavState perturbed_initial_state(const NavState& truth, const fi::InitialSigmas& s, sim::Rng& rng) {
  NavState x = truth;
  const Vector3d dp = s.pos_m.cwiseProduct(rng.normal3());
  const Vector3d dv = s.vel_mps.cwiseProduct(rng.normal3());
  const Vector3d dth = s.att_rad.cwiseProduct(rng.normal3());
  const geodesy::Radii R = geodesy::radii(truth.lat_rad);
  x.lat_rad += dp.x() / (R.R_M_m + truth.h_m);
  x.lon_rad += dp.y() / ((R.R_N_m + truth.h_m) * std::cos(truth.lat_rad));
  x.h_m -= dp.z();
  x.v_n += dv;
  x.q_bn = (quat_from_rotvec(-dth) * truth.q_bn).normalized();
  return x;
}

namespace {

/// The EKF pass shared by both checks: calls visit(k, ekf) after the IMU epoch k of the reference.
template <class Visit>
void run_ekf(const Dataset& data, const NavState& initial, const fi::EkfOptions& opt,
             const std::vector<sim::Outage>& withheld, Visit&& visit,
             std::vector<double>* nis = nullptr) {
  if (data.reference.empty())
    throw std::invalid_argument("filter check: the data set has no reference");
  fi::Ekf ekf(initial, opt);
  ins::IncrementBuilder builder;
  std::size_t g = 0, k = 0;
  const auto& ref = data.reference;
  auto gnss_at = [&](double t) {
    while (g < data.gnss.size() && data.gnss[g].t_s < t - 1e-6) ++g;
    if (g < data.gnss.size() && std::abs(data.gnss[g].t_s - t) <= 1e-6 && !in_outage(withheld, t)) {
      const fi::UpdateResult r = ekf.update_position(data.gnss[g]);
      if (nis) nis->push_back(r.nis);
      ekf.feedback();
    }
  };
  for (const ImuSample& s : data.imu) {
    if (auto inc = builder.push(s)) ekf.predict(*inc);
    while (k < ref.size() && ref[k].t_s < s.t_s - 1e-9) ++k;
    if (k >= ref.size() || std::abs(ref[k].t_s - s.t_s) > 1e-9) continue;
    gnss_at(s.t_s);
    visit(k, ekf);
  }
}

}  // namespace

FilterScore run_filter_check(const Dataset& data, const NavState& initial,
                             const FilterCheckOptions& o) {
  FilterScore out;
  const int every = std::max<long>(
      1, std::lround(o.score_every_s / (data.reference.size() > 1
                                            ? data.reference[1].t_s - data.reference[0].t_s
                                            : 1.0)));
  run_ekf(
      data, initial, o.ekf, o.withheld,
      [&](std::size_t k, const fi::Ekf& ekf) {
        if (k % static_cast<std::size_t>(every) != 0) return;
        const NavError e = nav_error(ekf.nav(), data.reference[k]);
        const fi::Mat15& P = ekf.covariance();
        auto nees = [&](const Vector3d& x, int i) {
          return x.dot(P.block<3, 3>(i, i).ldlt().solve(x));
        };
        out.t_s.push_back(data.reference[k].t_s);
        out.error.push_back(e);
        out.nees.emplace_back(nees(e.dp_m, fi::kPos), nees(e.dv_mps, fi::kVel),
                              nees(e.dtheta_rad, fi::kAtt));
      },
      &out.nis_gnss);
  return out;
}

std::vector<OutageCheck> run_outage_check(const Dataset& data, const NavState& initial,
                                          const fi::EkfOptions& ekf_opt,
                                          const std::vector<sim::Outage>& outages) {
  std::vector<OutageCheck> out;
  for (const sim::Outage& o : outages)
    out.push_back({o.start_s, o.duration_s, Vector3d::Zero(), Eigen::Matrix3d::Zero()});
  run_ekf(data, initial, ekf_opt, outages, [&](std::size_t k, const fi::Ekf& ekf) {
    const double t = data.reference[k].t_s;
    for (OutageCheck& r : out) {
      // The last epoch without a fix: the one just before the first fix after the outage.
      const double end = r.start_s + r.duration_s;
      if (t >= r.start_s && t < end) {
        r.dp_end_m = nav_error(ekf.nav(), data.reference[k]).dp_m;
        r.P_pos_m2 = ekf.covariance().block<3, 3>(fi::kPos, fi::kPos);
      }
    }
  });
  return out;
}

Band averaged_nees_band(int dof, int n_runs, double confidence) {
  const double k = static_cast<double>(dof) * n_runs;
  // Standard normal quantile of (1 + c) / 2, by bisection on erfc.
  const double p = 0.5 * (1.0 + confidence);
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  auto wh = [&](double zz) {
    const double a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + zz * std::sqrt(a), 3);
  };
  return {wh(-z) / n_runs, wh(z) / n_runs};
}

}  // namespace dkf::eval
