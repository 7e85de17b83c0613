#include "takeoff/core/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace takeoff {
namespace {

TEST(ParallelFor, VisitsEveryItemExactlyOnce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = std::uniform_int_distribution<int>(0, 1000)(rng);
    const int chunk = std::uniform_int_distribution<int>(1, 64)(rng);
    std::vector<std::atomic<int>> visits(n);
    ParallelFor(n, chunk, 0, [&](int, int begin, int end) {
      for (int i = begin; i < end; ++i) visits[i].fetch_add(1);
    });
    for (int i = 0; i < n; ++i) ASSERT_EQ(visits[i].load(), 1) << "item " << i;
  }
}

TEST(ParallelFor, ChunksDoNotDependOnThreadCount) {
  auto chunk_sums = [](int threads) {
    std::vector<long> sums(NumChunks(999, 37), 0);
    ParallelFor(999, 37, threads, [&](int chunk, int begin, int end) {
      for (int i = begin; i < end; ++i) sums[chunk] += static_cast<long>(i) * i;
    });
    return sums;
  };
  EXPECT_EQ(chunk_sums(1), chunk_sums(2));
  EXPECT_EQ(chunk_sums(1), chunk_sums(8));
}

TEST(ParallelFor, RethrowsTheBodysExceptionAfterTheJoin) {
  std::atomic<int> finished{0};
  EXPECT_THROW(ParallelFor(100, 1, 0,
                           [&](int chunk, int, int) {
                             finished.fetch_add(1);
                             if (chunk == 13) throw std::runtime_error("chunk 13");
                           }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 100);
}

TEST(ParallelFor, EmptyRangeCallsNothing) {
  bool called = false;
  ParallelFor(0, 4, 0, [&](int, int, int) { called = true; });
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace takeoff
