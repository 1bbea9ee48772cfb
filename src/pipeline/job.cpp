#include "pipeline/job.hpp"

#include <algorithm>

#include "io/formats/dataset_source.hpp"
#include "pipeline/run.hpp"

namespace dkf::pipeline {

double imu_rate_hz(const Dataset& ds) {
  std::vector<double> dt;
  dt.reserve(ds.imu.size());
  for (std::size_t i = 1; i < ds.imu.size(); ++i)
    if (ds.imu[i].t_s > ds.imu[i - 1].t_s) dt.push_back(ds.imu[i].t_s - ds.imu[i - 1].t_s);
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return 1.0 / dt[dt.size() / 2];
}

std::vector<ImuSample> prepare_imu(const Dataset& ds, const Options& opt,
                                   filter::TimeReport& report) {
  io::DatasetSource src(ds);
  RecordPreparation prep(src, preparation_options(src.info(), opt));
  std::vector<ImuSample> out;
  out.reserve(ds.imu.size());
  ImuSample s;
  while (prep.next_imu(s)) out.push_back(s);
  report = prep.report();
  return out;
}

JobResult run_in_memory(const Dataset& ds, const Options& opt, const eval::StudyPlan& plan,
                        const StepFactory& make_step, const MotionFactory& make_motion) {
  io::DatasetSource scan(ds);
  const SourcePlan sp = scan_source(scan, opt);
  std::vector<filter::EpochRecord> records;
  std::vector<EpochError> errors;
  records.reserve(sp.epochs);
  errors.reserve(sp.epochs);
  io::DatasetSource src(ds);
  JobResult res = run(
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

}  // namespace dkf::pipeline
