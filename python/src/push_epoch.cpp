// dkf.Epoch: one closed filter epoch, its fields converted when read.
#include "push_epoch.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace dkf::python {

namespace {

using units::kRadToDeg;

py::array_t<double> epoch_vector(const Eigen::VectorXd& v) {
  auto a = new_column(static_cast<std::size_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

}  // namespace

void init_epoch(py::module_& m) {
  py::class_<Epoch>(m, "Epoch",
                    "One closed filter epoch (what Filter.feed_imu returns). Vectors are NumPy "
                    "arrays; sigma follows EkfResult's state order.")
      .def_property_readonly("index", [](const Epoch& e) { return e.rec.index; })
      .def_property_readonly("t_s", [](const Epoch& e) { return e.rec.t_s; })
      .def_property_readonly("lat_deg",
                             [](const Epoch& e) { return e.rec.nav.lat_rad * kRadToDeg; })
      .def_property_readonly("lon_deg",
                             [](const Epoch& e) { return e.rec.nav.lon_rad * kRadToDeg; })
      .def_property_readonly("h_m", [](const Epoch& e) { return e.rec.nav.h_m; })
      .def_property_readonly("v_ned_mps",
                             [](const Epoch& e) { return epoch_vector(e.rec.nav.v_n); })
      .def_property_readonly(
          "rpy_deg", [](const Epoch& e) { return epoch_vector(e.rec.nav.rpy() * kRadToDeg); })
      .def_property_readonly("bias_acc_mps2",
                             [](const Epoch& e) { return epoch_vector(e.rec.bias.b_acc_b); })
      .def_property_readonly("bias_gyro_radps",
                             [](const Epoch& e) { return epoch_vector(e.rec.bias.b_gyro_b); })
      .def_property_readonly(
          "sigma", [](const Epoch& e) { return epoch_vector(e.rec.sigma); },
          "15: standard deviations of the error states")
      .def_property_readonly("gnss_due", [](const Epoch& e) { return e.rec.gnss_due; })
      .def_property_readonly("gnss_used", [](const Epoch& e) { return e.rec.gnss_used; })
      .def_property_readonly("gnss_rejected", [](const Epoch& e) { return e.rec.gnss_rejected; })
      .def_property_readonly("in_outage", [](const Epoch& e) { return e.rec.in_outage; })
      .def_property_readonly(
          "nis", [](const Epoch& e) { return e.rec.nis; },
          "normalised innovation squared of the GNSS position update (0 without one)")
      .def_property_readonly(
          "gnss_innovation_m", [](const Epoch& e) { return epoch_vector(e.rec.gnss_innovation_m); },
          "INS minus fix, NED, m (zero without an update)")
      .def_property_readonly(
          "gnss_innovation_sigma_m",
          [](const Epoch& e) { return epoch_vector(e.rec.gnss_innovation_sigma_m); },
          "square root of the diagonal of the innovation covariance, m")
      .def("__repr__", [](const Epoch& e) {
        return fmt::format("<dkf.Epoch {} t={:.3f} s lat={:.8f} lon={:.8f} h={:.3f}{}>",
                           e.rec.index, e.rec.t_s, e.rec.nav.lat_rad * kRadToDeg,
                           e.rec.nav.lon_rad * kRadToDeg, e.rec.nav.h_m,
                           e.rec.gnss_used ? " gnss" : "");
      });
}

}  // namespace dkf::python
