#pragma once
// Shared pieces of the Python module: the configuration object, the NumPy helpers, and the
// registration function of each topic's source file (data, ekf, deep, sim, filter_push,
// imu_screen, model_arrays).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/config/config.hpp"
#include "app/config/deep_config.hpp"
#include "common/dataset.hpp"
#include "filter/modelling_step.hpp"
#include "filter/time_screen.hpp"

namespace dkf::python {

namespace py = pybind11;

/// One YAML file as the CLI reads it: the filter run (app::RunConfig) and its deep: section. Kept
/// together so that a notebook passes one object to run_ekf, train and run_deep, as the CLI passes
/// one --config file.
struct Config {
  app::RunConfig run;
  app::DeepConfig deep;
};

/// A new C-contiguous float64 array of rows x cols, to be filled through data().
inline py::array_t<double> new_table(std::size_t rows, std::size_t cols) {
  return py::array_t<double>({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
}
inline py::array_t<double> new_column(std::size_t rows) {
  return py::array_t<double>(static_cast<py::ssize_t>(rows));
}

/// Copies a vector of size n into row `row` of a table with n columns (from column `col`).
template <class V>
void put(double* table, std::size_t cols, std::size_t row, std::size_t col, const V& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k)
    table[row * cols + col + static_cast<std::size_t>(k)] = v[k];
}

/// The defaults (RunConfig()): app::default_run_config and the fast preset's deep variant.
Config default_config();

/// [(start_s, length_s), ...] from Python; throws InputError naming `arg` and the entry.
std::vector<filter::Outage> to_outages(const std::vector<std::pair<double, double>>& list,
                                       const std::string& arg);

using OutageList = std::optional<std::vector<std::pair<double, double>>>;
using StepFactory = std::function<std::unique_ptr<filter::ModellingStep>()>;
using MotionFactory = std::function<std::unique_ptr<filter::MotionSource>()>;

/// pipeline::run_in_memory (what `dkf ekf` and `dkf run` call) with the GIL released, its result
/// converted to a dkf.EkfResult. outages / study (when given) override the configuration's, as the
/// CLI's --outages / --no-study do. make_step empty: the EKF; else the deep EKF. make_motion (may
/// be empty): the learned motion measurements; imu_only: no GNSS fix used (dead reckoning).
py::object run_filter(const std::shared_ptr<const Dataset>& ds, const Config& cfg,
                      const OutageList& outages, std::optional<bool> study,
                      const StepFactory& make_step, const std::string& filter_name,
                      const MotionFactory& make_motion = {}, bool imu_only = false);

void init_data(py::module_& m);
void init_ekf(py::module_& m);
void init_deep(py::module_& m);
void init_sim(py::module_& m);
/// dkf.Filter, the push API (filter_push.cpp; its results: push_epoch.cpp).
void init_filter_push(py::module_& m);
/// dkf.screen_imu (imu_screen.cpp).
void init_imu_screen(py::module_& m);
/// screen_imu's report dict (imu_screen.cpp; also Filter.time_report).
py::dict time_report_dict(const filter::TimeReport& rep);
/// read_model_arrays / write_model_arrays (model_arrays.cpp).
void init_model_arrays(py::module_& m);

}  // namespace dkf::python
