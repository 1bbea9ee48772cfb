// Work on a second thread (pipeline/batch_thread.hpp, sink_thread.hpp): every item reaches the
// work in the order pushed, across batches; what the work throws comes back to the pushing side;
// a thread dropped without finish() stops.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "pipeline/batch_thread.hpp"
#include "pipeline/sink_thread.hpp"

using namespace dkf;

TEST(BatchThread, EveryItemInOrderAcrossBatches) {
  std::vector<int> seen;
  pipeline::BatchThread<int> t([&seen](int& v) { seen.push_back(v); }, 7, 2);
  for (int i = 0; i < 1000; ++i) t.push(int(i));
  t.finish();
  ASSERT_EQ(seen.size(), 1000u);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(BatchThread, WhatTheWorkThrowsReachesThePushingSide) {
  pipeline::BatchThread<int> t(
      [](int& v) {
        if (v == 50) throw std::runtime_error("disk full at 50");
      },
      4, 2);
  EXPECT_THROW(
      {
        for (int i = 0; i < 10000; ++i) t.push(int(i));
        t.finish();
      },
      std::runtime_error);
}

TEST(BatchThread, DroppedWithoutFinishStops) {
  int n = 0;
  {
    pipeline::BatchThread<int> t([&n](int&) { ++n; }, 4, 2);
    for (int i = 0; i < 100; ++i) t.push(int(i));
  }  // the destructor joins: no thread left touching n
  EXPECT_LE(n, 100);
}

TEST(SinkThread, TheSinkSeesEveryEpochInOrder) {
  std::vector<double> t_seen;
  std::vector<bool> valid_seen;
  pipeline::SinkThread sink([&](const filter::EpochRecord& r, const pipeline::EpochError& e) {
    t_seen.push_back(r.t_s);
    valid_seen.push_back(e.valid);
  });
  for (int i = 0; i < 500; ++i) {
    filter::EpochRecord r;
    r.t_s = 0.01 * i;
    pipeline::EpochError e;
    e.valid = i % 3 == 0;
    sink.push(r, e);
  }
  sink.finish();
  ASSERT_EQ(t_seen.size(), 500u);
  for (int i = 0; i < 500; ++i) {
    ASSERT_EQ(t_seen[static_cast<std::size_t>(i)], 0.01 * i);
    ASSERT_EQ(valid_seen[static_cast<std::size_t>(i)], i % 3 == 0);
  }
}
