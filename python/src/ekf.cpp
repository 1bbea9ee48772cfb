// The EKF run (pipeline::run_in_memory, what `dkf ekf` and `dkf run` call) and its result as NumPy
// arrays.
#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <limits>

#include "app/motion/motion_factory.hpp"
#include "bindings.hpp"
#include "common/units.hpp"
#include "io/results/results_writer.hpp"
#include "motion/adaptive_source.hpp"
#include "motion/learned_source.hpp"
#include "pipeline/job.hpp"

namespace dkf::python {

namespace {

using units::kRadToDeg;

/// The converted result. The arrays are built once, when the run ends, so that attribute access
/// in a notebook loop costs nothing; the library's result is kept for summary() and write().
struct EkfResult {
  std::string dataset, filter_name, config_file;
  std::shared_ptr<const pipeline::JobResult> job;
  py::object t_s, lat_deg, lon_deg, h_m, v_ned_mps, rpy_deg, bias_acc_mps2, bias_gyro_radps, sigma,
      nis, gnss_due, gnss_used, gnss_rejected, in_outage, model_prior;
  py::object error_valid, pos_error_ned_m, vel_error_ned_mps, att_error_deg;
  double rmse_horiz_with_gnss_m = 0.0, rmse_3d_with_gnss_m = 0.0, run_seconds = 0.0;
  py::list outages, study, study_summary;
  py::dict stats;
  py::object odometry = py::none();

  io::RunDescription description() const {
    io::RunDescription d;
    d.dataset = dataset;
    d.config_file = config_file;
    d.command_line = "python: dkf." + std::string(filter_name == "EKF" ? "run_ekf" : "run_deep");
    d.filter_name = filter_name;
    return d;
  }
};

py::array_t<bool> flags(const std::vector<filter::EpochRecord>& recs,
                        bool filter::EpochRecord::*f) {
  py::array_t<bool> a(static_cast<py::ssize_t>(recs.size()));
  bool* d = a.mutable_data();
  for (std::size_t i = 0; i < recs.size(); ++i) d[i] = recs[i].*f;
  return a;
}

py::dict outage_dict(const filter::Outage& w, double horiz_end_m, double err3d_end_m,
                     double rmse_horiz_m) {
  py::dict d;
  d["start_s"] = w.start_s;
  d["length_s"] = w.length_s;
  d["horiz_end_m"] = horiz_end_m;
  d["err3d_end_m"] = err3d_end_m;
  d["rmse_horiz_m"] = rmse_horiz_m;
  return d;
}

py::array_t<double> vector_array(const std::vector<double>& v) {
  auto a = new_column(v.size());
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

EkfResult convert(const pipeline::JobResult& r) {
  EkfResult out;
  const auto& recs = r.records;
  const std::size_t n = recs.size();
  auto t = new_column(n), lat = new_column(n), lon = new_column(n), h = new_column(n),
       nis = new_column(n);
  auto v = new_table(n, 3), rpy = new_table(n, 3), ba = new_table(n, 3), bg = new_table(n, 3),
       sig = new_table(n, 15);
  auto ep = new_table(n, 3), ev = new_table(n, 3), ea = new_table(n, 3);
  py::array_t<bool> valid(static_cast<py::ssize_t>(n));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const filter::EpochRecord& rec = recs[i];
    t.mutable_data()[i] = rec.t_s;
    lat.mutable_data()[i] = rec.nav.lat_rad * kRadToDeg;
    lon.mutable_data()[i] = rec.nav.lon_rad * kRadToDeg;
    h.mutable_data()[i] = rec.nav.h_m;
    nis.mutable_data()[i] = rec.nis;
    put(v.mutable_data(), 3, i, 0, rec.nav.v_n);
    put(rpy.mutable_data(), 3, i, 0, rec.nav.rpy() * kRadToDeg);
    put(ba.mutable_data(), 3, i, 0, rec.bias.b_acc_b);
    put(bg.mutable_data(), 3, i, 0, rec.bias.b_gyro_b);
    put(sig.mutable_data(), 15, i, 0, rec.sigma);
    // Epochs the reference does not cover get NaN, so that NumPy's nan-aware reductions skip them.
    const bool ok = i < r.errors.size() && r.errors[i].valid;
    valid.mutable_data()[i] = ok;
    put(ep.mutable_data(), 3, i, 0, ok ? r.errors[i].pos_ned_m : Eigen::Vector3d::Constant(nan));
    put(ev.mutable_data(), 3, i, 0, ok ? r.errors[i].vel_ned_mps : Eigen::Vector3d::Constant(nan));
    put(ea.mutable_data(), 3, i, 0,
        ok ? Eigen::Vector3d(r.errors[i].att_rad * kRadToDeg) : Eigen::Vector3d::Constant(nan));
  }
  out.t_s = t, out.lat_deg = lat, out.lon_deg = lon, out.h_m = h, out.nis = nis;
  out.v_ned_mps = v, out.rpy_deg = rpy, out.bias_acc_mps2 = ba, out.bias_gyro_radps = bg;
  out.sigma = sig;
  out.gnss_due = flags(recs, &filter::EpochRecord::gnss_due);
  out.gnss_used = flags(recs, &filter::EpochRecord::gnss_used);
  out.gnss_rejected = flags(recs, &filter::EpochRecord::gnss_rejected);
  out.in_outage = flags(recs, &filter::EpochRecord::in_outage);
  out.model_prior = flags(recs, &filter::EpochRecord::model_prior);
  out.error_valid = valid, out.pos_error_ned_m = ep, out.vel_error_ned_mps = ev;
  out.att_error_deg = ea;
  out.rmse_horiz_with_gnss_m = r.rmse_horiz_with_gnss_m;
  out.rmse_3d_with_gnss_m = r.rmse_3d_with_gnss_m;
  out.run_seconds = r.run_seconds;

  for (const auto& w : r.configured_outages)
    out.outages.append(outage_dict(w.window, w.horiz_end_m, w.err3d_end_m, w.rmse_horiz_m));
  for (const auto& s : r.study) {
    py::dict d = outage_dict(s.window, s.horiz_end_m, s.err3d_end_m, s.rmse_horiz_m);
    d["t_since_start_s"] = vector_array(s.t_since_start_s);
    d["horiz_m"] = vector_array(s.horiz_m);
    out.study.append(d);
  }
  for (const auto& s : r.study_summary) {
    py::dict d;
    d["length_s"] = s.length_s;
    d["count"] = s.count;
    d["median_m"] = s.median_m;
    d["mean_m"] = s.mean_m;
    d["p95_m"] = s.p95_m;
    d["max_m"] = s.max_m;
    out.study_summary.append(d);
  }

  const filter::RunStats& st = r.stats;
  out.stats["epochs"] = st.epochs;
  out.stats["gnss_due"] = st.gnss_due;
  out.stats["gnss_used"] = st.gnss_used;
  out.stats["gnss_rejected"] = st.gnss_rejected;
  out.stats["gnss_hidden"] = st.gnss_hidden;
  out.stats["gnss_stale"] = st.gnss_stale;
  py::list gaps;
  for (const auto& g : st.gaps) gaps.append(py::make_tuple(g.t_s, g.length_s));
  out.stats["gaps"] = gaps;
  const filter::TimeReport& tr = r.time_report;
  py::dict imu;
  imu["input_records"] = tr.input_records;
  imu["kept_records"] = tr.kept_records;
  imu["backward"] = tr.backward;
  imu["duplicate"] = tr.duplicate;
  imu["gaps"] = tr.gaps;
  imu["synthetic"] = tr.synthetic;
  imu["longest_gap_s"] = tr.longest_gap_s;
  imu["median_dt_s"] = tr.median_dt_s;
  out.stats["imu_screening"] = imu;
  out.stats["run_seconds"] = r.run_seconds;
  out.stats["motion_updates"] = st.motion_updates;
  out.stats["motion_silent"] = st.motion_silent;
  if (r.odometry) {
    const eval::OdometryResult& o = r.odometry->result;
    py::dict d;
    d["t_rel_pct"] = o.t_rel_pct;
    d["r_rel_deg_per_100m"] = o.r_rel_deg_per_100m;
    d["path_length_m"] = o.path_length_m;
    d["segments"] = o.segments;
    out.odometry = d;
  }
  return out;
}

}  // namespace

py::object run_filter(const std::shared_ptr<const Dataset>& ds, const Config& cfg,
                      const OutageList& outages, std::optional<bool> study,
                      const StepFactory& make_step, const std::string& filter_name,
                      const MotionFactory& make_motion, bool imu_only) {
  pipeline::Options opt = cfg.run.run;
  if (imu_only) opt.imu_only = true;
  if (outages) opt.filter.outages.list = to_outages(*outages, "outages");
  eval::StudyPlan plan = cfg.run.study;
  plan.enabled = study.value_or(plan.enabled);
  auto job = std::make_shared<pipeline::JobResult>();
  {
    py::gil_scoped_release nogil;
    *job = pipeline::run_in_memory(*ds, opt, plan, make_step, make_motion);
  }
  EkfResult out = convert(*job);
  out.dataset = ds->name;
  out.filter_name = filter_name;
  out.config_file = cfg.run.source.string();
  out.job = std::move(job);
  return py::cast(std::move(out));
}

void init_ekf(py::module_& m) {
  py::class_<EkfResult>(
      m, "EkfResult",
      "A filter run: per-epoch arrays (one row per screened IMU epoch), errors against the "
      "reference, the configured outages and the outage study. Error state order of sigma: "
      "position NED (m), velocity NED (m/s), attitude (rad), accelerometer bias (m/s^2), gyro bias "
      "(rad/s).")
      .def_readonly("dataset", &EkfResult::dataset)
      .def_readonly("filter_name", &EkfResult::filter_name, "'EKF' or 'deep EKF'")
      .def_readonly("t_s", &EkfResult::t_s, "N: epoch times, s")
      .def_readonly("lat_deg", &EkfResult::lat_deg, "N: latitude, deg")
      .def_readonly("lon_deg", &EkfResult::lon_deg, "N: longitude, deg")
      .def_readonly("h_m", &EkfResult::h_m, "N: ellipsoidal height, m")
      .def_readonly("v_ned_mps", &EkfResult::v_ned_mps, "N x 3: velocity NED, m/s")
      .def_readonly("rpy_deg", &EkfResult::rpy_deg, "N x 3: roll, pitch, yaw, deg")
      .def_readonly("bias_acc_mps2", &EkfResult::bias_acc_mps2,
                    "N x 3: accelerometer bias estimate (body), m/s^2")
      .def_readonly("bias_gyro_radps", &EkfResult::bias_gyro_radps,
                    "N x 3: gyro bias estimate (body), rad/s")
      .def_readonly("sigma", &EkfResult::sigma,
                    "N x 15: standard deviations of the error states (see the class doc)")
      .def_readonly("nis", &EkfResult::nis, "N: normalised innovation squared (0 without update)")
      .def_readonly("gnss_due", &EkfResult::gnss_due, "N bool: a fix belongs to the epoch")
      .def_readonly("gnss_used", &EkfResult::gnss_used, "N bool: ... and the update used it")
      .def_readonly("gnss_rejected", &EkfResult::gnss_rejected, "N bool: ... the gate rejected it")
      .def_readonly("in_outage", &EkfResult::in_outage, "N bool: a simulated outage hid it")
      .def_readonly("model_prior", &EkfResult::model_prior,
                    "N bool: the learned modelling step gave the prior (deep EKF)")
      .def_readonly("error_valid", &EkfResult::error_valid,
                    "N bool: the reference covers the epoch (errors are NaN where not)")
      .def_readonly("pos_error_ned_m", &EkfResult::pos_error_ned_m,
                    "N x 3: position error NED (estimate minus reference), m")
      .def_readonly("vel_error_ned_mps", &EkfResult::vel_error_ned_mps,
                    "N x 3: velocity error NED, m/s")
      .def_readonly("att_error_deg", &EkfResult::att_error_deg, "N x 3: attitude error, deg")
      .def_readonly("rmse_horiz_with_gnss_m", &EkfResult::rmse_horiz_with_gnss_m,
                    "horizontal RMS error outside the configured outages, m")
      .def_readonly("rmse_3d_with_gnss_m", &EkfResult::rmse_3d_with_gnss_m)
      .def_readonly("run_seconds", &EkfResult::run_seconds, "wall time of the main run, s")
      .def_readonly("outages", &EkfResult::outages,
                    "the configured outages: [{start_s, length_s, horiz_end_m, err3d_end_m, "
                    "rmse_horiz_m}, ...]")
      .def_readonly("study", &EkfResult::study,
                    "the outage study: the same keys plus t_since_start_s and horiz_m (error "
                    "curve inside the outage)")
      .def_readonly("study_summary", &EkfResult::study_summary,
                    "per outage length: [{length_s, count, median_m, mean_m, p95_m, max_m}, ...] "
                    "of the horizontal error at the outage end")
      .def_readonly("odometry", &EkfResult::odometry,
                    "the KITTI odometry relative error against the reference (docs/odometry.md): "
                    "{t_rel_pct, r_rel_deg_per_100m, path_length_m, segments}; None when the "
                    "reference has no attitude")
      .def_readonly("stats", &EkfResult::stats,
                    "counts of the run (epochs, GNSS due/used/rejected/hidden/stale, gaps) and "
                    "the IMU time screening")
      .def(
          "summary", [](const EkfResult& r) { return io::summary_text(*r.job, r.description()); },
          "The summary the CLI prints (and writes as summary.md).")
      .def(
          "write",
          [](const EkfResult& r, const std::filesystem::path& dir) {
            py::gil_scoped_release nogil;
            io::write_results(dir, *r.job, r.description());
          },
          py::arg("dir"),
          "Writes the CLI's results folder (solution.csv, errors.csv, summary.json, ...; "
          "docs/formats.md); dkf plot RESULTS_DIR draws its figures.")
      .def("__len__", [](const EkfResult& r) { return r.job->records.size(); })
      .def("__repr__", [](const EkfResult& r) {
        return fmt::format(
            "<dkf.EkfResult {} on '{}': {} epochs, horizontal RMSE with GNSS {:.3f} m>",
            r.filter_name, r.dataset, r.job->records.size(), r.rmse_horiz_with_gnss_m);
      });

  m.def(
      "run_ekf",
      [](const std::shared_ptr<const Dataset>& ds, const std::optional<Config>& cfg,
         const OutageList& outages, std::optional<bool> study,
         const std::optional<std::filesystem::path>& motion_model, bool imu_only) {
        Config c = cfg ? *cfg : default_config();
        MotionFactory make_motion;
        // The motion_model argument, or else the configuration's motion: section (as dkf ekf
        // reads it: --motion-model over motion.model).
        if (motion_model || c.run.motion) {
          motion::MotionUse use = c.run.motion ? c.run.motion->use : motion::MotionUse{};
          if (!c.run.motion) use.max_gap_s = c.run.run.filter.max_imu_gap_s;
          motion::FilterNoiseCalibration noise;
          make_motion =
              app::learned_motion_factory(motion_model ? *motion_model : c.run.motion->model, use,
                                          pipeline::imu_rate_hz(*ds), ds->name, &noise);
          // As dkf ekf: the IMU error model's factors the model carries (identity unless tuned).
          noise.apply(c.run.run.filter);
        }
        // motion_adapt: in the configuration: the online adaptation wraps whichever source runs.
        make_motion = motion::with_adaptation(make_motion, c.run.motion_adapt,
                                              c.run.run.filter.nhc_sigma_mps);
        return run_filter(ds, c, outages, study, {}, "EKF", make_motion, imu_only);
      },
      py::arg("dataset"), py::arg("config") = py::none(), py::kw_only(),
      py::arg("outages") = py::none(), py::arg("study") = py::none(),
      py::arg("motion_model") = py::none(), py::arg("imu_only") = false,
      "Runs the 15-state error-state EKF over a data set (as `dkf ekf`), starting from the "
      "reference at the first IMU record.\n"
      "config: a RunConfig (default: RunConfig()). outages: [(start_s, length_s), ...] replaces "
      "the configuration's. study: run the outage study (default: the configuration's "
      "study_enabled). motion_model: a motion model file (dkf motion train / tune) whose learned "
      "measurements replace the fixed non-holonomic constraint, used as the configuration's "
      "motion: section says (all of them without one), and whose IMU error-model factors (dkf "
      "motion tune, experimental.tune_mode filter_noise) scale the configuration's. imu_only: use "
      "no GNSS fix (dead reckoning from the reference's first state; result.odometry holds "
      "t_rel). Returns an EkfResult. Raises dkf.InputError (ValueError) on bad input and "
      "dkf.NumericalError (RuntimeError) naming the epoch if the solution stops being finite.");
}

}  // namespace dkf::python
