#pragma once
// NumPy arrays in, library records out: the checks and conversions the module's entry points share
// (Dataset.from_arrays, dkf.Filter, screen_imu), so that each table layout is read, and refused,
// one way. Messages name the call (`where`), the argument, the row and the column.
#include <pybind11/numpy.h>

#include <string>
#include <vector>

#include "common/imu_sample.hpp"

namespace dkf::python {

namespace py = pybind11;

using InputArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A 3-vector argument: exactly 3 finite values, else an InputError naming `where` and `arg`.
Eigen::Vector3d vec3(const InputArray& a, const char* where, const char* arg);
/// A scalar argument: finite, else an InputError naming `where` and `arg`.
void check_finite(double v, const char* where, const char* arg);

/// "(3,)", "(10, 7)": an array's shape as NumPy prints it.
std::string shape_text(const InputArray& a);

/// An N x 7 table (t_s, gyro xyz, accel xyz; body FRD) as IMU records of this kind; every value
/// finite. layout: the columns as the caller's documentation names them, for the message.
std::vector<ImuSample> imu_records_of(const InputArray& imu, ImuSample::Kind kind,
                                      const std::string& where, const std::string& layout);

/// One GNSS table row with `cols` columns (4, 7 or 13: t_s, lat_deg, lon_deg, h_m[, sigma NED m[,
/// v NED m/s, sigma v NED m/s]]) as a fix; the sigmas checked (positive; velocity sigmas not
/// negative, 0 meaning no velocity).
GnssFix fix_of_row(const double* r, std::size_t cols, std::size_t row, const std::string& where);

}  // namespace dkf::python
