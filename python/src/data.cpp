// Inputs: the configuration (RunConfig), data sets loaded by the library's readers, and data sets
// built from NumPy arrays (validated here, since the readers' checks do not see them).
#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <optional>

#include "app/data/load_dataset.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "common/dataset.hpp"
#include "common/error.hpp"
#include "common/units.hpp"
#include "eval/dataset_window.hpp"

namespace dkf::python {

namespace {

using units::kDegToRad;
using units::kRadToDeg;

// Column layouts, shared by the array properties and from_arrays so that a data set survives the
// round trip Dataset.from_arrays(imu=ds.imu, gnss=ds.gnss, reference=ds.reference).
const std::vector<std::string> kImuColumns{"t_s",     "gyro_x",  "gyro_y", "gyro_z",
                                           "accel_x", "accel_y", "accel_z"};
const std::vector<std::string> kGnssColumns{
    "t_s",     "lat_deg", "lon_deg", "h_m",          "sigma_n_m",    "sigma_e_m",   "sigma_d_m",
    "v_n_mps", "v_e_mps", "v_d_mps", "sigma_vn_mps", "sigma_ve_mps", "sigma_vd_mps"};
const std::vector<std::string> kReferenceColumns{"t_s",       "lat_deg", "lon_deg", "h_m",
                                                 "v_n_mps",   "v_e_mps", "v_d_mps", "roll_deg",
                                                 "pitch_deg", "yaw_deg"};

/// Checks that `a` is 2-D with one of the allowed column counts and all values finite; returns the
/// column count. The messages name the argument, the row and the column, as the file readers name
/// the file and the line.
std::size_t check_table(const InputArray& a, const std::string& arg,
                        const std::vector<std::size_t>& allowed_cols,
                        const std::vector<std::string>& names, const std::string& layout) {
  bool ok_cols = false;
  if (a.ndim() == 2)
    for (std::size_t c : allowed_cols) ok_cols |= static_cast<std::size_t>(a.shape(1)) == c;
  if (!ok_cols) {
    // layout is "<column counts> (<what the columns are>)".
    const std::size_t split = layout.find(" (");
    throw InputError(
        fmt::format("Dataset.from_arrays: {}: expected an N x {} array{}, got shape {}", arg,
                    layout.substr(0, split), layout.substr(split), shape_text(a)));
  }
  const auto rows = static_cast<std::size_t>(a.shape(0));
  const auto cols = static_cast<std::size_t>(a.shape(1));
  const double* d = a.data();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      if (!std::isfinite(d[i * cols + j]))
        throw InputError(
            fmt::format("Dataset.from_arrays: {}: row {}, column {} ({}): not finite ({})", arg, i,
                        j, names[j], d[i * cols + j]));
  return cols;
}

void check_time_order(const InputArray& a, const std::string& arg, bool strict) {
  const auto rows = static_cast<std::size_t>(a.shape(0));
  const auto cols = static_cast<std::size_t>(a.shape(1));
  const double* d = a.data();
  for (std::size_t i = 1; i < rows; ++i) {
    const double prev = d[(i - 1) * cols], now = d[i * cols];
    if (now < prev || (strict && now == prev))
      throw InputError(
          fmt::format("Dataset.from_arrays: {}: row {}: time {} s is not after the previous row's "
                      "{} s ({} must "
                      "be in {} time order)",
                      arg, i, now, prev, arg, strict ? "strictly increasing" : "increasing"));
  }
}

void check_latitude(const InputArray& a, const std::string& arg) {
  const auto rows = static_cast<std::size_t>(a.shape(0));
  const auto cols = static_cast<std::size_t>(a.shape(1));
  for (std::size_t i = 0; i < rows; ++i)
    if (std::abs(a.data()[i * cols + 1]) > 90.0)
      throw InputError(fmt::format(
          "Dataset.from_arrays: {}: row {}: lat_deg {} is outside [-90, 90] (columns are t_s, "
          "lat_deg, lon_deg, ...)",
          arg, i, a.data()[i * cols + 1]));
}

std::shared_ptr<Dataset> from_arrays(const InputArray& imu, const std::optional<InputArray>& gnss,
                                     const std::optional<InputArray>& reference,
                                     const std::string& kind, const std::string& name) {
  auto ds = std::make_shared<Dataset>();
  ds->name = name;
  ImuSample::Kind k = ImuSample::Kind::kRate;
  if (kind == "increment")
    k = ImuSample::Kind::kIncrement;
  else if (kind != "rate")
    throw InputError(
        fmt::format("Dataset.from_arrays: kind: '{}' is not one of rate, increment", kind));

  check_table(imu, "imu", {7}, kImuColumns,
              "7 (t_s, gyro xyz in rad/s or rad, accel xyz in m/s^2 or m/s; body FRD)");
  if (imu.shape(0) < 2)
    throw InputError(
        fmt::format("Dataset.from_arrays: imu: needs at least 2 rows, got {}", imu.shape(0)));
  for (py::ssize_t i = 0; i < imu.shape(0); ++i) {
    const double* r = imu.data(i, 0);
    ImuSample s;
    s.t_s = r[0];
    s.kind = k;
    s.gyro_b = Eigen::Vector3d(r[1], r[2], r[3]);
    s.accel_b = Eigen::Vector3d(r[4], r[5], r[6]);
    ds->imu.push_back(s);
  }

  if (gnss && gnss->size() > 0) {
    const InputArray& g = *gnss;
    const std::size_t cols =
        check_table(g, "gnss", {4, 7, 13}, kGnssColumns,
                    "4, 7 or 13 (t_s, lat_deg, lon_deg, h_m[, sigma NED m[, v NED m/s, sigma v NED "
                    "m/s]])");
    check_time_order(g, "gnss", false);
    check_latitude(g, "gnss");
    for (py::ssize_t i = 0; i < g.shape(0); ++i) {
      const double* r = g.data(i, 0);
      const GnssFix f = fix_of_row(r, cols, static_cast<std::size_t>(i), "Dataset.from_arrays");
      ds->gnss.push_back(f);
    }
  }

  if (reference && reference->size() > 0) {
    const InputArray& ref = *reference;
    const std::size_t cols = check_table(
        ref, "reference", {4, 10}, kReferenceColumns,
        "4 or 10 (t_s, lat_deg, lon_deg, h_m[, v NED m/s, roll_deg, pitch_deg, yaw_deg])");
    check_time_order(ref, "reference", true);
    check_latitude(ref, "reference");
    ds->reference_has_velocity = ds->reference_has_attitude = cols == 10;
    for (py::ssize_t i = 0; i < ref.shape(0); ++i) {
      const double* r = ref.data(i, 0);
      NavState s;
      s.t_s = r[0];
      s.lat_rad = r[1] * kDegToRad;
      s.lon_rad = r[2] * kDegToRad;
      s.h_m = r[3];
      if (cols == 10) {
        s.v_n = Eigen::Vector3d(r[4], r[5], r[6]);
        s.q_bn = Eigen::Quaterniond(dcm_from_euler(Eigen::Vector3d(r[7], r[8], r[9]) * kDegToRad));
      }
      ds->reference.push_back(s);
    }
  }
  return ds;
}

py::array_t<double> imu_table(const Dataset& ds) {
  auto a = new_table(ds.imu.size(), 7);
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < ds.imu.size(); ++i) {
    d[i * 7] = ds.imu[i].t_s;
    put(d, 7, i, 1, ds.imu[i].gyro_b);
    put(d, 7, i, 4, ds.imu[i].accel_b);
  }
  return a;
}

py::array_t<double> gnss_table(const Dataset& ds) {
  auto a = new_table(ds.gnss.size(), 13);
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < ds.gnss.size(); ++i) {
    const GnssFix& f = ds.gnss[i];
    put(d, 13, i, 0, Eigen::Vector4d(f.t_s, f.lat_rad * kRadToDeg, f.lon_rad * kRadToDeg, f.h_m));
    put(d, 13, i, 4, f.sigma_ned_m);
    put(d, 13, i, 7, f.v_n);
    put(d, 13, i, 10, f.sigma_v_mps);
  }
  return a;
}

py::array_t<double> reference_table(const Dataset& ds) {
  auto a = new_table(ds.reference.size(), 10);
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < ds.reference.size(); ++i) {
    const NavState& s = ds.reference[i];
    put(d, 10, i, 0, Eigen::Vector4d(s.t_s, s.lat_rad * kRadToDeg, s.lon_rad * kRadToDeg, s.h_m));
    put(d, 10, i, 4, s.v_n);
    put(d, 10, i, 7, s.rpy() * kRadToDeg);
  }
  return a;
}

std::string imu_kind(const Dataset& ds) {
  if (ds.imu.empty()) return "";
  const ImuSample::Kind k = ds.imu.front().kind;
  for (const ImuSample& s : ds.imu)
    if (s.kind != k) return "mixed";
  return k == ImuSample::Kind::kRate ? "rate" : "increment";
}

/// The records with t in [t_begin_s, t_end_s), on the same time axis (eval::slice_dataset).
std::shared_ptr<Dataset> slice(const Dataset& ds, double t_begin_s, double t_end_s) {
  return std::make_shared<Dataset>(eval::slice_dataset(ds, t_begin_s, t_end_s, "Dataset.slice"));
}

Dataset load_from_path(const std::filesystem::path& path,
                       const std::optional<std::string>& format) {
  io::DataConfig dc;
  dc.path = path;
  if (format) {
    dc.format = *format;
  } else {
    const std::string ext = path.extension().string();
    if (ext == ".yaml" || ext == ".yml") return app::load_dataset(app::load_run_config(path));
    // The layouts the readers take: a 100 Hz KITTI CSV file, a dkf CSV folder (imu.csv, gnss.csv,
    // truth.csv), else a KITTI sync folder.
    if (ext == ".csv")
      dc.format = "kitti_csv";
    else if (std::filesystem::exists(path / "imu.csv"))
      dc.format = "dkf_csv";
  }
  return app::load_dataset(app::default_run_config(), dc);
}

py::list outage_list(const std::vector<filter::Outage>& list) {
  py::list l;
  for (const auto& o : list) l.append(py::make_tuple(o.start_s, o.length_s));
  return l;
}

}  // namespace

std::vector<filter::Outage> to_outages(const std::vector<std::pair<double, double>>& list,
                                       const std::string& arg) {
  std::vector<filter::Outage> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto [start, length] = list[i];
    if (!std::isfinite(start) || !(length > 0.0) || !std::isfinite(length))
      throw InputError(fmt::format(
          "{}: entry {} ({}, {}): expected (start_s, length_s) with a finite start and a positive "
          "length",
          arg, i, start, length));
    out.push_back({start, length});
  }
  return out;
}

Config load_config(const std::filesystem::path& file, const std::vector<std::string>& sets) {
  const auto overrides = app::parse_set_options(sets);
  return Config{app::load_run_config(file, overrides), app::load_deep_config(file, overrides)};
}

Config default_config() {
  return Config{app::default_run_config(), app::parse_deep_config("{}", "defaults")};
}

void init_data(py::module_& m) {
  py::class_<Config>(
      m, "RunConfig",
      "A configuration file as the CLI reads it (docs/configuration.md, docs/dkf.md): "
      "the data, the filter, the outages, the outage study and the deep: section.\n"
      "RunConfig() gives the defaults; dkf.load_config(path) reads a YAML file. The "
      "properties below can be changed before a run; copy() first to keep the "
      "original.")
      .def(py::init(&default_config))
      .def(
          "copy", [](const Config& c) { return c; }, "An independent copy.")
      .def_property_readonly(
          "source", [](const Config& c) { return c.run.source; },
          "The YAML file (empty: defaults).")
      .def_property(
          "data_format", [](const Config& c) { return c.run.data.format; },
          [](Config& c, const std::string& v) { c.run.data.format = v; },
          "kitti_oxts | kitti_csv | dkf_csv")
      .def_property(
          "data_path", [](const Config& c) { return c.run.data.path; },
          [](Config& c, const std::filesystem::path& v) { c.run.data.path = v; },
          "Data path (relative paths are taken from the current directory, as by the CLI).")
      .def_property(
          "gnss_rate_hz", [](const Config& c) { return c.run.data.kitti.gnss_rate_hz; },
          [](Config& c, double v) { c.run.data.kitti.gnss_rate_hz = v; },
          "GNSS rate taken from a 100 Hz KITTI stream (0: every record).")
      .def_property(
          "outages", [](const Config& c) { return outage_list(c.run.run.filter.outages.list); },
          [](Config& c, const std::vector<std::pair<double, double>>& v) {
            c.run.run.filter.outages.list = to_outages(v, "RunConfig.outages");
          },
          "Simulated GNSS outages of the run, [(start_s, length_s), ...] on the data's time axis.")
      .def_property(
          "gnss_velocity", [](const Config& c) { return c.run.run.filter.gnss_velocity; },
          [](Config& c, bool v) { c.run.run.filter.gnss_velocity = v; },
          "Also update with the fixes' velocities when they have them.")
      .def_property(
          "nhc_sigma_mps", [](const Config& c) { return c.run.run.filter.nhc_sigma_mps; },
          [](Config& c, double v) { c.run.run.filter.nhc_sigma_mps = v; },
          "Non-holonomic constraint sigma, m/s (0: off).")
      .def_property(
          "innovation_gate_chi2",
          [](const Config& c) { return c.run.run.filter.ekf.innovation_gate_chi2; },
          [](Config& c, double v) { c.run.run.filter.ekf.innovation_gate_chi2 = v; },
          "Innovation gate, chi-square with 3 dof (0: off).")
      .def_property(
          "max_imu_gap_s", [](const Config& c) { return c.run.run.filter.max_imu_gap_s; },
          [](Config& c, double v) { c.run.run.filter.max_imu_gap_s = v; },
          "A longer step between IMU records is a data gap, bridged rather than integrated.")
      .def_property(
          "drop_interpolated_imu",
          [](const Config& c) { return c.run.run.prepare.drop_interpolated_imu; },
          [](Config& c, bool v) { c.run.run.prepare.drop_interpolated_imu = v; },
          "Drop runs of exactly collinear (resampled) IMU records.")
      .def_property(
          "study_enabled", [](const Config& c) { return c.run.study.enabled; },
          [](Config& c, bool v) { c.run.study.enabled = v; },
          "Run the outage study (many outages against the reference).")
      .def_property(
          "study_lengths_s", [](const Config& c) { return c.run.study.lengths_s; },
          [](Config& c, const std::vector<double>& v) { c.run.study.lengths_s = v; },
          "Outage lengths of the study, s.")
      .def_property(
          "study_per_length", [](const Config& c) { return c.run.study.per_length; },
          [](Config& c, int v) { c.run.study.per_length = v; }, "Outages per length in the study.")
      .def_property(
          "study_first_start_s", [](const Config& c) { return c.run.study.first_start_s; },
          [](Config& c, double v) { c.run.study.first_start_s = v; },
          "No study outage starts before this, s.")
      .def_property(
          "study_last_end_s", [](const Config& c) { return c.run.study.last_end_s; },
          [](Config& c, double v) { c.run.study.last_end_s = v; },
          "No study outage ends after this, s (0: the end of the reference).")
      .def_property(
          "output_dir", [](const Config& c) { return c.run.output_dir; },
          [](Config& c, const std::filesystem::path& v) { c.run.output_dir = v; },
          "Results folder (used by EkfResult.write when given no folder).")
      .def_property_readonly(
          "variants",
          [](const Config& c) {
            std::vector<std::string> names;
            for (const auto& v : c.deep.variants) names.push_back(v.name);
            return names;
          },
          "Names of the deep: section's variants (the fast preset when the file has none).")
      .def_property(
          "validation_fraction", [](const Config& c) { return c.deep.split.validation_fraction; },
          [](Config& c, double v) { c.deep.split.validation_fraction = v; },
          "Share of each training data set, at its end, that validates (deep.split).")
      .def("__repr__", [](const Config& c) {
        return fmt::format("<dkf.RunConfig source='{}' data={}:{}>", c.run.source.string(),
                           c.run.data.format, c.run.data.path.string());
      });

  m.def("load_config", &load_config, py::arg("path"), py::arg("set") = std::vector<std::string>{},
        "Reads a YAML configuration (the file `dkf ekf/train/run --config` takes); set: "
        "[\"section.key=value\", ...] overrides keys as the CLI's --set does. Raises "
        "dkf.InputError (a ValueError) naming the file, line and key on a bad file or "
        "override.");

  py::class_<Dataset, std::shared_ptr<Dataset>> ds(
      m, "Dataset",
      "A navigation data set: IMU records, GNSS fixes and a reference (truth) solution. Arrays are "
      "copies; frames: body FRD, navigation NED. Column names: IMU_COLUMNS, GNSS_COLUMNS, "
      "REFERENCE_COLUMNS.");
  ds.attr("IMU_COLUMNS") = py::tuple(py::cast(kImuColumns));
  ds.attr("GNSS_COLUMNS") = py::tuple(py::cast(kGnssColumns));
  ds.attr("REFERENCE_COLUMNS") = py::tuple(py::cast(kReferenceColumns));
  ds.def_readwrite("name", &Dataset::name)
      .def_property_readonly("imu", &imu_table,
                             "N x 7: t_s, gyro xyz (rad/s, or rad for increments), accel xyz "
                             "(m/s^2, or m/s for increments); body FRD, in file order.")
      .def_property_readonly("imu_kind", &imu_kind,
                             "'rate' (instantaneous) or 'increment' (integrated over the interval "
                             "ending at t_s).")
      .def_property_readonly("gnss", &gnss_table,
                             "N x 13: t_s, lat_deg, lon_deg, h_m, sigma NED (m), v NED (m/s), "
                             "sigma v NED (m/s; 0: no velocity).")
      .def_property_readonly("reference", &reference_table,
                             "N x 10: t_s, lat_deg, lon_deg, h_m, v NED (m/s), roll, pitch, yaw "
                             "(deg; body FRD to NED, z-y-x).")
      .def_readonly("reference_has_velocity", &Dataset::reference_has_velocity)
      .def_readonly("reference_has_attitude", &Dataset::reference_has_attitude)
      .def_readonly("notes", &Dataset::notes,
                    "What was done to the data after reading (alignment, offsets, ...), as the CLI "
                    "prints it.")
      .def_readonly("t0_source_s", &Dataset::t0_source_s,
                    "Time of the first record in the source's own clock.")
      .def_property_readonly(
          "duration_s",
          [](const Dataset& d) {
            return d.imu.empty() ? 0.0 : d.imu.back().t_s - d.imu.front().t_s;
          },
          "Last minus first IMU time, s.")
      .def_static("from_arrays", &from_arrays, py::arg("imu"), py::arg("gnss") = py::none(),
                  py::arg("reference") = py::none(), py::arg("kind") = "rate",
                  py::arg("name") = "arrays",
                  "Builds a data set from NumPy arrays in the layouts of the properties imu (N x "
                  "7), gnss (N x 4, 7 or 13; 4 columns: sigma 1 m) and reference (N x 4 or 10; 4: "
                  "positions only). kind: 'rate' or 'increment'. run_ekf starts the filter from "
                  "the reference at the first IMU record, so give at least a reference that "
                  "covers it. Raises dkf.InputError (a ValueError) naming the argument, the row "
                  "and the column of a bad value.")
      .def("slice", &slice, py::arg("t_begin_s"), py::arg("t_end_s"),
           "The records with t in [t_begin_s, t_end_s) (the reference keeps one state either "
           "side), on the same time axis.")
      .def("__repr__", [](const Dataset& d) {
        return fmt::format(
            "<dkf.Dataset '{}': {} IMU records ({}), {} GNSS fixes, {} reference "
            "states, {:.1f} s>",
            d.name, d.imu.size(), imu_kind(d), d.gnss.size(), d.reference.size(),
            d.imu.empty() ? 0.0 : d.imu.back().t_s - d.imu.front().t_s);
      });

  m.def(
      "load_dataset",
      [](const Config& c) {
        py::gil_scoped_release nogil;
        return std::make_shared<Dataset>(app::load_dataset(c.run));
      },
      py::arg("config"), "Loads the data set a RunConfig names (data_format, data_path).");
  m.def(
      "read_dataset",
      [](const Config& c) {
        py::gil_scoped_release nogil;
        return std::make_shared<Dataset>(io::read_dataset(c.run.data));
      },
      py::arg("config"),
      "The records a RunConfig names as read, without what its align: section does to them "
      "(mounting, clock offset, alignment) and without simulated GNSS faults: what a stream or "
      "dkf.Filter(config) is fed, which applies the align: section itself.");
  m.def(
      "load_dataset",
      [](const std::filesystem::path& path, const std::optional<std::string>& format) {
        py::gil_scoped_release nogil;
        return std::make_shared<Dataset>(load_from_path(path, format));
      },
      py::arg("path"), py::arg("format") = py::none(),
      "Loads a data set from a path: a YAML configuration (its data section), or data in `format` "
      "(kitti_oxts | kitti_csv | dkf_csv; default: kitti_csv for a .csv file, dkf_csv for a "
      "folder with imu.csv, else kitti_oxts, with the readers' default options).");
}

}  // namespace dkf::python
