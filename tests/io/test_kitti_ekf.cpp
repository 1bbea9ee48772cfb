// The EKF on the embedded KITTI drive 2011_10_03_drive_0034 with the shipped configurations,
// against the outage errors of a public GNSS/INS EKF (KF-GINS) on the same drive and stream, quoted
// in data/kitti/extract_100hz/NOTES-consistency.md (medians, m). The configurations were chosen on
// other drives (docs/tuning/), so this is a held-out comparison, not a fit.
#include <gtest/gtest.h>

#include "app/config/config.hpp"
#include "app/data/load_dataset.hpp"
#include "pipeline/job.hpp"
#include "test_util.hpp"

using namespace dkf;

namespace {
void check(const std::string& config, const std::vector<double>& kf_gins_median) {
  const std::string root = dkf::test::source_dir();
  app::RunConfig cfg = app::load_run_config(root + "/" + config);
  cfg.data.path = root + "/" + cfg.data.path.string();
  const Dataset ds = app::load_dataset(cfg);
  const eval::StudyPlan plan{
      true, cfg.study.lengths_s, cfg.study.per_length, cfg.study.first_start_s, 0.0, {}};
  const auto res = pipeline::run_in_memory(ds, cfg.run, plan);
  ASSERT_EQ(res.study_summary.size(), kf_gins_median.size());
  for (std::size_t i = 0; i < kf_gins_median.size(); ++i) {
    const auto& s = res.study_summary[i];
    std::printf("%s: %.0f s outages (%zu): median %.2f m (KF-GINS %.2f), p95 %.2f m\n",
                config.c_str(), s.length_s, s.count, s.median_m, kf_gins_median[i], s.p95_m);
    EXPECT_GE(s.count, 10u);
    EXPECT_LT(s.median_m, kf_gins_median[i]) << s.length_s << " s";
  }
  EXPECT_LT(res.rmse_horiz_with_gnss_m, 0.5);
}
}  // namespace

TEST(KittiEkf, HundredHertzBeatsThePublicEkfAtEveryOutageLength) {
  check("config/kitti_0034_100hz.yaml", {2.58, 7.66, 13.34, 49.09});
}

TEST(KittiEkf, TenHertzBeatsThePublicEkfAtEveryOutageLength) {
  check("config/kitti_0034_10hz.yaml", {3.61, 11.41, 28.69, 129.39});
}

TEST(KittiEkf, InnovationGateRejectsA50mJumpInjectedIntoRealData) {
  const std::string root = dkf::test::source_dir();
  app::RunConfig cfg = app::load_run_config(root + "/config/kitti_0034_10hz.yaml");
  cfg.data.path = root + "/" + cfg.data.path.string();
  Dataset ds = app::load_dataset(cfg);
  cfg.run.filter.ekf.innovation_gate_chi2 = 16.27;  // chi-square, 3 dof, p = 0.001
  cfg.run.filter.outages = {};
  const eval::StudyPlan no_study{false, {}, 0, 0.0, 0.0, {}};
  const auto clean = pipeline::run_in_memory(ds, cfg.run, no_study);
  // One fix, at t = 200 s, 50 m to the north.
  std::size_t k = 0;
  while (ds.gnss[k].t_s < 200.0) ++k;
  ds.gnss[k].lat_rad += 50.0 / 6.37e6;
  const auto jumped = pipeline::run_in_memory(ds, cfg.run, no_study);
  EXPECT_EQ(jumped.stats.gnss_rejected, clean.stats.gnss_rejected + 1);
  double worst = 0.0;
  for (std::size_t i = 0; i < clean.records.size(); ++i)
    worst = std::max(worst,
                     eval::position_error_ned(jumped.records[i].nav, clean.records[i].nav).norm());
  std::printf(
      "50 m jump at t = %.1f s: %zu fixes rejected (clean run: %zu); largest deviation from the "
      "clean run %.3f m\n",
      ds.gnss[k].t_s, jumped.stats.gnss_rejected, clean.stats.gnss_rejected, worst);
  EXPECT_LT(worst, 0.05);
  // Without the gate the same jump does pull the solution.
  cfg.run.filter.ekf.innovation_gate_chi2 = 0.0;
  const auto ungated = pipeline::run_in_memory(ds, cfg.run, no_study);
  ds.gnss[k].lat_rad -= 50.0 / 6.37e6;
  const auto ungated_clean = pipeline::run_in_memory(ds, cfg.run, no_study);
  double pulled = 0.0;
  for (std::size_t i = 0; i < clean.records.size(); ++i)
    pulled = std::max(
        pulled,
        eval::position_error_ned(ungated.records[i].nav, ungated_clean.records[i].nav).norm());
  std::printf("without the gate the jump moves the solution by up to %.3f m\n", pulled);
  // Measured against the ungated run without the jump (the jump's own pull: 0.42 m, with this
  // epoch's OXTS sigmas), forty times what it costs behind the gate.
  EXPECT_GT(pulled, 0.2);
  EXPECT_GT(pulled, 10.0 * worst);
}
