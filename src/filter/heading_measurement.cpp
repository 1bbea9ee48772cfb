#include "filter/heading_measurement.hpp"

#include <cmath>

namespace dkf::filter {

Heading heading(const NavState& nav) {
  const Eigen::Matrix3d C = nav.C_bn();
  Heading h;
  h.yaw_rad = std::atan2(C(1, 0), C(0, 0));
  const double d = C(0, 0) * C(0, 0) + C(1, 0) * C(1, 0);
  h.H(0, kAtt) = C(2, 0) * C(0, 0) / d;
  h.H(0, kAtt + 1) = C(2, 0) * C(1, 0) / d;
  h.H(0, kAtt + 2) = -1.0;
  return h;
}

}  // namespace dkf::filter
