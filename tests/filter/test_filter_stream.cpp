// The streaming filter: pushing records by hand equals the pipeline's run, a copy continues exactly
// as the original (plug-ins cloned), and a motion source that has nothing or NaN leaves the filter
// untouched. (The outage study's branches: tests/pipeline/test_outage_study.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/error.hpp"
#include "filter/filter.hpp"
#include "pipeline/job.hpp"
#include "sim/scenarios.hpp"
#include "weaving_drive.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

using Drive = test::WeavingDrive;

Drive make_drive() {
  return test::weaving_drive({.duration_s = 90.0, .imu_biases = true, .fix_sigma_m = 0.1});
}

FilterOptions nhc_options() {
  FilterOptions o;
  o.ekf.imu = ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  o.nhc_sigma_mps = 0.1;
  o.motion_interval_s = 0.1;
  // The pipeline sub-steps a gap at the data's median interval (50 Hz here).
  o.gap_substep_s = 0.02;
  return o;
}

/// A source that measures a forward speed whose value is NaN every other call.
class FlakySource final : public MotionSource {
 public:
  void observe(const ImuSample&) override { ++seen; }
  std::optional<MotionMeasurement> measure(const MotionContext&) override {
    MotionMeasurement m;
    m.sigma_lat_up_mps = Eigen::Vector2d(0.1, 0.1);
    m.forward_speed_mps = (calls++ % 2) ? std::numeric_limits<double>::quiet_NaN() : 12.0;
    m.sigma_forward_mps = 0.5;
    return m;
  }
  const VehicleFrame& vehicle_frame() const override { return vf_; }
  std::unique_ptr<MotionSource> clone() const override {
    return std::make_unique<FlakySource>(*this);
  }
  int seen = 0, calls = 0;

 private:
  VehicleFrame vf_;
};

}  // namespace

TEST(FilterStream, PushingRecordsEqualsThePipeline) {
  const Drive d = make_drive();
  const FilterOptions o = nhc_options();
  Dataset ds;
  ds.imu = d.tr.rates;
  ds.gnss = d.gnss;
  ds.reference = d.tr.truth;
  pipeline::Options po;
  po.filter = o;
  eval::StudyPlan none;
  none.enabled = false;
  const pipeline::JobResult run = pipeline::run_in_memory(ds, po, none);
  ASSERT_EQ(run.records.size(), d.tr.rates.size());
  Filter f(d.tr.truth.front(), o);
  std::size_t j = 0, sunk = 0;
  f.set_sink([&sunk](const EpochRecord&) { ++sunk; });
  for (std::size_t k = 0; k < d.tr.rates.size(); ++k) {
    const ImuSample& s = d.tr.rates[k];
    // A live system hands over each fix as it arrives: here, just before the IMU record after it.
    while (j < d.gnss.size() && d.gnss[j].t_s <= s.t_s + 1e-9) f.feed(d.gnss[j++]);
    const EpochRecord& a = f.feed(s);
    const EpochRecord& b = run.records[k];
    ASSERT_EQ(a.nav.lat_rad, b.nav.lat_rad) << "epoch " << k;
    ASSERT_EQ(a.gnss_used, b.gnss_used) << "epoch " << k;
  }
  EXPECT_EQ(sunk, d.tr.rates.size());
  EXPECT_GT(f.stats().gnss_used, 400u);  // 90 s of 50 Hz records, a fix every 10th
  EXPECT_GT(f.stats().motion_updates, 800u);
}

TEST(FilterStream, ACopyContinuesExactlyAsTheOriginal) {
  // The hand-written copy of the old runner dropped the motion cadence's clock: a copied filter
  // with the constraint on drifted from the original. The compiler's copy keeps everything.
  const Drive d = make_drive();
  FilterOptions o = nhc_options();
  o.motion_interval_s = 0.25;  // not every epoch: the cadence's clock matters
  Filter a(d.tr.truth.front(), o);
  a.set_motion_source(std::make_unique<FlakySource>());
  std::size_t j = 0, i = 0;
  auto feed = [&](Filter& f, std::size_t k, std::size_t& jj) {
    const ImuSample& s = d.tr.rates[k];
    while (jj < d.gnss.size() && d.gnss[jj].t_s <= s.t_s + 1e-9) f.feed(d.gnss[jj++]);
    f.feed(s);
  };
  for (; i < 2007; ++i) feed(a, i, j);
  Filter b = a;
  std::size_t jb = j;
  // Hide GNSS from both so that only the predictions and the motion updates act.
  OutageSchedule all;
  all.list = {{0.0, 1e9}};
  a.set_outages(all);
  b.set_outages(all);
  for (std::size_t k = i; k < i + 1500; ++k) {
    feed(a, k, j);
    feed(b, k, jb);
  }
  EXPECT_EQ(a.ekf().covariance(), b.ekf().covariance());
  EXPECT_EQ(a.ekf().nav().lat_rad, b.ekf().nav().lat_rad);
  EXPECT_EQ(a.stats().motion_updates, b.stats().motion_updates);
  // The plug-in was cloned, not shared: each copy saw its own records.
  EXPECT_EQ(static_cast<FlakySource*>(b.motion_source())->seen,
            static_cast<FlakySource*>(a.motion_source())->seen);
  EXPECT_NE(a.motion_source(), b.motion_source());
}

TEST(FilterStream, NonFiniteMotionMeasurementsAreCountedAndNeverApplied) {
  const Drive d = make_drive();
  FilterOptions o = nhc_options();
  Filter f(d.tr.truth.front(), o);
  f.set_motion_source(std::make_unique<FlakySource>());
  std::size_t j = 0;
  for (const ImuSample& s : d.tr.rates) {
    while (j < d.gnss.size() && d.gnss[j].t_s <= s.t_s + 1e-9) f.feed(d.gnss[j++]);
    const EpochRecord& r = f.feed(s);
    ASSERT_TRUE(r.nav.v_n.allFinite());
    if (r.motion.applied) {
      ASSERT_TRUE(std::isfinite(r.motion.forward_speed_mps));
    }
  }
  EXPECT_GT(f.stats().motion_silent, 400u);
  EXPECT_NEAR(static_cast<double>(f.stats().motion_silent),
              static_cast<double>(f.stats().motion_updates), 1.0);
}

TEST(FilterStream, RefusesARecordThatIsNotAfterThePreviousOne) {
  const Drive d = make_drive();
  Filter f(d.tr.truth.front(), nhc_options());
  f.feed(d.tr.rates[0]);
  f.feed(d.tr.rates[1]);
  EXPECT_THROW(f.feed(d.tr.rates[1]), InputError);
}

// An outage-study branch navigates without its covariance (Filter::navigate_without_covariance):
// with no update possible the solution must be bit for bit the full filter's, the covariance
// frozen, an update refused loudly, and with a motion constraint (which needs P) it must not
// take effect at all.
TEST(FilterStream, NavigationOnlyGivesTheSameSolutionWithoutTheCovariance) {
  const Drive d = make_drive();
  FilterOptions o = nhc_options();
  o.nhc_sigma_mps = 0.0;  // GNSS only
  Filter a(d.tr.truth.front(), o);
  std::size_t j = 0, i = 0;
  for (; i < 2003; ++i) {
    const ImuSample& s = d.tr.rates[i];
    while (j < d.gnss.size() && d.gnss[j].t_s <= s.t_s + 1e-9) a.feed(d.gnss[j++]);
    a.feed(s);
  }
  OutageSchedule all;
  all.list = {{0.0, 1e9}};
  a.set_outages(all);
  Filter b = a;
  ASSERT_TRUE(b.navigate_without_covariance());
  const Mat15 P_at_branch = b.ekf().covariance();
  std::size_t hidden = 0;
  for (std::size_t k = i; k < i + 1500; ++k) {
    const ImuSample& s = d.tr.rates[k];
    while (j < d.gnss.size() && d.gnss[j].t_s <= s.t_s + 1e-9) {
      a.feed(d.gnss[j]);
      b.feed(d.gnss[j++]);
      ++hidden;
    }
    const EpochRecord& ra = a.feed(s);
    const EpochRecord& rb = b.feed(s);
    ASSERT_EQ(ra.nav.lat_rad, rb.nav.lat_rad) << "epoch " << k;
    ASSERT_EQ(ra.nav.lon_rad, rb.nav.lon_rad) << "epoch " << k;
    ASSERT_EQ(ra.nav.h_m, rb.nav.h_m) << "epoch " << k;
    ASSERT_EQ(ra.nav.v_n, rb.nav.v_n) << "epoch " << k;
    ASSERT_EQ(ra.nav.q_bn.coeffs(), rb.nav.q_bn.coeffs()) << "epoch " << k;
  }
  EXPECT_GT(hidden, 100u);  // fixes came and were hidden
  EXPECT_EQ(b.ekf().covariance(), P_at_branch);
  EXPECT_GT(a.ekf().covariance()(0, 0), 2.0 * P_at_branch(0, 0));  // 30 s unaided: it grew
  // A fix outside an outage would need P: refused, not applied with a stale one.
  b.set_outages(OutageSchedule{});
  b.feed(d.gnss[j]);
  EXPECT_THROW(
      {
        for (std::size_t k = i + 1500; k < i + 1520; ++k) b.feed(d.tr.rates[k]);
      },
      std::logic_error);
}

TEST(FilterStream, NavigationOnlyIsRefusedWhereAMeasurementNeedsTheCovariance) {
  const Drive d = make_drive();
  Filter nhc(d.tr.truth.front(), nhc_options());
  EXPECT_FALSE(nhc.navigate_without_covariance());
  FilterOptions o = nhc_options();
  o.nhc_sigma_mps = 0.0;
  o.record_smoother_nodes = true;
  Filter smoothed(d.tr.truth.front(), o);
  EXPECT_FALSE(smoothed.navigate_without_covariance());
  // Refused means the covariance still propagates.
  const Mat15 P0 = nhc.ekf().covariance();
  for (std::size_t k = 0; k < 100; ++k) nhc.feed(d.tr.rates[k]);
  EXPECT_NE(nhc.ekf().covariance(), P0);
}
