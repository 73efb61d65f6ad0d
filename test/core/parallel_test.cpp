// The library's thread helper (src/core/parallel.hpp): every share runs once, the shares tile the
// range, and an exception on any thread reaches the caller.
#include "core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

using namespace torrt::detail;

TEST(Parallel, EveryShareRunsOnceAndTheSharesTileTheRange) {
  for (unsigned threads : {1u, 2u, 3u, 7u}) {
    std::vector<std::atomic<int>> ran(threads);
    std::vector<Share> shares(threads);
    runThreads(threads, [&](unsigned t) {
      ++ran[t];
      shares[t] = shareOf(1001, t, threads);
    });
    std::size_t next = 0;
    for (unsigned t = 0; t < threads; ++t) {
      EXPECT_EQ(ran[t].load(), 1) << "thread " << t << " of " << threads;
      EXPECT_EQ(shares[t].lo, next);
      EXPECT_GE(shares[t].hi, shares[t].lo);
      next = shares[t].hi;
    }
    EXPECT_EQ(next, 1001u);
  }
}

TEST(Parallel, AnExceptionOnAnyThreadReachesTheCaller) {
  std::atomic<int> finished{0};
  EXPECT_THROW(runThreads(2,
                          [&](unsigned t) {
                            if (t == 1) throw std::runtime_error("thread 1");
                            ++finished;
                          }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 1);  // thread 0 ran to its end; all were joined before the throw
  EXPECT_THROW(runThreads(1, [](unsigned) { throw std::logic_error("here"); }), std::logic_error);
}

TEST(Parallel, SmallPassesStayOnOneThread) {
  EXPECT_EQ(passThreads(999, 1000), 1u);
  EXPECT_GE(passThreads(1000, 1000), 1u);
  EXPECT_LE(passThreads(1000, 1000), 2u);
}
