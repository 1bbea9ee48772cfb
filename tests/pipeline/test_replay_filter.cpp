// Late GNSS fixes (pipeline/replay_filter.hpp): a fix that arrives after IMU records newer than its
// time is applied at its own time, so that once it has arrived the filter is what it would have
// been with the fix on time; fixes older than the history are counted and not used.
#include <gtest/gtest.h>

#include "../filter/weaving_drive.hpp"
#include "filter/outages.hpp"
#include "pipeline/replay_filter.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {

FilterOptions replay_options() {
  FilterOptions o;
  o.ekf.imu = ImuErrorModel::from_datasheet(0.1, 0.05, 5.0, 100.0, 3600.0, 3600.0);
  o.nhc_sigma_mps = 0.1;
  o.gap_substep_s = 0.02;
  return o;
}

/// Feeds the drive with every fix delay_s late (after the IMU records up to its time + delay_s);
/// calls at(k, filter) after each IMU record k. Returns the number of fixes fed (those arriving
/// after the last record are not).
template <typename F>
std::size_t feed_late(pipeline::ReplayFilter& f, const test::WeavingDrive& d, double delay_s,
                      F at) {
  std::size_t j = 0;
  for (std::size_t k = 0; k < d.tr.rates.size(); ++k) {
    const ImuSample& s = d.tr.rates[k];
    while (j < d.gnss.size() && d.gnss[j].t_s + delay_s <= s.t_s + kFixTimeSlack_s)
      f.feed(d.gnss[j++]);
    f.feed(s);
    at(k, f.filter());
  }
  return j;
}

}  // namespace

TEST(ReplayFilter, ALateFixGivesTheOnTimeStateOnceItHasArrived) {
  const test::WeavingDrive d =
      test::weaving_drive({.duration_s = 60.0, .imu_biases = true, .fix_noise_m = 0.3});
  std::vector<NavState> on_time;
  RunStats on_time_stats;
  {
    pipeline::ReplayFilter f(Filter(d.tr.truth.front(), replay_options()), {});
    feed_late(f, d, 0.0, [&](std::size_t, const Filter& x) { on_time.push_back(x.last().nav); });
    EXPECT_EQ(f.late_applied(), 0u);
    on_time_stats = f.filter().stats();
  }
  // 0.15 s late: 7-8 IMU records (50 Hz) after the fix's time.
  pipeline::ReplayFilter late(Filter(d.tr.truth.front(), replay_options()), {});
  std::size_t j = 0, compared = 0;
  const double delay_s = 0.15;
  const std::size_t fed = feed_late(late, d, delay_s, [&](std::size_t k, const Filter& x) {
    // Right after a fix has arrived (its arrival is before record k), the state is the on-time
    // one, to the bit.
    while (j < d.gnss.size() && d.gnss[j].t_s + delay_s <= d.tr.rates[k].t_s + kFixTimeSlack_s) ++j;
    if (j > 0 && k > 0 && d.gnss[j - 1].t_s + delay_s > d.tr.rates[k - 1].t_s + kFixTimeSlack_s) {
      ASSERT_EQ(x.last().nav.lat_rad, on_time[k].lat_rad) << "record " << k;
      ASSERT_EQ(x.last().nav.v_n, on_time[k].v_n) << "record " << k;
      ++compared;
    }
  });
  EXPECT_GT(compared, 250u);            // a fix every 0.2 s over 60 s
  EXPECT_EQ(late.late_applied(), fed);  // every one came late
  EXPECT_EQ(late.late_dropped(), 0u);
  // The same fixes used and rejected (the last ones, due after the last record, never arrived).
  const std::size_t never_fed = d.gnss.size() - fed;
  EXPECT_EQ(late.filter().stats().gnss_used + late.filter().stats().gnss_rejected + never_fed,
            on_time_stats.gnss_used + on_time_stats.gnss_rejected);
  EXPECT_GT(on_time_stats.gnss_used, 250u);
}

TEST(ReplayFilter, FixesOlderThanTheHistoryAreCountedNotUsed) {
  const test::WeavingDrive d = test::weaving_drive({.duration_s = 20.0});
  pipeline::ReplayOptions o;
  o.history_s = 0.5;
  pipeline::ReplayFilter f(Filter(d.tr.truth.front(), replay_options()), o);
  const std::size_t fed = feed_late(f, d, 1.0, [](std::size_t, const Filter&) {});
  EXPECT_EQ(f.late_applied(), 0u);
  EXPECT_EQ(f.late_dropped(), fed);
  EXPECT_EQ(f.filter().stats().gnss_used, 0u);
}

TEST(ReplayFilter, WithoutHistoryALateFixIsStale) {
  const test::WeavingDrive d = test::weaving_drive({.duration_s = 20.0});
  pipeline::ReplayOptions o;
  o.history_s = 0.0;
  pipeline::ReplayFilter f(Filter(d.tr.truth.front(), replay_options()), o);
  feed_late(f, d, 0.1, [](std::size_t, const Filter&) {});
  EXPECT_EQ(f.late_applied(), 0u);
  EXPECT_GT(f.filter().stats().gnss_stale, 90u);
}
