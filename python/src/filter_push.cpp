// The push API: dkf.Filter wraps the streaming filter::Filter, so that a script feeds IMU records
// and GNSS fixes as they arrive (a live receiver, a replay, a branch for a what-if) instead of
// handing a whole data set to run_ekf. The records are used as given: the batch run's preparation
// stage (time screening, gyro re-timing, dropping a resampler's interpolated runs) is not applied,
// so bad input is refused here with the argument and value named.
#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "common/error.hpp"
#include "common/rotation.hpp"
#include "common/units.hpp"
#include "eval/reference_track.hpp"
#include "filter/filter.hpp"
#include "filter/time_screen.hpp"
#include "io/model/motion_model_file.hpp"
#include "motion/learned_source.hpp"
#include "push_epoch.hpp"

namespace dkf::python {

namespace {

using units::kDegToRad;
using PushInput = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string push_shape_text(const PushInput& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// A 3-vector argument: exactly 3 finite values, else an InputError naming `where` and `arg`.
Eigen::Vector3d vec3(const PushInput& a, const char* where, const char* arg) {
  if (a.ndim() != 1 || a.shape(0) != 3)
    throw InputError(
        fmt::format("{}: {}: expected 3 values, got shape {}", where, arg, push_shape_text(a)));
  const double* d = a.data();
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(d[k]))
      throw InputError(fmt::format("{}: {}[{}]: not finite ({})", where, arg, k, d[k]));
  return {d[0], d[1], d[2]};
}

void check_finite(double v, const char* where, const char* arg) {
  if (!std::isfinite(v)) throw InputError(fmt::format("{}: {}: not finite ({})", where, arg, v));
}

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
        where, push_shape_text(g)));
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
    f.t_s = r[0];
    f.lat_rad = r[1] * kDegToRad;
    f.lon_rad = r[2] * kDegToRad;
    f.h_m = r[3];
    if (cols >= 7) {
      f.sigma_ned_m = Eigen::Vector3d(r[4], r[5], r[6]);
      if (!(f.sigma_ned_m.minCoeff() > 0.0))
        throw InputError(fmt::format(
            "{}: gnss: row {}: position sigmas (columns 4-6) must be positive", where, i));
    }
    if (cols == 13) {
      f.v_n = Eigen::Vector3d(r[7], r[8], r[9]);
      f.sigma_v_mps = Eigen::Vector3d(r[10], r[11], r[12]);
      if (f.sigma_v_mps.minCoeff() < 0.0)
        throw InputError(fmt::format(
            "{}: gnss: row {}: velocity sigmas (columns 10-12) must not be negative (0: none)",
            where, i));
    }
    if (i > 0 && f.t_s < out[i - 1].t_s)
      throw InputError(
          fmt::format("{}: gnss: row {}: time {} s is before the previous row's {} s "
                      "(fixes must be in time order)",
                      where, i, f.t_s, out[i - 1].t_s));
  }
  return out;
}

/// A motion model file's learned measurements, as dkf ekf and dkf stream use them.
struct MotionPlugin {
  std::shared_ptr<const motion::MotionModel> model;
  motion::MotionUse use;
  std::string path;
};

/// dkf.Filter: the streaming filter plus the time checks that name the Python argument.
class PushFilter {
 public:
  PushFilter(const NavState& initial, const filter::FilterOptions& opt, std::string source,
             const std::optional<MotionPlugin>& motion, bool rate_checked)
      : f_(initial, opt), source_(std::move(source)) {
    if (!motion) return;
    f_.set_motion_source(std::make_unique<motion::LearnedMotion>(*motion->model, motion->use));
    if (!rate_checked) unchecked_model_ = motion;
  }

  const filter::EpochRecord& feed_imu(const ImuSample& s, const char* where) {
    check_imu_time(s.t_s, where, "t_s");
    precheck_kind(s.kind, where);
    kind_ = s.kind;
    if (unchecked_model_) check_model_rate(s.t_s);
    return f_.feed(s);
  }

  void feed_gnss(const GnssFix& fix, const char* where, const char* arg) {
    check_gnss_time(fix.t_s, where, arg);
    f_.feed(fix);
    last_fix_t_ = fix.t_s;
  }

  void check_imu_time(double t_s, const char* where, const std::string& arg) const {
    check_finite(t_s, where, arg.c_str());
    if (start_t_s_ && t_s < *start_t_s_ - 1e-9)
      throw InputError(fmt::format(
          "{}: {}: {} s is before the data set's alignment at {} s, where the filter starts "
          "(Filter.start_t_s; run_ekf drops the records before it too)",
          where, arg, t_s, *start_t_s_));
    if (const auto last = f_.last_imu_time(); last && !(t_s > *last))
      throw InputError(fmt::format(
          "{}: {}: {} s is not after the previous IMU record's {} s (IMU records must be strictly "
          "increasing in time)",
          where, arg, t_s, *last));
  }
  void check_gnss_time(double t_s, const char* where, const std::string& arg) const {
    check_finite(t_s, where, arg.c_str());
    if (last_fix_t_ && t_s < *last_fix_t_)
      throw InputError(
          fmt::format("{}: {}: {} s is before the previous fix's {} s (fixes must be in time "
                      "order)",
                      where, arg, t_s, *last_fix_t_));
  }

  /// The check feed_imu will make, made on records about to be fed (so that a whole array is
  /// refused before any of it is fed).
  void precheck_model_rate(const std::vector<ImuSample>& next) const {
    if (!unchecked_model_) return;
    std::vector<double> d = dts_;
    std::optional<double> last = f_.last_imu_time();
    for (const ImuSample& s : next) {
      if (d.size() >= 50) break;
      if (last) d.push_back(s.t_s - *last);
      last = s.t_s;
    }
    if (d.size() >= 50) check_rate_of(d);
  }
  void precheck_kind(ImuSample::Kind k, const char* where) const {
    if (kind_ && *kind_ != k)
      throw InputError(fmt::format(
          "{}: this filter was fed {} records so far (feed_imu takes rates, feed_imu_increment "
          "increments; kind= of feed_imu_array): one filter takes one kind",
          where, *kind_ == ImuSample::Kind::kRate ? "rate" : "increment"));
  }

  void set_start(double t_s) { start_t_s_ = t_s; }
  std::optional<double> start_t_s() const { return start_t_s_; }
  filter::Filter& filter() { return f_; }
  const filter::Filter& filter() const { return f_; }
  const std::string& source() const { return source_; }

 private:
  /// The model's rate is checked once the records have shown theirs (the median of the first 50
  /// intervals), as dkf stream checks it; a wrong rate refuses this record and every later one.
  void check_model_rate(double t_s) {
    if (const auto last = f_.last_imu_time(); last && dts_.size() < 50) dts_.push_back(t_s - *last);
    if (dts_.size() < 50) return;
    check_rate_of(dts_);
    unchecked_model_.reset();
    dts_.clear();
  }
  void check_rate_of(std::vector<double> d) const {
    std::nth_element(d.begin(), d.begin() + 25, d.end());
    unchecked_model_->model->check_rate(1.0 / d[25], unchecked_model_->path, "the IMU input");
  }

  filter::Filter f_;
  std::string source_;
  std::optional<double> last_fix_t_;
  std::optional<double> start_t_s_;  ///< an aligned data set's start (from_dataset)
  std::optional<ImuSample::Kind> kind_;
  std::optional<MotionPlugin> unchecked_model_;
  std::vector<double> dts_;
};

/// The filter options of a configuration and its learned motion measurements, as dkf ekf and dkf
/// stream take them: outages None keeps the configuration's (as run_ekf); motion_model (else the
/// configuration's motion: section) replaces the fixed constraint and scales the IMU error model
/// by the factors it carries. The record preparation's options are not the filter's.
struct PushSetup {
  filter::FilterOptions opt;
  std::optional<MotionPlugin> motion;
};

void warn(const std::string& text) {
  if (PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

PushSetup push_setup(const Config& c, const OutageList& outages,
                     const std::optional<std::filesystem::path>& motion_model) {
  PushSetup out;
  pipeline::Options opt = c.run.run;
  if (outages) opt.filter.outages.list = to_outages(*outages, "Filter: outages");
  if (opt.prepare.gyro_lag_s != 0.0)
    warn(
        fmt::format("dkf.Filter: the configuration's imu.gyro_lag_s ({} s) is not applied: the "
                    "push API feeds the records as given",
                    opt.prepare.gyro_lag_s));
  if (!c.run.experimental.nhc_frame.empty())
    warn("dkf.Filter: the configuration's experimental.nhc_frame is not applied (dkf ekf only)");
  std::optional<std::filesystem::path> path = motion_model;
  if (!path && c.run.motion) path = c.run.motion->model;
  if (path) {
    MotionPlugin m;
    m.path = path->string();
    m.model = std::make_shared<const motion::MotionModel>(io::read_motion_model(*path));
    m.model->filter_noise.apply(opt.filter);
    if (c.run.motion) {
      m.use = c.run.motion->use;
    } else {
      m.use.max_gap_s = opt.filter.max_imu_gap_s;
    }
    out.motion = std::move(m);
  }
  out.opt = opt.filter;
  return out;
}

PushFilter make_filter(const std::optional<Config>& cfg, double lat_deg, double lon_deg, double h_m,
                       const PushInput& v_ned_mps, const PushInput& rpy_deg,
                       const PushInput& bias_acc_mps2, const PushInput& bias_gyro_radps,
                       const OutageList& outages,
                       const std::optional<std::filesystem::path>& motion_model) {
  constexpr const char* kWhere = "Filter";
  check_finite(lat_deg, kWhere, "lat_deg");
  check_finite(lon_deg, kWhere, "lon_deg");
  check_finite(h_m, kWhere, "h_m");
  if (std::abs(lat_deg) > 90.0)
    throw InputError(fmt::format("Filter: lat_deg: {} is outside [-90, 90]", lat_deg));
  const Config c = cfg ? *cfg : default_config();
  NavState s;
  s.lat_rad = lat_deg * kDegToRad;
  s.lon_rad = lon_deg * kDegToRad;
  s.h_m = h_m;
  s.v_n = vec3(v_ned_mps, kWhere, "v_ned_mps");
  s.q_bn = Eigen::Quaterniond(dcm_from_euler(vec3(rpy_deg, kWhere, "rpy_deg") * kDegToRad));
  PushSetup setup = push_setup(c, outages, motion_model);
  setup.opt.ekf.initial_bias.b_acc_b = vec3(bias_acc_mps2, kWhere, "bias_acc_mps2");
  setup.opt.ekf.initial_bias.b_gyro_b = vec3(bias_gyro_radps, kWhere, "bias_gyro_radps");
  return PushFilter(s, setup.opt, c.run.source.string(), setup.motion, false);
}

/// As run_ekf starts: the data set's aligned initial state, else the reference at its first IMU
/// record; its initial bias; gaps sub-stepped at its median IMU interval.
PushFilter filter_from_dataset(const Dataset& ds, const std::optional<Config>& cfg,
                               const OutageList& outages,
                               const std::optional<std::filesystem::path>& motion_model) {
  if (ds.imu.empty()) throw InputError("Filter.from_dataset: " + ds.name + ": no IMU records");
  const Config c = cfg ? *cfg : default_config();
  NavState initial;
  if (ds.initial) {
    initial = *ds.initial;
  } else {
    if (!ds.reference_has_attitude)
      throw InputError("Filter.from_dataset: " + ds.name +
                       ": the reference has no attitude to start from; give the initial state "
                       "(dkf.Filter(config, lat_deg=..., ...))");
    const auto r0 = eval::ReferenceTrack(ds.reference).at(ds.imu.front().t_s);
    if (!r0)
      throw InputError("Filter.from_dataset: " + ds.name +
                       ": the reference does not cover the first IMU record");
    initial = *r0;
  }
  PushSetup setup = push_setup(c, outages, motion_model);
  setup.opt.ekf.initial_bias = ds.initial_bias;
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
  if (screener.report().median_dt_s > 0.0) setup.opt.gap_substep_s = screener.report().median_dt_s;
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
  PushFilter pf(initial, setup.opt, c.run.source.string(), setup.motion, true);
  if (ds.initial) pf.set_start(ds.initial->t_s);
  return pf;
}

py::dict feed_imu_array(PushFilter& pf, const PushInput& imu, const std::optional<PushInput>& gnss,
                        const std::string& kind) {
  constexpr const char* kWhere = "Filter.feed_imu_array";
  const ImuSample::Kind k = imu_kind_of(kind, kWhere);
  if (imu.ndim() != 2 || imu.shape(1) != 7)
    throw InputError(fmt::format(
        "{}: imu: expected an N x 7 array (t_s, gyro xyz, accel xyz; body FRD), got shape {}",
        kWhere, push_shape_text(imu)));
  const auto n = static_cast<std::size_t>(imu.shape(0));
  std::vector<ImuSample> samples(n);
  // Everything checked before the first record is fed, so that bad input leaves the filter as it
  // was.
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = imu.data() + i * 7;
    for (std::size_t j = 0; j < 7; ++j)
      if (!std::isfinite(r[j]))
        throw InputError(
            fmt::format("{}: imu: row {}, column {}: not finite ({})", kWhere, i, j, r[j]));
    ImuSample& s = samples[i];
    s.t_s = r[0];
    s.kind = k;
    s.gyro_b = Eigen::Vector3d(r[1], r[2], r[3]);
    s.accel_b = Eigen::Vector3d(r[4], r[5], r[6]);
    if (i == 0)
      pf.check_imu_time(s.t_s, kWhere, "imu[0, 0]");
    else if (!(s.t_s > samples[i - 1].t_s))
      throw InputError(fmt::format(
          "{}: imu: row {}: time {} s is not after the previous row's {} s (IMU records must be "
          "strictly increasing in time)",
          kWhere, i, s.t_s, samples[i - 1].t_s));
  }
  if (n > 0) pf.precheck_kind(k, kWhere);
  pf.precheck_model_rate(samples);
  std::vector<GnssFix> fixes;
  if (gnss && gnss->size() > 0) {
    fixes = fixes_of_table(*gnss, kWhere);
    pf.check_gnss_time(fixes.front().t_s, kWhere, "gnss[0, 0]");
  }
  EpochTable table(n);
  {
    py::gil_scoped_release nogil;
    std::size_t j = 0;
    const char* fix_arg = "gnss";
    for (std::size_t i = 0; i < n; ++i) {
      // The batch runner's rule: a fix is fed before the first record at or after its time.
      while (j < fixes.size() && fixes[j].t_s <= samples[i].t_s + filter::kFixTimeSlack_s)
        pf.feed_gnss(fixes[j++], kWhere, fix_arg);
      table.set(i, pf.feed_imu(samples[i], kWhere));
    }
    // Later fixes wait for the next call's records (as feed_gnss's would).
    while (j < fixes.size()) pf.feed_gnss(fixes[j++], kWhere, fix_arg);
  }
  return table.to_dict();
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
  const auto zero3 = std::vector<double>{0.0, 0.0, 0.0};
  py::class_<PushFilter>(
      m, "Filter",
      "The streaming 15-state error-state EKF (the engine of run_ekf and dkf ekf), fed one record "
      "at a time. Filter(config, lat_deg=, lon_deg=, h_m=, ...) starts from a given state; "
      "Filter.from_dataset(ds, config) starts as run_ekf does. feed_gnss queues a fix, applied at "
      "the first IMU epoch at or after its time; feed_imu closes an epoch and returns it. "
      "copy.copy(f) is an independent filter that continues exactly as f would (a branch). "
      "See docs/python.md, 'Push API'.")
      .def(py::init(&make_filter), py::arg("config") = py::none(), py::kw_only(),
           py::arg("lat_deg"), py::arg("lon_deg"), py::arg("h_m"), py::arg("v_ned_mps") = zero3,
           py::arg("rpy_deg") = zero3, py::arg("bias_acc_mps2") = zero3,
           py::arg("bias_gyro_radps") = zero3, py::arg("outages") = py::none(),
           py::arg("motion_model") = py::none(),
           "config: a RunConfig (default RunConfig()): its filter: and imu: sections give the "
           "options. The initial state: position (deg, deg, m ellipsoidal), velocity NED (m/s), "
           "roll/pitch/yaw of the body FRD in NED (deg), bias estimates (body). outages: "
           "[(start_s, length_s), ...] of simulated GNSS outages, replacing the configuration's "
           "(None: the configuration's). motion_model: a motion model file (dkf motion train) "
           "whose learned measurements replace the fixed constraint (default: the "
           "configuration's motion: section, as dkf ekf and dkf stream), its rate checked on "
           "the first 50 IMU intervals.")
      .def_static(
          "from_dataset", &filter_from_dataset, py::arg("dataset"), py::arg("config") = py::none(),
          py::kw_only(), py::arg("outages") = py::none(), py::arg("motion_model") = py::none(),
          "A filter that starts as run_ekf(dataset, config) does: from the data set's "
          "aligned state, else its reference at the first IMU record, with its initial "
          "bias, and data gaps sub-stepped at the median interval of its screened IMU "
          "records (screen_imu); motion_model as for Filter(), its rate checked against the "
          "data set's (as run_ekf's motion_model). Nothing is fed.")
      .def(
          "feed_imu",
          [](PushFilter& pf, double t_s, const PushInput& gyro_radps, const PushInput& accel_mps2) {
            constexpr const char* kWhere = "Filter.feed_imu";
            ImuSample s;
            s.t_s = t_s;
            s.kind = ImuSample::Kind::kRate;
            s.gyro_b = vec3(gyro_radps, kWhere, "gyro_radps");
            s.accel_b = vec3(accel_mps2, kWhere, "accel_mps2");
            return Epoch{pf.feed_imu(s, kWhere)};
          },
          py::arg("t_s"), py::arg("gyro_radps"), py::arg("accel_mps2"),
          "One IMU record of rates (body FRD: angular rate rad/s, specific force m/s^2) at t_s, "
          "strictly after the previous record; returns the Epoch it closes. Raises "
          "dkf.InputError naming the argument (shape, NaN, time not increasing) and "
          "dkf.NumericalError if the solution stops being finite.")
      .def(
          "feed_imu_increment",
          [](PushFilter& pf, double t_s, const PushInput& dtheta_rad, const PushInput& dv_mps) {
            constexpr const char* kWhere = "Filter.feed_imu_increment";
            ImuSample s;
            s.t_s = t_s;
            s.kind = ImuSample::Kind::kIncrement;
            s.gyro_b = vec3(dtheta_rad, kWhere, "dtheta_rad");
            s.accel_b = vec3(dv_mps, kWhere, "dv_mps");
            return Epoch{pf.feed_imu(s, kWhere)};
          },
          py::arg("t_s"), py::arg("dtheta_rad"), py::arg("dv_mps"),
          "One IMU record of increments over the interval ending at t_s (body FRD: angle rad, "
          "velocity m/s), as a logging INS gives them; otherwise as feed_imu.")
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
          "Queues a GNSS position fix of the antenna (geodetic WGS-84, sigma per NED axis in m; "
          "optionally a velocity NED with its sigmas, used when the configuration's "
          "gnss_velocity is on). Fixes in time order; applied at the first IMU epoch at or after "
          "t_s (within the configuration's gnss_time_tolerance_s; an older one is counted in "
          "stats['gnss_stale']).")
      .def("feed_imu_array", &feed_imu_array, py::arg("imu"), py::arg("gnss") = py::none(),
           py::kw_only(), py::arg("kind") = "rate",
           "Feeds many records at once: imu N x 7 (Dataset.imu's layout: t_s, gyro xyz, accel "
           "xyz; kind 'rate' or 'increment'), gnss (optional) in Dataset.gnss's layout (4, 7 or "
           "13 columns), each fix fed before the first IMU record at or after its time (the batch "
           "run's rule; later ones wait for the next records). Returns a dict of arrays, one row "
           "per record, named as EkfResult's: t_s, lat_deg, lon_deg, h_m, v_ned_mps, rpy_deg, "
           "bias_acc_mps2, bias_gyro_radps, sigma, nis, gnss_innovation_m, "
           "gnss_innovation_sigma_m, gnss_due, gnss_used, gnss_rejected, in_outage. The input is "
           "checked before the first record is fed. Releases the GIL.")
      .def_property_readonly(
          "last",
          [](const PushFilter& pf) -> py::object {
            if (!pf.filter().last_imu_time()) return py::none();
            return py::cast(Epoch{pf.filter().last()});
          },
          "The last closed Epoch (None before the first IMU record).")
      .def_property_readonly(
          "last_imu_t_s", [](const PushFilter& pf) { return pf.filter().last_imu_time(); },
          "Time of the last IMU record fed (None before the first).")
      .def_property_readonly(
          "start_t_s", [](const PushFilter& pf) { return pf.start_t_s(); },
          "from_dataset on an aligned data set: the alignment's time, before which no record is "
          "taken (as run_ekf drops them: feed imu[imu[:, 0] >= f.start_t_s - 1e-9]); else None.")
      .def_property_readonly(
          "pending_fixes", [](const PushFilter& pf) { return pf.filter().pending_fixes(); },
          "Fixes queued for a later epoch.")
      .def_property_readonly(
          "stats", [](const PushFilter& pf) { return stats_dict(pf.filter().stats()); },
          "Counts so far: epochs, GNSS due/used/rejected/reacquired/downweighted/hidden/stale, "
          "motion updates, data gaps [(t_s, length_s), ...].")
      .def_property_readonly(
          "covariance",
          [](const PushFilter& pf) {
            const auto& P = pf.filter().ekf().covariance();
            auto a = new_table(15, 15);
            for (int i = 0; i < 15; ++i)
              for (int j = 0; j < 15; ++j) a.mutable_data()[i * 15 + j] = P(i, j);
            return a;
          },
          "15 x 15 error-state covariance now (EkfResult's state order).")
      .def(
          "copy", [](const PushFilter& pf) { return PushFilter(pf); },
          "An independent filter in the same state (as copy.copy).")
      .def("__copy__", [](const PushFilter& pf) { return PushFilter(pf); })
      .def("__deepcopy__", [](const PushFilter& pf, py::dict) { return PushFilter(pf); })
      .def("__repr__", [](const PushFilter& pf) {
        const auto t = pf.filter().last_imu_time();
        return fmt::format("<dkf.Filter {} epochs{}, config '{}'>", pf.filter().stats().epochs,
                           t ? fmt::format(", last IMU record at {} s", *t) : std::string(),
                           pf.source().empty() ? "defaults" : pf.source());
      });
}

}  // namespace dkf::python
