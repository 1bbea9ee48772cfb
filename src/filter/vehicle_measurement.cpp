#include "filter/vehicle_measurement.hpp"

namespace dkf::filter {

VehicleVelocity vehicle_velocity(const NavState& nav, const Eigen::Vector3d& omega_b_radps,
                                 const VehicleFrame& vf) {
  const Eigen::Matrix3d C_nb = nav.C_bn().transpose();
  VehicleVelocity out;
  out.v_v_mps = vf.C_bv * (C_nb * nav.v_n + omega_b_radps.cross(vf.lever_b_m));
  out.H.block<3, 3>(0, kVel) = vf.C_bv * C_nb;
  out.H.block<3, 3>(0, kAtt) = -(vf.C_bv * (C_nb * skew(nav.v_n)));
  out.H.block<3, 3>(0, kBg) = vf.C_bv * skew(vf.lever_b_m);
  return out;
}

}  // namespace dkf::filter
