#include "dkf/features.hpp"

namespace dkf::deep {

namespace {
const char* kStateNames[15] = {"dp_n_m",      "dp_e_m",      "dp_d_m",     "dv_n_mps",
                               "dv_e_mps",    "dv_d_mps",    "dth_n_rad",  "dth_e_rad",
                               "dth_d_rad",   "dba_x_mps2",  "dba_y_mps2", "dba_z_mps2",
                               "dbg_x_radps", "dbg_y_radps", "dbg_z_radps"};
}

std::vector<std::string> FeatureOptions::input_names() const {
  std::vector<std::string> n;
  for (int i = 0; i < state_count(); ++i) n.emplace_back(std::string("xplus_") + kStateNames[i]);
  if (inputs == Inputs::kErrorsImuNav)
    for (const char* s : {"fx_mps2", "fy_mps2", "fz_mps2", "wx_radps", "wy_radps", "wz_radps",
                          "speed_mps", "roll_rad", "pitch_rad"})
      n.emplace_back(s);
  return n;
}

std::vector<std::string> FeatureOptions::output_names() const {
  std::vector<std::string> n;
  const std::string prefix = target == Target::kAbsolute ? "next_xplus_" : "delta_xplus_";
  for (int i = 0; i < state_count(); ++i) n.emplace_back(prefix + kStateNames[i]);
  return n;
}

Eigen::VectorXf input_vector(const FeatureOptions& o, const filter::Vec15& x,
                             const filter::EpochRecord& rec) {
  Eigen::VectorXf u(o.input_size());
  const int n = o.state_count();
  u.head(n) = x.head(n).cast<float>();
  if (o.inputs == Inputs::kErrorsImuNav) {
    const Eigen::Vector3d rpy = rec.nav.rpy();
    u.segment<3>(n) = rec.f_b.cast<float>();
    u.segment<3>(n + 3) = rec.omega_b.cast<float>();
    u(n + 6) = static_cast<float>(rec.nav.v_n.norm());
    u(n + 7) = static_cast<float>(rpy.x());
    u(n + 8) = static_cast<float>(rpy.y());
  }
  return u;
}

Eigen::VectorXf target_vector(const FeatureOptions& o, const filter::Vec15& next,
                              const filter::Vec15& now) {
  const int n = o.state_count();
  if (o.target == Target::kAbsolute) return next.head(n).cast<float>();
  return (next.head(n) - now.head(n)).cast<float>();
}

filter::Vec15 to_error_state(const FeatureOptions& o, const Eigen::VectorXf& y,
                             const filter::Vec15& now) {
  filter::Vec15 x = filter::Vec15::Zero();
  const int n = o.state_count();
  x.head(n) = y.head(n).cast<double>();
  if (o.target == Target::kIncrement) x.head(n) += now.head(n);
  return x;
}

std::string to_string(TargetSource v) {
  return v == TargetSource::kFilter ? "filter" : "smoother";
}
std::string to_string(Inputs v) {
  return v == Inputs::kErrors ? "errors" : "errors+imu";
}
std::string to_string(Target v) {
  return v == Target::kAbsolute ? "absolute" : "increment";
}
std::string to_string(Outputs v) {
  switch (v) {
    case Outputs::kPos3:
      return "pos3";
    case Outputs::kPosVel6:
      return "posvel6";
    case Outputs::kNav9:
      return "nav9";
    case Outputs::kAll15:
      return "all15";
  }
  return "?";
}

}  // namespace dkf::deep
