#include "studies/motion_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "common/error.hpp"
#include "io/formats/dataset_source.hpp"

namespace dkf::studies {

TuningDrive make_tuning_drive(const Dataset& ds, const pipeline::Options& opt) {
  if (!ds.reference_has_attitude || ds.reference.empty())
    throw InputError(ds.name +
                     ": the reference has no attitude: the dead-reckoning error (t_rel) cannot "
                     "be measured on it");
  io::DatasetSource scan(ds);
  return {&ds, pipeline::scan_source(scan, opt)};
}

eval::OdometryResult imu_only_odometry(const TuningDrive& drive, const pipeline::Options& opt,
                                       const MotionFactory& make_motion) {
  pipeline::Options o = opt;
  o.imu_only = true;
  eval::StudyPlan none;
  none.enabled = false;
  io::DatasetSource src(*drive.ds);
  const pipeline::JobResult r = pipeline::run(
      src, drive.plan, o, none, [](const filter::EpochRecord&, const pipeline::EpochError&) {}, {},
      make_motion);
  if (!r.odometry)
    throw InputError(drive.ds->name + ": no odometry metric (the reference has no attitude)");
  return r.odometry->result;
}

std::vector<eval::OutageSummary> outage_study_summary(const TuningDrive& drive,
                                                      const pipeline::Options& opt,
                                                      const eval::StudyPlan& plan,
                                                      const MotionFactory& make_motion) {
  if (opt.imu_only)
    throw std::invalid_argument("outage_study_summary: the study needs GNSS (imu_only is set)");
  eval::StudyPlan p = plan;
  p.enabled = true;
  io::DatasetSource src(*drive.ds);
  return pipeline::run(
             src, drive.plan, opt, p,
             [](const filter::EpochRecord&, const pipeline::EpochError&) {}, {}, make_motion)
      .study_summary;
}

double outage_score_m(const std::vector<eval::OutageSummary>& study,
                      const std::vector<double>& lengths_s) {
  double sum_log = 0.0;
  int n = 0;
  for (const eval::OutageSummary& s : study)
    for (double L : lengths_s)
      if (s.length_s == L && s.count > 0) {
        sum_log += std::log(s.median_m);
        ++n;
      }
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : std::exp(sum_log / n);
}

namespace {

struct Context {
  const std::function<double(const std::vector<double>&)>* objective;
  std::vector<SearchPoint>* trace;
  bool model_based = false;
  double worst_finite = -std::numeric_limits<double>::infinity();
};

double call(unsigned n, const double* x, double*, void* data) {
  auto* c = static_cast<Context*>(data);
  std::vector<double> v(x, x + n);
  double f = (*c->objective)(v);
  c->trace->push_back({v, f});
  // NLopt compares numbers: a run that failed must lose to every run that did not. BOBYQA also
  // fits a quadratic through the values, which DBL_MAX would wreck: there a failure counts as the
  // worst run so far plus its magnitude (at least 1), finite.
  if (std::isfinite(f)) {
    c->worst_finite = std::max(c->worst_finite, f);
    return f;
  }
  if (c->model_based && std::isfinite(c->worst_finite))
    return c->worst_finite + std::max(std::abs(c->worst_finite), 1.0);
  return std::numeric_limits<double>::max();
}

}  // namespace

SearchResult minimise(const std::function<double(const std::vector<double>&)>& objective,
                      const std::vector<double>& x0, const std::vector<double>& lower,
                      const std::vector<double>& upper, const SearchOptions& options) {
  const std::size_t n = x0.size();
  if (n == 0 || lower.size() != n || upper.size() != n)
    throw std::invalid_argument("minimise: x0, lower and upper must have one equal, non-zero size");
  for (std::size_t i = 0; i < n; ++i)
    if (!(lower[i] <= x0[i] && x0[i] <= upper[i]))
      throw std::invalid_argument("minimise: x0 is outside the bounds");
  const bool bobyqa = options.method == SearchMethod::bobyqa;
  if (bobyqa && options.max_evaluations < int(2 * n + 2))
    throw std::invalid_argument("minimise: BOBYQA needs at least 2n + 2 evaluations");
  SearchResult res;
  Context ctx{&objective, &res.trace, bobyqa};
  nlopt::opt opt(bobyqa ? nlopt::LN_BOBYQA : nlopt::LN_NELDERMEAD, static_cast<unsigned>(n));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(call, &ctx);
  opt.set_maxeval(options.max_evaluations);
  opt.set_xtol_abs(options.x_tolerance);
  opt.set_initial_step(options.initial_step);
  std::vector<double> x = x0;
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    // The best point so far stands: the trace holds it.
  }
  if (res.trace.empty()) throw std::logic_error("minimise: the objective was never evaluated");
  res.start = res.trace.front();
  res.best = res.trace.front();
  for (const SearchPoint& p : res.trace)
    if (std::isfinite(p.objective) &&
        (!std::isfinite(res.best.objective) || p.objective < res.best.objective))
      res.best = p;
  return res;
}

}  // namespace dkf::studies
