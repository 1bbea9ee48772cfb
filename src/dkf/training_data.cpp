#include "dkf/training_data.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "common/error.hpp"
#include "pipeline/job.hpp"

namespace dkf::deep {

std::string TrainingData::description() const {
  std::string s;
  for (const Part& p : parts)
    s += (s.empty() ? "" : "; ") +
         fmt::format("{} t in [{:.1f}, {:.1f}) s", p.dataset, p.t_begin_s, p.t_end_s);
  return s + (smoothed_targets ? " (EKF posteriors; targets from the RTS smoother)"
                               : " (EKF posteriors)");
}

TrainingData collect_training_data(const std::vector<const Dataset*>& sets,
                                   const pipeline::Options& run, const FeatureOptions& features,
                                   double validation_fraction, double until_s) {
  TrainingData d;
  d.smoothed_targets = features.targets_from == TargetSource::kSmoother;
  for (const Dataset* ds : sets) {
    pipeline::Options opt = run;
    opt.filter.outages = {};
    opt.filter.record_smoother_nodes = d.smoothed_targets;
    eval::StudyPlan no_study;
    no_study.enabled = false;
    const pipeline::JobResult r = pipeline::run_in_memory(*ds, opt, no_study);
    const std::vector<filter::EpochRecord>& recs = r.records;
    if (recs.size() < 2) throw InputError(ds->name + ": fewer than 2 IMU epochs to train on");
    TrainingData::Part p;
    p.dataset = ds->name;
    p.t_begin_s = recs.front().t_s;
    p.t_end_s = until_s > 0.0 ? std::min(until_s, recs.back().t_s) : recs.back().t_s;
    p.t_split_s = p.t_end_s - validation_fraction * (p.t_end_s - p.t_begin_s);
    const auto& nodes = r.smoother_nodes;
    append_series(d.train, training_series(recs, nodes, features, p.t_begin_s, p.t_split_s));
    append_series(d.val, training_series(recs, nodes, features, p.t_split_s, p.t_end_s));
    d.parts.push_back(p);
  }
  return d;
}

}  // namespace dkf::deep
