#include "eval/ekf_job.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include "common/error.hpp"
#include "eval/dataset_source.hpp"
#include "eval/ekf_stream.hpp"
#include "eval/record_preparation.hpp"
#include "eval/statistics.hpp"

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
  DatasetSource src(ds);
  PreparationOptions po;
  po.max_imu_gap_s = opt.max_imu_gap_s;
  po.drop_interpolated_imu = opt.drop_interpolated_imu;
  po.gyro_lag_s = opt.gyro_lag_s;
  if (ds.initial) po.start_t_s = ds.initial->t_s;
  RecordPreparation prep(src, po);
  std::vector<ImuSample> out;
  out.reserve(ds.imu.size());
  ImuSample s;
  while (prep.next_imu(s)) out.push_back(s);
  report = prep.report();
  return out;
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
  DatasetSource scan(ds);
  const SourcePlan sp = scan_source(scan, opt);
  std::vector<filter::EpochRecord> records;
  std::vector<EpochError> errors;
  records.reserve(sp.epochs);
  errors.reserve(sp.epochs);
  DatasetSource src(ds);
  JobResult res = run_ekf_stream(
      src, sp, opt, plan,
      [&](const filter::EpochRecord& rec, const EpochError& err) {
        records.push_back(rec);
        errors.push_back(err);
      },
      make_step, make_motion);
  res.records = std::move(records);
  res.errors = std::move(errors);
  return res;
}

}  // namespace dkf::eval
