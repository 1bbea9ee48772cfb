// The push API: dkf.Filter runs pipeline::LiveRun, the pipeline `dkf stream` runs, so that a script
// feeds IMU records and GNSS fixes as they arrive (a live receiver, a replay, a branch for a
// what-if) and gets what dkf stream gets: the preparation stage of dkf ekf (time screening, gyro
// lag, interpolated records), a given mounting and clock offset, the start from a given state or
// from an alignment on the GNSS track, late fixes applied at their own time. Bad input is refused
// here with the argument and value named.
#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "common/error.hpp"
#include "common/rotation.hpp"
#include "common/units.hpp"
#include "eval/reference_track.hpp"
#include "filter/filter.hpp"
#include "filter/time_screen.hpp"
#include "io/model/motion_model_file.hpp"
#include "motion/adaptive_source.hpp"
#include "motion/learned_source.hpp"
#include "pipeline/live_run.hpp"
#include "push_epoch.hpp"
#include "push_filter.hpp"

namespace dkf::python {

namespace {

using units::kDegToRad;
using PushInput = InputArray;

ImuSample::Kind imu_kind_of(const std::string& kind, const char* where) {
  if (kind == "rate") return ImuSample::Kind::kRate;
  if (kind == "increment") return ImuSample::Kind::kIncrement;
  throw InputError(fmt::format("{}: kind: '{}' is not one of rate, increment", where, kind));
}

/// The fixes of feed_imu_array's gnss argument (Dataset.from_arrays' layouts: 4, 7 or 13 columns).
std::vector<GnssFix> fixes_of_table(const PushInput& g, const char* where) {
  const bool ok = g.ndim() == 2 && (g.shape(1) == 4 || g.shape(1) == 7 || g.shape(1) == 13);
  if (!ok)
    throw InputError(fmt::format(
        "{}: gnss: expected an N x 4, 7 or 13 array (t_s, lat_deg, lon_deg, h_m[, sigma NED m[, v "
        "NED m/s, sigma v NED m/s]]), got shape {}",
        where, shape_text(g)));
  const auto rows = static_cast<std::size_t>(g.shape(0));
  const auto cols = static_cast<std::size_t>(g.shape(1));
  std::vector<GnssFix> out(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    const double* r = g.data() + i * cols;
    for (std::size_t j = 0; j < cols; ++j)
      if (!std::isfinite(r[j]))
        throw InputError(
            fmt::format("{}: gnss: row {}, column {}: not finite ({})", where, i, j, r[j]));
    if (std::abs(r[1]) > 90.0)
      throw InputError(
          fmt::format("{}: gnss: row {}: lat_deg {} is outside [-90, 90]", where, i, r[1]));
    GnssFix& f = out[i];
    f = fix_of_row(r, cols, i, where);
    if (i > 0 && f.t_s < out[i - 1].t_s)
      throw InputError(
          fmt::format("{}: gnss: row {}: time {} s is before the previous row's {} s "
                      "(fixes must be in time order)",
                      where, i, f.t_s, out[i - 1].t_s));
  }
  return out;
}

/// The pipeline options of a configuration and its learned motion measurements, as dkf stream
/// takes them: outages None keeps the configuration's (as run_ekf); motion_model (else the
/// configuration's motion: section) replaces the fixed constraint and scales the IMU error model by
/// the factors it carries; motion_adapt: wraps whichever source runs.
struct PushSetup {
  pipeline::Options opt;
  std::optional<MotionPlugin> motion;
  pipeline::MotionFactory make_motion;
};

void warn(const std::string& text) {
  if (PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

PushSetup push_setup(const Config& c, const OutageList& outages,
                     const std::optional<std::filesystem::path>& motion_model) {
  PushSetup out;
  out.opt = c.run.run;
  if (outages) out.opt.filter.outages.list = to_outages(*outages, "Filter: outages");
  if (!c.run.experimental.nhc_frame.empty())
    warn("dkf.Filter: the configuration's experimental.nhc_frame is not applied (dkf ekf only)");
  std::optional<std::filesystem::path> path = motion_model;
  if (!path && c.run.motion) path = c.run.motion->model;
  if (path) {
    MotionPlugin m;
    m.path = path->string();
    m.model = std::make_shared<const motion::MotionModel>(io::read_motion_model(*path));
    m.model->filter_noise.apply(out.opt.filter);
    if (c.run.motion) {
      m.use = c.run.motion->use;
    } else {
      m.use.max_gap_s = out.opt.filter.max_imu_gap_s;
    }
    out.make_motion = [model = m.model, use = m.use]() -> std::unique_ptr<filter::MotionSource> {
      return std::make_unique<motion::LearnedMotion>(*model, use);
    };
    out.motion = std::move(m);
  }
  out.make_motion =
      motion::with_adaptation(out.make_motion, c.run.motion_adapt, out.opt.filter.nhc_sigma_mps);
  return out;
}

double checked_fix_history(double s) {
  if (!std::isfinite(s) || s < 0.0 || s > 60.0)
    throw InputError(fmt::format(
        "Filter: fix_history_s: {} is not in [0, 60] s (0: no history, a late fix is stale)", s));
  return s;
}

PushFilter make_filter(const std::optional<Config>& cfg, std::optional<double> lat_deg,
                       std::optional<double> lon_deg, std::optional<double> h_m,
                       const std::optional<PushInput>& v_ned_mps,
                       const std::optional<PushInput>& rpy_deg,
                       const std::optional<PushInput>& bias_acc_mps2,
                       const std::optional<PushInput>& bias_gyro_radps, const OutageList& outages,
                       const std::optional<std::filesystem::path>& motion_model,
                       double fix_history_s) {
  constexpr const char* kWhere = "Filter";
  const Config c = cfg ? *cfg : default_config();
  const int position_args =
      int{lat_deg.has_value()} + int{lon_deg.has_value()} + int{h_m.has_value()};
  if (position_args != 0 && position_args != 3)
    throw InputError(
        "Filter: give lat_deg, lon_deg and h_m together (the initial state), or none of them (then "
        "the filter aligns on the GNSS track, as the configuration's align: section says)");
  const bool given = position_args == 3;
  if (!given) {
    const char* state_arg = v_ned_mps         ? "v_ned_mps"
                            : rpy_deg         ? "rpy_deg"
                            : bias_acc_mps2   ? "bias_acc_mps2"
                            : bias_gyro_radps ? "bias_gyro_radps"
                                              : nullptr;
    if (state_arg)
      throw InputError(fmt::format(
          "Filter: {} is part of an initial state, given without lat_deg, lon_deg and h_m: give "
          "the whole state, or none (the alignment on the GNSS track finds it)",
          state_arg));
    if (c.run.align.align == pipeline::PrepareOptions::Align::kReference)
      throw InputError(
          "Filter: no initial state (lat_deg, lon_deg, h_m) and the configuration's align.mode is "
          "reference, which starts from a reference a stream does not have: give the initial "
          "state, or align.mode: track (or auto)");
  }
  PushSetup setup = push_setup(c, outages, motion_model);
  PushFilter pf(setup.opt, c.run.align, checked_fix_history(fix_history_s), setup.make_motion,
                c.run.source.string(), setup.motion);
  if (!given) return pf;
  check_finite(*lat_deg, kWhere, "lat_deg");
  check_finite(*lon_deg, kWhere, "lon_deg");
  check_finite(*h_m, kWhere, "h_m");
  if (std::abs(*lat_deg) > 90.0)
    throw InputError(fmt::format("Filter: lat_deg: {} is outside [-90, 90]", *lat_deg));
  const auto vec_or_zero = [&](const std::optional<PushInput>& a,
                               const char* arg) -> Eigen::Vector3d {
    return a ? vec3(*a, kWhere, arg) : Eigen::Vector3d::Zero();
  };
  NavState s;
  s.lat_rad = *lat_deg * kDegToRad;
  s.lon_rad = *lon_deg * kDegToRad;
  s.h_m = *h_m;
  s.v_n = vec_or_zero(v_ned_mps, "v_ned_mps");
  s.q_bn = Eigen::Quaterniond(dcm_from_euler(vec_or_zero(rpy_deg, "rpy_deg") * kDegToRad));
  ImuBias bias;
  bias.b_acc_b = vec_or_zero(bias_acc_mps2, "bias_acc_mps2");
  bias.b_gyro_b = vec_or_zero(bias_gyro_radps, "bias_gyro_radps");
  pf.start_at(s, bias);
  return pf;
}

/// As run_ekf starts: the data set's aligned initial state, else the reference at its first IMU
/// record; its initial bias; gaps sub-stepped at its median IMU interval. The data set's records
/// are in the vehicle frame on the aligned clock already (load_dataset applied the align: section),
/// so the run applies no mounting or clock offset of its own.
PushFilter filter_from_dataset(const Dataset& ds, const std::optional<Config>& cfg,
                               const OutageList& outages,
                               const std::optional<std::filesystem::path>& motion_model,
                               double fix_history_s) {
  if (ds.imu.empty()) throw InputError("Filter.from_dataset: " + ds.name + ": no IMU records");
  const Config c = cfg ? *cfg : default_config();
  NavState initial;
  if (ds.initial) {
    initial = *ds.initial;
  } else {
    if (!ds.reference_has_attitude)
      throw InputError("Filter.from_dataset: " + ds.name +
                       ": the reference has no attitude to start from; give the initial state "
                       "(dkf.Filter(config, lat_deg=..., ...)) or let the filter align on the "
                       "GNSS track (dkf.Filter(config))");
    const auto r0 = eval::ReferenceTrack(ds.reference).at(ds.imu.front().t_s);
    if (!r0)
      throw InputError("Filter.from_dataset: " + ds.name +
                       ": the reference does not cover the first IMU record");
    initial = *r0;
  }
  PushSetup setup = push_setup(c, outages, motion_model);
  // The batch run's interval: the median of the records its screening keeps.
  filter::TimeScreener screener(c.run.run.filter.max_imu_gap_s,
                                c.run.run.prepare.drop_interpolated_imu ? 4 : 0);
  ImuSample kept;
  for (const ImuSample& s : ds.imu) {
    screener.push(s);
    while (screener.pop(kept)) {
    }
  }
  screener.finish();
  if (screener.report().median_dt_s > 0.0)
    setup.opt.filter.gap_substep_s = screener.report().median_dt_s;
  if (setup.motion) {
    // run_ekf's rate: the median of the increasing steps of the records as loaded.
    std::vector<double> dt;
    for (std::size_t i = 1; i < ds.imu.size(); ++i)
      if (ds.imu[i].t_s > ds.imu[i - 1].t_s) dt.push_back(ds.imu[i].t_s - ds.imu[i - 1].t_s);
    if (!dt.empty()) {
      std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2),
                       dt.end());
      setup.motion->model->check_rate(1.0 / dt[dt.size() / 2], setup.motion->path, ds.name);
    }
  }
  pipeline::PrepareOptions as_loaded;
  as_loaded.align = pipeline::PrepareOptions::Align::kReference;
  PushFilter pf(setup.opt, as_loaded, checked_fix_history(fix_history_s), setup.make_motion,
                c.run.source.string(), std::nullopt);
  pf.start_at(initial, ds.initial_bias);
  if (ds.initial) pf.set_start(ds.initial->t_s);
  return pf;
}

py::list epoch_list(const std::vector<filter::EpochRecord>& recs) {
  py::list out;
  for (const auto& r : recs) out.append(Epoch{r});
  return out;
}

/// feed_imu and feed_imu_increment: one record of this kind, the epochs it closed.
py::list feed_one(PushFilter& pf, ImuSample::Kind kind, double t_s, const PushInput& gyro,
                  const PushInput& accel, const char* where, const char* gyro_arg,
                  const char* accel_arg) {
  ImuSample s;
  s.t_s = t_s;
  s.kind = kind;
  s.gyro_b = vec3(gyro, where, gyro_arg);
  s.accel_b = vec3(accel, where, accel_arg);
  std::vector<filter::EpochRecord> closed;
  pf.feed_imu(s, where, closed);
  return epoch_list(closed);
}

py::dict epoch_table(const std::vector<filter::EpochRecord>& recs) {
  EpochTable table(recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) table.set(i, recs[i]);
  return table.to_dict();
}

py::dict feed_imu_array(PushFilter& pf, const PushInput& imu, const std::optional<PushInput>& gnss,
                        const std::string& kind, bool finish) {
  constexpr const char* kWhere = "Filter.feed_imu_array";
  const ImuSample::Kind k = imu_kind_of(kind, kWhere);
  // Everything checked before the first record is fed, so that bad input leaves the filter as it
  // was.
  const std::vector<ImuSample> samples =
      imu_records_of(imu, k, kWhere, "t_s, gyro xyz, accel xyz; body FRD");
  const std::size_t n = samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ImuSample& s = samples[i];
    pf.check_imu_time(s.t_s, kWhere, fmt::format("imu[{}, 0]", i));
  }
  if (n > 0) pf.precheck_kind(k, kWhere);
  pf.precheck_model_rate(samples);
  std::vector<GnssFix> fixes;
  if (gnss && gnss->size() > 0) {
    fixes = fixes_of_table(*gnss, kWhere);
    pf.check_gnss_time(fixes.front().t_s, kWhere, "gnss[0, 0]");
  }
  std::vector<filter::EpochRecord> closed;
  {
    py::gil_scoped_release nogil;
    std::size_t j = 0;
    const char* fix_arg = "gnss";
    for (std::size_t i = 0; i < n; ++i) {
      // The batch runner's rule: a fix is fed before the first record at or after its time (on the
      // fixes' clock: the record's time with the configured clock offset).
      const double t_gnss_clock_s = samples[i].t_s + pf.imu_offset_s();
      while (j < fixes.size() && fixes[j].t_s <= t_gnss_clock_s + filter::kFixTimeSlack_s)
        pf.feed_gnss(fixes[j++], kWhere, fix_arg);
      pf.feed_imu(samples[i], kWhere, closed);
    }
    // Later fixes wait for the next call's records (as feed_gnss's would).
    while (j < fixes.size()) pf.feed_gnss(fixes[j++], kWhere, fix_arg);
    if (finish) {
      const auto rest = pf.finish();
      closed.insert(closed.end(), rest.begin(), rest.end());
    }
  }
  return epoch_table(closed);
}

py::dict stats_dict(const filter::RunStats& st) {
  py::dict d;
  d["epochs"] = st.epochs;
  d["gnss_due"] = st.gnss_due;
  d["gnss_used"] = st.gnss_used;
  d["gnss_rejected"] = st.gnss_rejected;
  d["gnss_reacquired"] = st.gnss_reacquired;
  d["gnss_downweighted"] = st.gnss_downweighted;
  d["gnss_hidden"] = st.gnss_hidden;
  d["gnss_stale"] = st.gnss_stale;
  d["motion_updates"] = st.motion_updates;
  py::list gaps;
  for (const auto& g : st.gaps) gaps.append(py::make_tuple(g.t_s, g.length_s));
  d["gaps"] = gaps;
  return d;
}

}  // namespace

void init_filter_push(py::module_& m) {
  init_epoch(m);
  init_imu_screen(m);
  py::class_<PushFilter>(
      m, "Filter",
      "The filter of dkf stream (pipeline::LiveRun: the preparation stage of dkf ekf, the start, "
      "the 15-state error-state EKF with its plug-ins, late fixes applied at their time), fed one "
      "record at a time. Filter(config, lat_deg=, lon_deg=, h_m=, ...) starts from a given state; "
      "Filter(config) aligns on the GNSS track (Filter.started); Filter.from_dataset(ds, config) "
      "starts as run_ekf does. feed_imu returns the list of the epochs it closed; finish() "
      "closes the rest. copy.copy(f) is an independent filter that continues exactly as f would "
      "(a branch). See docs/python.md, 'Push API'.")
      .def(py::init(&make_filter), py::arg("config") = py::none(), py::kw_only(),
           py::arg("lat_deg") = py::none(), py::arg("lon_deg") = py::none(),
           py::arg("h_m") = py::none(), py::arg("v_ned_mps") = py::none(),
           py::arg("rpy_deg") = py::none(), py::arg("bias_acc_mps2") = py::none(),
           py::arg("bias_gyro_radps") = py::none(), py::arg("outages") = py::none(),
           py::arg("motion_model") = py::none(), py::arg("fix_history_s") = 1.0,
           "config: a RunConfig (default RunConfig()): its filter:, imu: and align: sections, as "
           "dkf stream takes them (a mounting or clock offset to be estimated is refused: give "
           "the values dkf ekf estimated). The initial state: position (deg, deg, m "
           "ellipsoidal), velocity NED (m/s), roll/pitch/yaw of the vehicle in NED (deg), bias "
           "estimates (body), zeros where not given; without lat_deg, lon_deg and h_m the filter "
           "aligns on the GNSS track. outages: [(start_s, length_s), ...] of simulated GNSS "
           "outages, replacing the configuration's (None: the configuration's). motion_model: a "
           "motion model file (dkf motion train) whose learned measurements replace the fixed "
           "constraint (default: the configuration's motion: section, as dkf stream), its rate "
           "checked on the first 50 IMU intervals. fix_history_s: a fix arriving up to this late "
           "(after IMU records past its time) is applied at its own time (dkf stream "
           "--fix-history).")
      .def_static(
          "from_dataset", &filter_from_dataset, py::arg("dataset"), py::arg("config") = py::none(),
          py::kw_only(), py::arg("outages") = py::none(), py::arg("motion_model") = py::none(),
          py::arg("fix_history_s") = 1.0,
          "A filter that starts as run_ekf(dataset, config) does: from the data set's "
          "aligned state, else its reference at the first IMU record, with its initial "
          "bias, and data gaps sub-stepped at the median interval of its screened IMU "
          "records (screen_imu). The data set's records are taken as loaded (load_dataset "
          "applied the align: section). motion_model as for Filter(), its rate checked against "
          "the data set's (as run_ekf's motion_model). Nothing is fed.")
      .def(
          "feed_imu",
          [](PushFilter& pf, double t_s, const PushInput& gyro_radps, const PushInput& accel_mps2) {
            return feed_one(pf, ImuSample::Kind::kRate, t_s, gyro_radps, accel_mps2,
                            "Filter.feed_imu", "gyro_radps", "accel_mps2");
          },
          py::arg("t_s"), py::arg("gyro_radps"), py::arg("accel_mps2"),
          "One IMU record of rates (angular rate rad/s, specific force m/s^2, in the IMU's "
          "frame) at t_s; returns the list of the Epochs it closed: usually one, none before "
          "the start or while the preparation holds records (the gyro lag, the screening), "
          "several at the start of an alignment. A backward or repeated time is dropped by the "
          "screening (Filter.time_report). Raises dkf.InputError naming the argument (shape, "
          "NaN) and dkf.NumericalError if the solution stops being finite.")
      .def(
          "feed_imu_increment",
          [](PushFilter& pf, double t_s, const PushInput& dtheta_rad, const PushInput& dv_mps) {
            return feed_one(pf, ImuSample::Kind::kIncrement, t_s, dtheta_rad, dv_mps,
                            "Filter.feed_imu_increment", "dtheta_rad", "dv_mps");
          },
          py::arg("t_s"), py::arg("dtheta_rad"), py::arg("dv_mps"),
          "One IMU record of increments over the interval ending at t_s (angle rad, velocity "
          "m/s), as a logging INS gives them; otherwise as feed_imu.")
      .def(
          "feed_gnss",
          [](PushFilter& pf, double t_s, double lat_deg, double lon_deg, double h_m,
             const PushInput& sigma_ned_m, const std::optional<PushInput>& v_ned_mps,
             const std::optional<PushInput>& sigma_v_ned_mps, int quality) {
            constexpr const char* kWhere = "Filter.feed_gnss";
            check_finite(lat_deg, kWhere, "lat_deg");
            check_finite(lon_deg, kWhere, "lon_deg");
            check_finite(h_m, kWhere, "h_m");
            if (std::abs(lat_deg) > 90.0)
              throw InputError(
                  fmt::format("{}: lat_deg: {} is outside [-90, 90]", kWhere, lat_deg));
            GnssFix f;
            f.t_s = t_s;
            f.lat_rad = lat_deg * kDegToRad;
            f.lon_rad = lon_deg * kDegToRad;
            f.h_m = h_m;
            f.sigma_ned_m = vec3(sigma_ned_m, kWhere, "sigma_ned_m");
            if (!(f.sigma_ned_m.minCoeff() > 0.0))
              throw InputError(fmt::format("{}: sigma_ned_m: must be positive, got [{}, {}, {}]",
                                           kWhere, f.sigma_ned_m[0], f.sigma_ned_m[1],
                                           f.sigma_ned_m[2]));
            if (v_ned_mps.has_value() != sigma_v_ned_mps.has_value())
              throw InputError(
                  fmt::format("{}: give both v_ned_mps and sigma_v_ned_mps, or neither", kWhere));
            if (v_ned_mps) {
              f.v_n = vec3(*v_ned_mps, kWhere, "v_ned_mps");
              f.sigma_v_mps = vec3(*sigma_v_ned_mps, kWhere, "sigma_v_ned_mps");
              if (!(f.sigma_v_mps.minCoeff() > 0.0))
                throw InputError(fmt::format("{}: sigma_v_ned_mps: must be positive", kWhere));
            }
            if (quality < 0 || quality > 7)
              throw InputError(fmt::format("{}: quality: {} is not in 0-7", kWhere, quality));
            f.quality = quality;
            pf.feed_gnss(f, kWhere, "t_s");
          },
          py::arg("t_s"), py::arg("lat_deg"), py::arg("lon_deg"), py::arg("h_m"),
          py::arg("sigma_ned_m"), py::kw_only(), py::arg("v_ned_mps") = py::none(),
          py::arg("sigma_v_ned_mps") = py::none(), py::arg("quality") = 0,
          "A GNSS position fix of the antenna (geodetic WGS-84, sigma per NED axis in m; "
          "optionally a velocity NED with its sigmas, used when the configuration's "
          "gnss_velocity is on). Fixes in time order; applied at the first IMU epoch at or after "
          "t_s, also when it comes late (after records past t_s, within fix_history_s: the "
          "filter is re-run from a copy kept before it; Filter.late_applied), else counted in "
          "Filter.late_dropped and not used.")
      .def("feed_imu_array", &feed_imu_array, py::arg("imu"), py::arg("gnss") = py::none(),
           py::kw_only(), py::arg("kind") = "rate", py::arg("finish") = false,
           "Feeds many records at once: imu N x 7 (Dataset.imu's layout: t_s, gyro xyz, accel "
           "xyz; kind 'rate' or 'increment'), gnss (optional) in Dataset.gnss's layout (4, 7 or "
           "13 columns), each fix fed before the first IMU record at or after its time (the batch "
           "run's rule; later ones wait for the next records). Returns a dict of arrays, one row "
           "per epoch closed by the call, named as EkfResult's: t_s, lat_deg, lon_deg, h_m, "
           "v_ned_mps, rpy_deg, bias_acc_mps2, bias_gyro_radps, sigma, nis, gnss_innovation_m, "
           "gnss_innovation_sigma_m, gnss_due, gnss_used, gnss_rejected, in_outage. finish: the "
           "input ends here (finish()), its last epochs included. The input is checked before "
           "the first record is fed. Releases the GIL.")
      .def(
          "finish", [](PushFilter& pf) { return epoch_list(pf.finish()); },
          "The end of the input: the records the preparation still holds (the screening's last "
          "few, the gyro lag's) are processed; returns the list of their Epochs. Raises "
          "dkf.InputError when the filter never started (no alignment). Nothing can be fed after "
          "it (copy first to go on).")
      .def_property_readonly(
          "started", [](const PushFilter& pf) { return pf.run().started(); },
          "Whether the filter runs: from construction with an initial state or from_dataset; "
          "after the alignment on the GNSS track otherwise (the epochs before it are not "
          "returned).")
      .def_property_readonly(
          "start_note", [](const PushFilter& pf) { return pf.run().start_note(); },
          "How the filter started (the given state, or the alignment found: its time, attitude, "
          "speed); empty before the start.")
      .def_property_readonly(
          "late_applied",
          [](const PushFilter& pf) -> std::size_t {
            return pf.run().started() ? pf.run().replay().late_applied() : 0;
          },
          "Fixes that came late and were applied at their own time.")
      .def_property_readonly(
          "late_dropped",
          [](const PushFilter& pf) -> std::size_t {
            return pf.run().started() ? pf.run().replay().late_dropped() : 0;
          },
          "Fixes that came more than fix_history_s late: not used.")
      .def_property_readonly(
          "fix_history_s", [](const PushFilter& pf) { return pf.fix_history_s(); },
          "How late a fix may come and still be applied at its time, s.")
      .def_property_readonly(
          "time_report",
          [](const PushFilter& pf) { return time_report_dict(pf.run().time_report()); },
          "The preparation's time screening so far, as screen_imu's report: input_records, "
          "kept_records, backward, duplicate, gaps, synthetic, longest_gap_s, median_dt_s.")
      .def_property_readonly(
          "last",
          [](const PushFilter& pf) -> py::object {
            if (!pf.run().started() || pf.run().filter().stats().epochs == 0) return py::none();
            return py::cast(Epoch{pf.run().filter().last()});
          },
          "The filter's latest Epoch (None before the first; after a late fix, the re-run one).")
      .def_property_readonly(
          "last_imu_t_s", [](const PushFilter& pf) { return pf.last_imu_t_s(); },
          "Time of the last IMU record fed, as given (None before the first).")
      .def_property_readonly(
          "start_t_s", [](const PushFilter& pf) { return pf.start_t_s(); },
          "from_dataset on an aligned data set: the alignment's time, before which no record is "
          "taken (as run_ekf drops them: feed imu[imu[:, 0] >= f.start_t_s - 1e-9]); else None.")
      .def_property_readonly(
          "pending_fixes",
          [](const PushFilter& pf) -> std::size_t {
            return pf.run().started() ? pf.run().filter().pending_fixes() : 0;
          },
          "Fixes queued in the filter for a later epoch (0 before the start).")
      .def_property_readonly(
          "stats",
          [](const PushFilter& pf) {
            return stats_dict(pf.run().started() ? pf.run().filter().stats() : filter::RunStats{});
          },
          "Counts so far: epochs, GNSS due/used/rejected/reacquired/downweighted/hidden/stale, "
          "motion updates, data gaps [(t_s, length_s), ...] (zeros before the start).")
      .def_property_readonly(
          "covariance",
          [](const PushFilter& pf) {
            const auto& P = pf.started_filter("Filter.covariance").ekf().covariance();
            auto a = new_table(15, 15);
            for (int i = 0; i < 15; ++i)
              for (int j = 0; j < 15; ++j) a.mutable_data()[i * 15 + j] = P(i, j);
            return a;
          },
          "15 x 15 error-state covariance now (EkfResult's state order); dkf.InputError before "
          "the start.")
      .def(
          "copy", [](const PushFilter& pf) { return PushFilter(pf); },
          "An independent filter in the same state (as copy.copy).")
      .def("__copy__", [](const PushFilter& pf) { return PushFilter(pf); })
      .def("__deepcopy__", [](const PushFilter& pf, py::dict) { return PushFilter(pf); })
      .def("__repr__", [](const PushFilter& pf) {
        const auto t = pf.last_imu_t_s();
        const std::size_t epochs = pf.run().started() ? pf.run().filter().stats().epochs : 0;
        return fmt::format("<dkf.Filter {}{} epochs{}, config '{}'>",
                           pf.run().started() ? "" : "not started, ", epochs,
                           t ? fmt::format(", last IMU record at {} s", *t) : std::string(),
                           pf.source().empty() ? "defaults" : pf.source());
      });
}

}  // namespace dkf::python
