// dkf.screen_imu: the IMU time screening the batch run applies before the filter
// (filter/time_screen.hpp), for records fed to dkf.Filter, which takes them as given.
#include <fmt/core.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "common/error.hpp"
#include "filter/time_screen.hpp"

namespace dkf::python {

namespace {

using ScreenInput = InputArray;

/// The batch run's IMU time screening (filter/time_screen.hpp) on an N x 7 array: the kept rows
/// and the report.
py::tuple screen_imu(const ScreenInput& imu, const std::optional<Config>& cfg) {
  constexpr const char* kWhere = "screen_imu";
  const Config c = cfg ? *cfg : default_config();
  const std::vector<ImuSample> in =
      imu_records_of(imu, ImuSample::Kind::kRate, kWhere, "Dataset.imu's layout");
  filter::TimeReport rep;
  const std::vector<ImuSample> out = filter::screen_imu_times(
      in, c.run.run.filter.max_imu_gap_s, rep, c.run.run.prepare.drop_interpolated_imu ? 4 : 0);
  auto a = new_table(out.size(), 7);
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < out.size(); ++i) {
    d[i * 7] = out[i].t_s;
    put(d, 7, i, 1, out[i].gyro_b);
    put(d, 7, i, 4, out[i].accel_b);
  }
  return py::make_tuple(a, time_report_dict(rep));
}

}  // namespace

py::dict time_report_dict(const filter::TimeReport& rep) {
  py::dict r;
  r["input_records"] = rep.input_records;
  r["kept_records"] = rep.kept_records;
  r["backward"] = rep.backward;
  r["duplicate"] = rep.duplicate;
  r["gaps"] = rep.gaps;
  r["synthetic"] = rep.synthetic;
  r["longest_gap_s"] = rep.longest_gap_s;
  r["median_dt_s"] = rep.median_dt_s;
  return r;
}

void init_imu_screen(py::module_& m) {
  m.def("screen_imu", &screen_imu, py::arg("imu"), py::arg("config") = py::none(),
        "The IMU time screening run_ekf applies before the filter (and dkf.Filter does not): "
        "records whose time does not increase dropped, and with the configuration's "
        "drop_interpolated_imu the runs a resampler interpolated across a dropout; steps longer "
        "than max_imu_gap_s counted as gaps. imu: N x 7 in Dataset.imu's layout. Returns (kept "
        "rows, report dict: input_records, kept_records, backward, duplicate, gaps, synthetic, "
        "longest_gap_s, median_dt_s).");
}

}  // namespace dkf::python
