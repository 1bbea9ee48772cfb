#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/exact_median.hpp"
#include "filter/time_screen.hpp"

using namespace dkf;
using namespace dkf::filter;

namespace {
ImuSample rec(double t, double v) {
  return {t, ImuSample::Kind::kRate, Eigen::Vector3d(v, 0.1 * v * v, 0.01),
          Eigen::Vector3d(0.2, v * v, -9.8)};
}
}  // namespace

TEST(TimeScreen, DropsBackwardAndDuplicateRecordsAndReportsGaps) {
  std::vector<ImuSample> in;
  for (int i = 0; i < 10; ++i) in.push_back(rec(0.01 * i, std::sin(i)));
  in.push_back(rec(0.05, 1.0));  // backward
  in.push_back(rec(0.09, 1.0));  // duplicate of the last kept time
  in.push_back(rec(1.70, 0.3));  // gap of 1.61 s
  in.push_back(rec(1.71, 0.5));
  TimeReport rep;
  const auto out = screen_imu_times(in, 0.25, rep);
  EXPECT_EQ(rep.input_records, 14u);
  EXPECT_EQ(rep.backward, 1u);
  EXPECT_EQ(rep.duplicate, 1u);
  EXPECT_EQ(rep.gaps, 1u);
  EXPECT_NEAR(rep.longest_gap_s, 1.61, 1e-12);
  EXPECT_EQ(out.size(), 12u);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_GT(out[i].t_s, out[i - 1].t_s);
  EXPECT_NEAR(rep.median_dt_s, 0.01, 1e-12);
}

TEST(TimeScreen, InterpolatedRunsAreRecognisedAsAGap) {
  std::vector<ImuSample> in;
  for (int i = 0; i < 10; ++i) in.push_back(rec(0.1 * i, std::sin(i)));
  // A resampler filled 1.0..2.0 s with a straight line between the samples at 0.9 and 2.0 s.
  const ImuSample a = in.back(), b = rec(2.0, 0.7);
  for (int i = 1; i < 11; ++i) {
    const double w = i / 11.0;
    ImuSample s = a;
    s.t_s = a.t_s + w * (b.t_s - a.t_s);
    s.gyro_b = (1 - w) * a.gyro_b + w * b.gyro_b;
    s.accel_b = (1 - w) * a.accel_b + w * b.accel_b;
    in.push_back(s);
  }
  in.push_back(b);
  for (int i = 1; i < 5; ++i) in.push_back(rec(2.0 + 0.1 * i, std::cos(i)));
  TimeReport rep;
  const auto out = screen_imu_times(in, 0.25, rep);
  EXPECT_EQ(rep.synthetic, 10u);
  EXPECT_EQ(rep.gaps, 1u);
  // Real data is never that straight: nothing else was dropped.
  EXPECT_EQ(out.size(), in.size() - 10);
  TimeReport off;
  EXPECT_EQ(screen_imu_times(in, 0.25, off, 0).size(), in.size());
}

// The screening's and the planning pass's median time step: what std::nth_element gives on the
// whole stream, for streams with many repeated values (a logger's jittered time steps).
TEST(ExactMedian, EqualsNthElementOnTheWholeStream) {
  std::mt19937_64 rng(7);
  for (int n : {1, 2, 3, 10, 1001, 20000}) {
    std::uniform_int_distribution<int> tick(-40, 40);
    std::vector<double> all;
    ExactMedian m;
    for (int i = 0; i < n; ++i) {
      const double x = 0.01 + 1e-6 * tick(rng);
      all.push_back(x);
      m.add(x);
    }
    std::nth_element(all.begin(), all.begin() + n / 2, all.end());
    EXPECT_EQ(m.value(), all[n / 2]) << n;
    EXPECT_EQ(m.size(), static_cast<std::size_t>(n));
    EXPECT_LE(m.distinct(), 81u);
  }
}

// Nearly every value distinct (the table grows many times and probes past collisions), negative
// values among them, and values that differ in their last bits only.
TEST(ExactMedian, EqualsNthElementWithThousandsOfDistinctValues) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> jitter(0.0, 1e-5);
  for (int n : {5000, 50001}) {
    std::vector<double> all;
    ExactMedian m;
    double t = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t_next = t + 0.01 + jitter(rng);
      const double x = i % 97 == 0 ? -(t_next - t) : t_next - t;
      t = t_next;
      all.push_back(x);
      m.add(x);
      if (i % 5 == 0) {
        const double y = std::nextafter(x, 1.0);
        all.push_back(y);
        m.add(y);
      }
    }
    const std::size_t k = all.size() / 2;
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
    EXPECT_EQ(m.value(), all[k]) << n;
    EXPECT_EQ(m.size(), all.size());
    EXPECT_GT(m.distinct(), static_cast<std::size_t>(n) / 2);
  }
}

TEST(ExactMedian, EmptyIsZeroAndSignedZerosAreOneValue) {
  ExactMedian m;
  EXPECT_EQ(m.value(), 0.0);
  m.add(-0.0);
  m.add(0.0);
  m.add(1.0);
  EXPECT_EQ(m.distinct(), 2u);
  EXPECT_EQ(m.value(), 0.0);
}
