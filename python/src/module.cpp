// The Python module `dkf` (docs/python.md): the library's data loading, EKF, deep EKF and simulator
// for notebooks, with results as NumPy arrays. Everything here converts; the work is the library's.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "common/error.hpp"

PYBIND11_MODULE(dkf, m) {
  namespace py = pybind11;
  m.doc() =
      "dkf: GNSS/IMU error-state EKF and deep Kalman filter (C++ library bindings).\n\n"
      "load_config / load_dataset / Dataset.from_arrays give the inputs; run_ekf, train, run_deep "
      "and simulate do the work; dkf.Filter takes records one at a time (the push API); results "
      "are NumPy arrays. Units are SI unless a name says "
      "otherwise (lat_deg, rpy_deg). See docs/python.md.";
  m.attr("__version__") = DKF_VERSION;
  // Input errors are the caller's (a file, a key, an array): ValueError, so that plain `except
  // ValueError` catches them; the message names the file/argument and the line/row.
  py::register_exception<dkf::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<dkf::NumericalError>(m, "NumericalError", PyExc_RuntimeError);
  dkf::python::init_data(m);
  dkf::python::init_ekf(m);
  dkf::python::init_deep(m);
  dkf::python::init_sim(m);
  dkf::python::init_filter_push(m);
  dkf::python::init_model_arrays(m);
}
