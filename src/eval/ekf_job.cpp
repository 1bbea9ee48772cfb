#include "eval/ekf_job.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include "common/error.hpp"
#include "eval/statistics.hpp"
#include "ins/time_alignment.hpp"

namespace dkf::eval {

NavState initial_state(const Dataset& ds, const std::vector<ImuSample>& imu) {
  if (ds.initial) return *ds.initial;
  if (!ds.reference_has_attitude)
    throw InputError(ds.name +
                     ": the reference has no attitude to start the filter from: align on the "
                     "GNSS track (align.mode: track)");
  if (ds.reference.empty())
    throw InputError(ds.name + ": no reference solution to initialise the filter from");
  const ReferenceTrack ref(ds.reference);
  auto s = ref.at(imu.front().t_s);
  if (!s) throw InputError(ds.name + ": the reference does not cover the first IMU record");
  return *s;
}

double imu_rate_hz(const Dataset& ds) {
  std::vector<double> dt;
  dt.reserve(ds.imu.size());
  for (std::size_t i = 1; i < ds.imu.size(); ++i)
    if (ds.imu[i].t_s > ds.imu[i - 1].t_s) dt.push_back(ds.imu[i].t_s - ds.imu[i - 1].t_s);
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return 1.0 / dt[dt.size() / 2];
}

std::vector<ImuSample> prepare_imu(const Dataset& ds, const filter::RunOptions& opt,
                                   filter::TimeReport& report) {
  std::vector<ImuSample> screened =
      ins::shift_gyro(filter::screen_imu_times(ds.imu, opt.max_imu_gap_s, report,
                                               opt.drop_interpolated_imu ? 4 : 0),
                      opt.gyro_lag_s);
  // An alignment starts the filter later than the data: the records before it are not used.
  if (ds.initial) {
    const double t0 = ds.initial->t_s;
    screened.erase(screened.begin(),
                   std::find_if(screened.begin(), screened.end(),
                                [t0](const ImuSample& s) { return s.t_s >= t0 - 1e-9; }));
  }
  return screened;
}

filter::FilterRunner make_runner(const Dataset& ds, const filter::RunOptions& opt,
                                 filter::TimeReport& report) {
  auto imu = std::make_shared<const std::vector<ImuSample>>(prepare_imu(ds, opt, report));
  auto gnss =
      std::make_shared<const std::vector<GnssFix>>(opt.imu_only ? std::vector<GnssFix>{} : ds.gnss);
  filter::RunOptions o = opt;
  o.ekf.initial_bias = ds.initial_bias;
  if (report.median_dt_s > 0.0) o.gap_substep_s = report.median_dt_s;
  return filter::FilterRunner(imu, gnss, initial_state(ds, *imu), o);
}

JobResult run_ekf_job(const Dataset& ds, const filter::RunOptions& opt, const StudyPlan& plan,
                      const std::function<std::unique_ptr<filter::ModellingStep>()>& make_step,
                      const std::function<std::unique_ptr<filter::MotionSource>()>& make_motion) {
  JobResult res;
  filter::FilterRunner runner = make_runner(ds, opt, res.time_report);
  if (make_step) runner.set_modelling_step(make_step());
  if (make_motion) runner.set_motion_source(make_motion());
  const ReferenceTrack ref(ds.reference);

  // The outage study first, from an untouched copy with GNSS throughout.
  if (plan.enabled && !ref.empty() && !opt.imu_only) {
    filter::RunOptions study_opt = opt;
    study_opt.outages = filter::OutageSchedule{};
    filter::FilterRunner base = runner;
    base.set_outages(study_opt.outages);
    const double t_end = plan.last_end_s > 0.0
                             ? std::min(plan.last_end_s, ref.states().back().t_s - 1.0)
                             : ref.states().back().t_s - 1.0;
    const auto windows =
        plan_outages(plan.lengths_s, plan.per_length, plan.first_start_s, t_end, res.time_report);
    res.study = run_outage_study(base, ref, windows);
    res.study_summary = summarize_outages(res.study);
  }

  const auto t0 = std::chrono::steady_clock::now();
  res.records.reserve(ds.imu.size());
  while (!runner.done()) res.records.push_back(runner.step());
  res.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.stats = runner.stats();

  std::vector<double> hz, d3;
  res.errors.resize(res.records.size());
  const auto windows = opt.outages.windows(res.records.back().t_s);
  std::vector<std::vector<double>> win_h(windows.size());
  std::vector<EpochError> win_last(windows.size());
  for (std::size_t i = 0; i < res.records.size(); ++i) {
    const auto& rec = res.records[i];
    const auto rs = ref.at(rec.t_s);
    if (!rs) continue;
    EpochError& e = res.errors[i];
    e.valid = true;
    e.pos_ned_m = position_error_ned(rec.nav, *rs);
    // What the reference does not hold is not an error of zero: NaN in the reports.
    constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
    e.vel_ned_mps = ds.reference_has_velocity ? Eigen::Vector3d(rec.nav.v_n - rs->v_n)
                                              : Vector3d::Constant(kNan);
    e.att_rad = ds.reference_has_attitude ? attitude_error(rec.nav, *rs) : Vector3d::Constant(kNan);
    bool in_window = false;
    for (std::size_t w = 0; w < windows.size(); ++w) {
      if (rec.t_s >= windows[w].start_s && rec.t_s <= windows[w].end_s()) {
        in_window = true;
        win_h[w].push_back(e.pos_ned_m.head<2>().norm());
        win_last[w] = e;
      }
    }
    if (!in_window) {
      hz.push_back(e.pos_ned_m.head<2>().norm());
      d3.push_back(e.pos_ned_m.norm());
    }
  }
  if (ds.reference_has_attitude && ds.reference.size() > 1) {
    std::vector<NavState> est;
    est.reserve(res.records.size());
    for (const auto& rec : res.records) est.push_back(rec.nav);
    try {
      res.odometry = evaluate_odometry(est, ds.reference);
    } catch (const std::exception&) {
      // A track too short or too sparse for the metric: the summary leaves it out.
    }
  }
  res.rmse_horiz_with_gnss_m = rms(hz);
  res.rmse_3d_with_gnss_m = rms(d3);
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (win_h[w].empty()) continue;
    res.configured_outages.push_back({windows[w], win_last[w].pos_ned_m.head<2>().norm(),
                                      win_last[w].pos_ned_m.norm(), rms(win_h[w])});
  }
  return res;
}

}  // namespace dkf::eval
