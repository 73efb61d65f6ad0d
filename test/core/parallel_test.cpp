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

TEST(Parallel, MaxOverSharesEqualsOneSerialPassForAnySplit) {
  // 10 cells, items k -> cell k % 10 with value (k * 7919) % 1000: each thread's share raises its
  // own copy, and the merge gives the serial maxima; cells no item reaches keep their value.
  const std::size_t n = 997;
  std::vector<int> serial(12, -5);
  for (std::size_t k = 0; k < n; ++k) serial[k % 10] = std::max(serial[k % 10], static_cast<int>(k * 7919 % 1000));
  for (unsigned threads : {1u, 2u, 3u}) {
    std::vector<int> cells(12, -5);
    maxOverShares(cells, -5, n, threads, [&](std::vector<int>& c, std::size_t lo, std::size_t hi) {
      for (std::size_t k = lo; k < hi; ++k) c[k % 10] = std::max(c[k % 10], static_cast<int>(k * 7919 % 1000));
    });
    EXPECT_EQ(cells, serial) << threads << " threads";
  }
}
