#pragma once
// A motion source's few free numbers set through the filter: the objective is what the filter
// delivers with them, the mean IMU-only KITTI relative translation error (t_rel, eval/odometry.hpp)
// over the training drives, not a per-record fit. AI-IMU sets its measurement covariances this way,
// by back-propagating the relative-displacement error through its filter (Brossard, Barrau,
// Bonnabel 2020); here the network stays as trained (motion/motion_training.hpp) and only a
// calibration of its sigmas is fitted (motion/sigma_calibration.hpp): four numbers, which a
// derivative-free search handles without a differentiable filter. The outage study with GNSS is the
// other objective offered (outage_study_summary, outage_score_m): an outage starts from a
// GNSS-aided state, a regime the IMU-only run never sees.
#include <functional>
#include <memory>
#include <vector>

#include "common/dataset.hpp"
#include "eval/odometry.hpp"
#include "filter/motion_source.hpp"
#include "pipeline/run.hpp"

namespace dkf::studies {

using pipeline::MotionFactory;

/// One drive ready for repeated runs: its planning pass is done once.
struct TuningDrive {
  const Dataset* ds = nullptr;
  pipeline::SourcePlan plan;
};
TuningDrive make_tuning_drive(const Dataset& ds, const pipeline::Options& opt);

/// Dead reckoning over the whole drive from the reference's first state (opt with imu_only set)
/// with the motion source; the odometry metric against the reference. Throws InputError when the
/// drive's reference has no attitude (the metric needs poses).
eval::OdometryResult imu_only_odometry(const TuningDrive& drive, const pipeline::Options& opt,
                                       const MotionFactory& make_motion);

/// The outage study with GNSS (plan as configured, plan.enabled taken as true) over the drive with
/// the motion source: per outage length, the horizontal error at the outage end
/// (eval/outage_study.hpp). opt.imu_only must be false.
std::vector<eval::OutageSummary> outage_study_summary(const TuningDrive& drive,
                                                      const pipeline::Options& opt,
                                                      const eval::StudyPlan& plan,
                                                      const MotionFactory& make_motion);

/// A drive's outage score: the geometric mean of the study's medians at the given lengths (those
/// the study has, with at least one outage); NaN when it has none of them. Geometric, so that a
/// drive whose outages end ten times further off does not outweigh the others, as the goal
/// (the median over the drives of per-drive ratios) does not.
double outage_score_m(const std::vector<eval::OutageSummary>& study,
                      const std::vector<double>& lengths_s);

enum class SearchMethod {
  /// NLopt's bounded Nelder-Mead: robust to kinks; for a handful of parameters.
  nelder_mead,
  /// NLopt's BOBYQA (Powell 2009): a quadratic model of the objective in a trust region, built from
  /// 2n + 1 evaluations and updated one evaluation at a time, so it reaches tens of parameters in a
  /// few hundred filter runs where a simplex would need thousands. Needs max_evaluations >= 2n + 2.
  bobyqa,
};

struct SearchOptions {
  SearchMethod method = SearchMethod::nelder_mead;
  int max_evaluations = 60;
  double initial_step = 0.5;  ///< per coordinate, in the parameters' units
  double x_tolerance = 1e-3;  ///< stop when a step changes every coordinate by less
};

struct SearchPoint {
  std::vector<double> x;
  double objective = 0.0;
};

struct SearchResult {
  SearchPoint best;
  SearchPoint start;
  std::vector<SearchPoint> trace;  ///< every evaluation, in order
};

/// Minimises objective within [lower, upper] from x0, derivative-free (the objective is a filter
/// run, with no gradient and with kinks where a gate starts or stops rejecting; options.method
/// picks the NLopt algorithm). A non-finite objective counts as worse than any finite one. Returns
/// the best point evaluated. Throws std::invalid_argument when the sizes differ, x0 is outside the
/// bounds or BOBYQA is given fewer than 2n + 2 evaluations.
SearchResult minimise(const std::function<double(const std::vector<double>&)>& objective,
                      const std::vector<double>& x0, const std::vector<double>& lower,
                      const std::vector<double>& upper, const SearchOptions& options = {});

}  // namespace dkf::studies
