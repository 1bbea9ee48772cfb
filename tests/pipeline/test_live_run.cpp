// The pipeline driven by pushes (pipeline/live_run.hpp) against pipeline::run over the same
// records: the same preparation, the same alignment on the GNSS track, the same epochs, to the bit.
#include <gtest/gtest.h>

#include "../eval/sim_drive.hpp"
#include "common/error.hpp"
#include "filter/outages.hpp"
#include "pipeline/job.hpp"
#include "pipeline/live_run.hpp"
#include "pipeline/prepare/whole_dataset.hpp"

using namespace dkf;

namespace {

pipeline::Options live_options() {
  pipeline::Options o;
  o.filter.ekf.imu = filter::ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  o.filter.nhc_sigma_mps = 0.1;
  o.prepare.gyro_lag_s = 0.03;  // the preparation stage has something to do
  return o;
}

pipeline::PrepareOptions track_alignment() {
  pipeline::PrepareOptions a;
  a.align = pipeline::PrepareOptions::Align::kTrack;
  return a;
}

/// The records pushed as a live system receives them: each fix before the first IMU record at or
/// after its time.
std::vector<filter::EpochRecord> live(const Dataset& ds, const pipeline::Options& o,
                                      const pipeline::PrepareOptions& align) {
  std::vector<filter::EpochRecord> out;
  pipeline::LiveRun run(o, align, {}, [&out](const filter::EpochRecord& r) { out.push_back(r); });
  std::size_t j = 0;
  for (const ImuSample& s : ds.imu) {
    while (j < ds.gnss.size() && ds.gnss[j].t_s <= s.t_s + filter::kFixTimeSlack_s)
      run.push_gnss(ds.gnss[j++]);
    run.push_imu(s);
  }
  run.finish();
  return out;
}

}  // namespace

TEST(LiveRun, AlignsOnTheTrackAndEqualsTheRunOverTheWholeDataSet) {
  Dataset ds = test::with_reference_fixes(test::biased_weaving_drive(60.0, "weaving"), 10);
  ds.reference_has_attitude = false;  // as an RTK track: the start must come from the alignment
  const pipeline::Options o = live_options();
  eval::StudyPlan none;
  none.enabled = false;
  const pipeline::JobResult whole =
      pipeline::run_in_memory(pipeline::prepare_dataset(ds, track_alignment()), o, none);
  const std::vector<filter::EpochRecord> pushed = live(ds, o, track_alignment());
  ASSERT_EQ(pushed.size(), whole.records.size());
  ASSERT_GT(pushed.size(), 2500u);
  EXPECT_GT(pushed.front().t_s, ds.imu.front().t_s);  // it waited for the track to give a heading
  for (std::size_t k = 0; k < pushed.size(); ++k) {
    ASSERT_EQ(pushed[k].t_s, whole.records[k].t_s) << "epoch " << k;
    ASSERT_EQ(pushed[k].nav.lat_rad, whole.records[k].nav.lat_rad) << "epoch " << k;
    ASSERT_EQ(pushed[k].nav.q_bn.coeffs(), whole.records[k].nav.q_bn.coeffs()) << "epoch " << k;
  }
}

TEST(LiveRun, StartsFromAnInitialStateAndEqualsTheRunFromTheReference) {
  const Dataset ds = test::with_reference_fixes(test::biased_weaving_drive(30.0, "weaving"), 10);
  pipeline::Options o = live_options();
  o.filter.gap_substep_s = 0.02;  // the data's interval, which the run takes from its planning pass
  eval::StudyPlan none;
  none.enabled = false;
  const pipeline::JobResult whole = pipeline::run_in_memory(ds, o, none);
  std::vector<filter::EpochRecord> pushed;
  pipeline::PrepareOptions reference;
  reference.align = pipeline::PrepareOptions::Align::kReference;
  pipeline::LiveRun run(o, reference, {},
                        [&pushed](const filter::EpochRecord& r) { pushed.push_back(r); });
  run.start_at(ds.reference.front());
  std::size_t j = 0;
  for (const ImuSample& s : ds.imu) {
    while (j < ds.gnss.size() && ds.gnss[j].t_s <= s.t_s + filter::kFixTimeSlack_s)
      run.push_gnss(ds.gnss[j++]);
    run.push_imu(s);
  }
  run.finish();
  ASSERT_EQ(pushed.size(), whole.records.size());
  for (std::size_t k = 0; k < pushed.size(); ++k)
    ASSERT_EQ(pushed[k].nav.lat_rad, whole.records[k].nav.lat_rad) << "epoch " << k;
}

TEST(LiveRun, RefusesWhatAStreamCannotDoNamingTheKey) {
  pipeline::PrepareOptions a;
  a.mounting = pipeline::PrepareOptions::Mounting::kEstimate;
  try {
    pipeline::LiveRun run(live_options(), a, {}, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("align.mounting: estimate"), std::string::npos);
  }
  pipeline::PrepareOptions t;
  t.estimate_time_offset = true;
  EXPECT_THROW(pipeline::LiveRun(live_options(), t, {}, {}), InputError);
}

TEST(LiveRun, SaysWhyItNeverStarted) {
  // A car that never moves: no heading from the track, and no init record.
  Dataset ds = test::with_reference_fixes(test::biased_weaving_drive(10.0, "parked"), 10);
  for (auto& f : ds.gnss) {
    f.lat_rad = ds.gnss.front().lat_rad;
    f.lon_rad = ds.gnss.front().lon_rad;
  }
  try {
    live(ds, live_options(), track_alignment());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("never moved fast enough"), std::string::npos) << e.what();
  }
}
