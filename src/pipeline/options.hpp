#pragma once
// What one run of the pipeline is told. The filter's options and the preparation stage's are kept
// apart, not one struct deriving from the other, so that the filter cannot be handed settings of
// the stage in front of it and silently ignore them (a gyro lag given to the filter alone re-timed
// nothing). The pipeline gives each part its own.
#include <functional>
#include <memory>

#include "filter/filter.hpp"
#include "filter/modelling_step.hpp"
#include "filter/motion_source.hpp"
#include "pipeline/prepare/preparation.hpp"

namespace dkf::pipeline {

struct Options {
  filter::FilterOptions filter;
  /// The preparation stage's settings (pipeline/prepare/preparation.hpp). Its max_imu_gap_s is the
  /// filter's: the run sets it from filter.max_imu_gap_s, so the two cannot disagree.
  PreparationOptions prepare;
  /// Dead reckoning: the fixes are read but none is fed to the filter; it starts from the reference
  /// (or the alignment) and runs on the IMU and the motion measurements alone.
  bool imu_only = false;
};

/// Plug-ins made afresh for every run (each run, and each branch of the outage study, needs its
/// own: they hold state). Empty: none.
using MotionFactory = std::function<std::unique_ptr<filter::MotionSource>()>;
using StepFactory = std::function<std::unique_ptr<filter::ModellingStep>()>;

}  // namespace dkf::pipeline
