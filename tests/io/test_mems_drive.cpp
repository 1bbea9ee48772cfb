// The rtklibexplorer MEMS drive (data/rtklibexplorer/drive_0708) end to end with the shipped
// configuration: IMU through its RTKLIB time tags, mounting and clock offset estimated from the
// data, alignment on the RTK track, the EKF with and without the non-holonomic constraint. The
// checks are the data's own: the mounting and offset against what its author configured by hand
// (GNSS_IMU src/drive_config.py: [180, 0, 180] + [-0.29, -6.60, 5.35] deg, -0.125 s), and the
// filter against the cm-level RTK reference.
#include <gtest/gtest.h>

#include "app/config/config.hpp"
#include "common/units.hpp"
#include "pipeline/job.hpp"
#include "test_util.hpp"

using namespace dkf;

namespace {

struct DriveRun {
  pipeline::PrepareReport prep;
  pipeline::JobResult job;
};

DriveRun run(const std::string& config) {
  const std::string root = dkf::test::source_dir();
  const app::RunConfig cfg = app::load_run_config(root + "/" + config);
  DriveRun r;
  const Dataset ds = pipeline::prepare_dataset(io::read_dataset(cfg.data), cfg.align, &r.prep);
  const eval::StudyPlan& plan = cfg.study;
  r.job = pipeline::run_in_memory(ds, cfg.run, plan);
  return r;
}

}  // namespace

TEST(MemsDrive, MountingAndClockOffsetMatchTheHandConfiguredOnes) {
  const DriveRun r = run("config/mems_0708.yaml");
  ASSERT_TRUE(r.prep.mounting && r.prep.time_offset && r.prep.alignment);
  const Vector3d rpy = r.prep.mounting->rpy_rad * units::kRadToDeg;
  std::printf("mounting %.2f %.2f %.2f deg, offset %.3f s\n", rpy.x(), rpy.y(), rpy.z(),
              r.prep.applied_time_offset_s);
  // Yaw compares directly (185.35 = -174.65 deg); the hand-made roll and pitch are additive
  // corrections in another convention, so only their size is compared.
  EXPECT_NEAR(wrap_pi(r.prep.mounting->rpy_rad.z() + 174.65 * units::kDegToRad) * units::kRadToDeg,
              0.0, 1.0);
  EXPECT_NEAR(std::abs(rpy.y()), 6.60, 1.0);
  EXPECT_NEAR(std::abs(rpy.x()), 180.0 - 0.29, 1.5);
  EXPECT_NEAR(r.prep.applied_time_offset_s, -0.125, 0.02);
  // With GNSS the solution follows the cm-level RTK fixes to a few centimetres (0.064 m measured;
  // 0.149 m when the innovation-adapted GNSS noise widened the fixes), and the gate keeps nearly
  // all of them (none rejected measured; issue 24's bounds: 0.08 m and 1 %).
  EXPECT_LT(r.job.rmse_horiz_with_gnss_m, 0.08);
  ASSERT_GT(r.job.stats.gnss_due, 2000u);
  EXPECT_LE(r.job.stats.gnss_rejected, r.job.stats.gnss_due / 100);
  ASSERT_EQ(r.job.study_summary.size(), 3u);
  EXPECT_LT(r.job.study_summary[0].median_m, 10.0);  // 10 s
}

TEST(MemsDrive, NonHolonomicConstraintCutsThirtySecondOutages) {
  const DriveRun plain = run("config/mems_0708.yaml");
  const DriveRun nhc = run("config/mems_0708_nhc.yaml");
  ASSERT_EQ(nhc.job.study_summary.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    std::printf("%.0f s: EKF %.2f m, EKF + NHC %.2f m\n", plain.job.study_summary[i].length_s,
                plain.job.study_summary[i].median_m, nhc.job.study_summary[i].median_m);
  // Only possible with the mounting estimated: the constraint needs the vehicle's axes.
  EXPECT_LT(nhc.job.study_summary[2].median_m, 0.5 * plain.job.study_summary[2].median_m);
}

TEST(AlignConfig, ParsesAndRejectsBadValues) {
  const app::RunConfig c = app::parse_run_config(
      "align: {mounting: given, mounting_rpy_deg: [180, 0, 90], imu_time_offset_s: -0.1, mode: "
      "track}\nstudy: {last_end_s: 300}\n",
      "a.yaml");
  EXPECT_EQ(c.align.mounting, pipeline::PrepareOptions::Mounting::kGiven);
  EXPECT_NEAR(c.align.mounting_rpy_rad.z(), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(c.align.imu_time_offset_s, -0.1);
  EXPECT_EQ(c.align.align, pipeline::PrepareOptions::Align::kTrack);
  EXPECT_DOUBLE_EQ(c.study.last_end_s, 300.0);
  EXPECT_TRUE(app::parse_run_config("align: {imu_time_offset_s: estimate}\n", "a.yaml")
                  .align.estimate_time_offset);
  using dkf::test::expect_input_error;
  expect_input_error([] { app::parse_run_config("align: {mounting: guess}\n", "a.yaml"); },
                     {"a.yaml:1", "align.mounting", "'guess' is not one of none, given, estimate"});
  expect_input_error([] { app::parse_run_config("align: {mounting: given}\n", "a.yaml"); },
                     {"align.mounting", "mounting_rpy_deg"});
  expect_input_error(
      [] { app::parse_run_config("align: {mounting_rpy_deg: [1, 2, 3]}\n", "a.yaml"); },
      {"align.mounting_rpy_deg", "only with align.mounting: given"});
  expect_input_error([] { app::parse_run_config("align: {imu_time_offset_s: soon}\n", "a.yaml"); },
                     {"align.imu_time_offset_s"});
  expect_input_error([] { app::parse_run_config("align: {imu_time_offset_s: 60}\n", "a.yaml"); },
                     {"align.imu_time_offset_s", "within +-10 s"});
  expect_input_error([] { app::parse_run_config("align: {mode: magic}\n", "a.yaml"); },
                     {"align.mode", "'magic' is not one of auto, reference, track"});
  expect_input_error([] { app::parse_run_config("align: {min_speed: 3}\n", "a.yaml"); },
                     {"align.min_speed", "unknown key"});
}
