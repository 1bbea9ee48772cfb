// A time window of a data set (eval/dataset_window.hpp): records inside [t0, t1) kept, the
// reference one state wider on each side, and an empty or reversed window refused naming the
// caller's label.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "eval/dataset_window.hpp"

using namespace dkf;

namespace {

Dataset ramp() {
  Dataset ds;
  for (int i = 0; i < 100; ++i) {
    ImuSample s;
    s.t_s = 0.1 * i;
    ds.imu.push_back(s);
    if (i % 10 == 0) {
      GnssFix f;
      f.t_s = s.t_s;
      ds.gnss.push_back(f);
    }
    if (i % 5 == 0) {
      NavState r;
      r.t_s = s.t_s;
      ds.reference.push_back(r);
    }
  }
  return ds;
}

}  // namespace

TEST(DatasetWindow, KeepsTheWindowAndOneReferenceStateEitherSide) {
  const Dataset w = eval::slice_dataset(ramp(), 2.05, 4.05);
  ASSERT_FALSE(w.imu.empty());
  EXPECT_NEAR(w.imu.front().t_s, 2.1, 1e-12);
  EXPECT_NEAR(w.imu.back().t_s, 4.0, 1e-12);
  EXPECT_EQ(w.imu.size(), 20u);
  ASSERT_EQ(w.gnss.size(), 2u);  // 3.0 and 4.0
  EXPECT_NEAR(w.gnss.front().t_s, 3.0, 1e-12);
  // Reference every 0.5 s: 2.0 (before), 2.5 ... 4.0 inside, 4.5 (after).
  ASSERT_EQ(w.reference.size(), 6u);
  EXPECT_NEAR(w.reference.front().t_s, 2.0, 1e-12);
  EXPECT_NEAR(w.reference.back().t_s, 4.5, 1e-12);
}

TEST(DatasetWindow, RefusesAReversedOrNearlyEmptyWindowNamingTheCaller) {
  for (const auto& [t0, t1] : {std::pair{3.0, 3.0}, std::pair{5.0, 2.0}, std::pair{20.0, 30.0}}) {
    try {
      eval::slice_dataset(ramp(), t0, t1, "--train '@x'");
      FAIL() << t0 << ", " << t1;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--train '@x'"), std::string::npos) << e.what();
    }
  }
}
