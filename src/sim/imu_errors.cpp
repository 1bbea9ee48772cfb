#include "sim/imu_errors.hpp"

#include <cmath>
#include <stdexcept>

#include "common/units.hpp"
#include "sim/rng.hpp"

namespace dkf::sim {

namespace u = dkf::units;

namespace {
constexpr double kMg = 1e-3 * u::kStandardGravity;  // milli-g in m/s^2
// m/s/h/sqrt(h) -> m/s^2/sqrt(s): (m/s / 3600 s) / sqrt(3600 s)
constexpr double kMpsPerHPerSqrtH = 1.0 / (3600.0 * 60.0);
// deg/h/sqrt(h) -> rad/s/sqrt(s)
constexpr double kDegPerHPerSqrtH = u::kDegToRad / (3600.0 * 60.0);
}  // namespace

TriadErrors gyro_from_datasheet(const GyroDatasheet& d) {
  TriadErrors e;
  e.bias_sigma = u::deg_per_h(d.bias_deg_h);
  e.scale_factor_sigma = d.scale_factor_ppm * 1e-6;
  e.misalignment_sigma_rad = d.misalignment_mrad * 1e-3;
  e.white_density = u::deg_per_sqrt_h(d.arw_deg_sqrt_h);
  e.gm_sigma = u::deg_per_h(d.gm_sigma_deg_h);
  e.gm_tau_s = d.gm_tau_s;
  e.rate_random_walk_density = d.rrw_deg_h_sqrt_h * kDegPerHPerSqrtH;
  e.bias_instability = u::deg_per_h(d.bias_instability_deg_h);
  e.bi_tau_min_s = d.bi_tau_min_s;
  e.bi_tau_max_s = d.bi_tau_max_s;
  return e;
}

TriadErrors accel_from_datasheet(const AccelDatasheet& d) {
  TriadErrors e;
  e.bias_sigma = d.bias_mg * kMg;
  e.scale_factor_sigma = d.scale_factor_ppm * 1e-6;
  e.misalignment_sigma_rad = d.misalignment_mrad * 1e-3;
  e.white_density = u::mps_per_sqrt_h(d.vrw_mps_sqrt_h);
  e.gm_sigma = d.gm_sigma_mg * kMg;
  e.gm_tau_s = d.gm_tau_s;
  e.rate_random_walk_density = d.rw_mps_h_sqrt_h * kMpsPerHPerSqrtH;
  e.bias_instability = d.bias_instability_mg * kMg;
  e.bi_tau_min_s = d.bi_tau_min_s;
  e.bi_tau_max_s = d.bi_tau_max_s;
  return e;
}

GyroDatasheet gyro_to_datasheet(const TriadErrors& e) {
  GyroDatasheet d;
  d.bias_deg_h = e.bias_sigma / u::deg_per_h(1.0);
  d.scale_factor_ppm = e.scale_factor_sigma * 1e6;
  d.misalignment_mrad = e.misalignment_sigma_rad * 1e3;
  d.arw_deg_sqrt_h = e.white_density / u::deg_per_sqrt_h(1.0);
  d.gm_sigma_deg_h = e.gm_sigma / u::deg_per_h(1.0);
  d.gm_tau_s = e.gm_tau_s;
  d.rrw_deg_h_sqrt_h = e.rate_random_walk_density / kDegPerHPerSqrtH;
  d.bias_instability_deg_h = e.bias_instability / u::deg_per_h(1.0);
  d.bi_tau_min_s = e.bi_tau_min_s;
  d.bi_tau_max_s = e.bi_tau_max_s;
  return d;
}

AccelDatasheet accel_to_datasheet(const TriadErrors& e) {
  AccelDatasheet d;
  d.bias_mg = e.bias_sigma / kMg;
  d.scale_factor_ppm = e.scale_factor_sigma * 1e6;
  d.misalignment_mrad = e.misalignment_sigma_rad * 1e3;
  d.vrw_mps_sqrt_h = e.white_density / u::mps_per_sqrt_h(1.0);
  d.gm_sigma_mg = e.gm_sigma / kMg;
  d.gm_tau_s = e.gm_tau_s;
  d.rw_mps_h_sqrt_h = e.rate_random_walk_density / kMpsPerHPerSqrtH;
  d.bias_instability_mg = e.bias_instability / kMg;
  d.bi_tau_min_s = e.bi_tau_min_s;
  d.bi_tau_max_s = e.bi_tau_max_s;
  return d;
}

const std::vector<std::string>& imu_grade_names() {
  static const std::vector<std::string> names{"consumer_mems", "industrial_mems", "tactical"};
  return names;
}

bool imu_grade_preset(const std::string& name, ImuErrorSpec& out) {
  // Representative values, not one product's; docs/simulator.md lists them with the data sheets
  // they are in the range of. Order: bias, SF ppm, misalignment mrad, white, GM sigma, GM tau, RRW,
  // BI, BI band.
  GyroDatasheet g;
  AccelDatasheet a;
  if (name == "consumer_mems") {
    g = {360.0, 5000.0, 5.0, 0.6, 30.0, 300.0, 10.0, 20.0, 1.0, 1000.0};
    a = {30.0, 5000.0, 5.0, 0.15, 2.0, 300.0, 0.0, 0.2, 1.0, 1000.0};
  } else if (name == "industrial_mems") {
    g = {50.0, 500.0, 0.5, 0.3, 10.0, 500.0, 1.0, 5.0, 1.0, 1000.0};
    a = {3.0, 1000.0, 0.5, 0.05, 0.5, 500.0, 0.0, 0.07, 1.0, 1000.0};
  } else if (name == "tactical") {
    g = {1.0, 150.0, 0.1, 0.125, 1.0, 3600.0, 0.1, 0.25, 1.0, 1000.0};
    a = {1.0, 300.0, 0.1, 0.03, 0.1, 3600.0, 0.0, 0.05, 1.0, 1000.0};
  } else {
    return false;
  }
  out.gyro = gyro_from_datasheet(g);
  out.accel = accel_from_datasheet(a);
  return true;
}

double gauss_markov_allan_variance(double sigma, double T_s, double tau_s) {
  const double x = tau_s / T_s;
  if (x < 1e-4) return sigma * sigma * x / 3.0;  // series limit, avoids cancellation
  return sigma * sigma / (x * x) * (2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x));
}

FlickerBank make_flicker_bank(double bias_instability, double tau_min_s, double tau_max_s) {
  FlickerBank bank;
  if (bias_instability <= 0.0) return bank;
  if (!(tau_min_s > 0.0) || !(tau_max_s > tau_min_s))
    throw std::invalid_argument("bias instability band: need 0 < tau_min < tau_max");
  // Members at four per decade, from a tenth of the band's lower end to twice its upper end: a
  // first-order Gauss-Markov process's Allan deviation peaks near tau = 1.9 T and falls off on both
  // sides, so the bank must reach beyond the band for the sum to be flat inside it (ripple within
  // about 3 % over the band).
  const double T_lo = 0.1 * tau_min_s, T_hi = 2.0 * tau_max_s;
  const int n = std::max(2, static_cast<int>(std::ceil(4.0 * std::log10(T_hi / T_lo))) + 1);
  const double step = std::log(T_hi / T_lo) / (n - 1);
  for (int i = 0; i < n; ++i) bank.tau_s.push_back(T_lo * std::exp(step * i));
  // Scale so that the geometric mean of the Allan deviation over the band is 0.664 B (IEEE 952
  // Table C.2).
  double log_sum = 0.0;
  const int m = 16;
  for (int j = 0; j < m; ++j) {
    const double tau = tau_min_s * std::pow(tau_max_s / tau_min_s, (j + 0.5) / m);
    double avar_unit = 0.0;
    for (double T : bank.tau_s) avar_unit += gauss_markov_allan_variance(1.0, T, tau);
    log_sum += 0.5 * std::log(avar_unit);
  }
  const double target = std::sqrt(2.0 * std::log(2.0) / M_PI) * bias_instability;
  bank.sigma_each = target / std::exp(log_sum / m);
  return bank;
}

namespace {

/// Exact discrete first-order Gauss-Markov process on three axes, started from its stationary
/// distribution.
class GaussMarkov3 {
 public:
  GaussMarkov3(double sigma, double tau_s, double dt_s, Rng& rng)
      : phi_(std::exp(-dt_s / tau_s)),
        q_(sigma * std::sqrt(1.0 - phi_ * phi_)),
        x_(sigma * rng.normal3()) {}
  const Vector3d& value() const { return x_; }
  void step(Rng& rng) { x_ = phi_ * x_ + q_ * rng.normal3(); }

 private:
  double phi_, q_;
  Vector3d x_;
};

/// Everything that evolves for one triad.
class TriadProcess {
 public:
  TriadProcess(const TriadErrors& e, double dt_s, std::uint64_t seed, Stream white, Stream gm,
               Stream rrw, Stream flicker, Rng& turn_on)
      : e_(e),
        dt_(dt_s),
        white_rng_(seed, white),
        gm_rng_(seed, gm),
        rrw_rng_(seed, rrw),
        bi_rng_(seed, flicker) {
    // Turn-on quantities in a fixed order from one stream: bias, then M row by row.
    b_const_ = e.bias_sigma * turn_on.normal3();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        M_(i, j) = (i == j ? e.scale_factor_sigma : e.misalignment_sigma_rad) * turn_on.normal();
    if (e.gm_sigma > 0.0) gm_.emplace_back(e.gm_sigma, e.gm_tau_s, dt_s, gm_rng_);
    const FlickerBank bank = make_flicker_bank(e.bias_instability, e.bi_tau_min_s, e.bi_tau_max_s);
    for (double T : bank.tau_s) bi_.emplace_back(bank.sigma_each, T, dt_s, bi_rng_);
  }

  const Eigen::Matrix3d& M() const { return M_; }

  /// Bias of the current step (constant + all slowly varying processes).
  Vector3d bias() const {
    Vector3d b = b_const_ + b_rrw_;
    for (const auto& p : gm_) b += p.value();
    for (const auto& p : bi_) b += p.value();
    return b;
  }
  /// One white-noise draw, already scaled: for an increment (integral over dt) or for a sampled
  /// rate.
  Vector3d white(bool increment) {
    if (e_.white_density <= 0.0) return Vector3d::Zero();
    const double s =
        increment ? e_.white_density * std::sqrt(dt_) : e_.white_density / std::sqrt(dt_);
    return s * white_rng_.normal3();
  }
  void step() {
    for (auto& p : gm_) p.step(gm_rng_);
    for (auto& p : bi_) p.step(bi_rng_);
    if (e_.rate_random_walk_density > 0.0)
      b_rrw_ += e_.rate_random_walk_density * std::sqrt(dt_) * rrw_rng_.normal3();
  }

 private:
  TriadErrors e_;
  double dt_;
  Rng white_rng_, gm_rng_, rrw_rng_, bi_rng_;
  Vector3d b_const_ = Vector3d::Zero();
  Vector3d b_rrw_ = Vector3d::Zero();
  Eigen::Matrix3d M_ = Eigen::Matrix3d::Zero();
  std::vector<GaussMarkov3> gm_;
  std::vector<GaussMarkov3> bi_;
};

}  // namespace

CorruptedImu apply_imu_errors(const std::vector<ImuSample>& truth, double dt_s,
                              const ImuErrorSpec& spec, std::uint64_t seed,
                              const ExtraBias& extra) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("apply_imu_errors: dt must be positive");
  const std::size_t n = truth.size();
  if ((!extra.gyro_radps.empty() && extra.gyro_radps.size() != n) ||
      (!extra.acc_mps2.empty() && extra.acc_mps2.size() != n))
    throw std::invalid_argument("apply_imu_errors: extra bias must have one value per sample");
  Rng turn_on(seed, Stream::kTurnOn);
  TriadProcess gyro(spec.gyro, dt_s, seed, Stream::kGyroWhite, Stream::kGyroGaussMarkov,
                    Stream::kGyroRateRandomWalk, Stream::kGyroFlicker, turn_on);
  TriadProcess acc(spec.accel, dt_s, seed, Stream::kAccelWhite, Stream::kAccelGaussMarkov,
                   Stream::kAccelRateRandomWalk, Stream::kAccelFlicker, turn_on);
  CorruptedImu out;
  out.M_gyro = gyro.M();
  out.M_acc = acc.M();
  out.samples.reserve(n);
  out.trace.reserve(n);
  const Eigen::Matrix3d Sg = Eigen::Matrix3d::Identity() + gyro.M();
  const Eigen::Matrix3d Sa = Eigen::Matrix3d::Identity() + acc.M();
  for (std::size_t k = 0; k < n; ++k) {
    const ImuSample& s = truth[k];
    ImuErrorTrace tr;
    tr.t_s = s.t_s;
    tr.b_gyro_b = gyro.bias();
    tr.b_acc_b = acc.bias();
    if (!extra.gyro_radps.empty()) tr.b_gyro_b += extra.gyro_radps[k];
    if (!extra.acc_mps2.empty()) tr.b_acc_b += extra.acc_mps2[k];
    tr.temperature_C = extra.temperature_C.empty() ? std::nan("") : extra.temperature_C[k];
    ImuSample o = s;
    const bool inc = s.kind == ImuSample::Kind::kIncrement;
    const bool clock_start =
        inc && k == 0 && s.t_s == 0.0 && s.gyro_b.isZero() && s.accel_b.isZero();
    if (!clock_start) {
      const double scale = inc ? dt_s : 1.0;
      o.gyro_b = Sg * s.gyro_b + tr.b_gyro_b * scale + gyro.white(inc);
      o.accel_b = Sa * s.accel_b + tr.b_acc_b * scale + acc.white(inc);
      // Increments: the processes advance once per interval; rates: once per sample.
      gyro.step();
      acc.step();
    }
    out.samples.push_back(o);
    out.trace.push_back(tr);
  }
  return out;
}

}  // namespace dkf::sim
