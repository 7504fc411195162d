// Tests of parallel_rows (render.threads): every row is run exactly once whatever the number of
// parts, the parts are contiguous, and an exception from a worker's part reaches the caller.
#include "model/scene/row_parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace saccade::model::scene {
namespace {

TEST(RowParallel, RunsEveryRowExactlyOnce) {
  for (const int rows : {0, 1, 7, 480, 512}) {
    for (const int parts : {1, 2, 3, 8}) {
      std::vector<std::atomic<int>> count(static_cast<size_t>(rows));
      std::atomic<int> calls{0};
      parallel_rows(rows, parts, [&](int begin, int end) {
        ASSERT_LE(0, begin);
        ASSERT_LE(begin, end);
        ASSERT_LE(end, rows);
        ++calls;
        for (int r = begin; r < end; ++r) ++count[static_cast<size_t>(r)];
      });
      for (int r = 0; r < rows; ++r) EXPECT_EQ(count[static_cast<size_t>(r)].load(), 1) << rows << " rows, " << parts << " parts";
      // Fewer than two rows a part: one call on this thread.
      EXPECT_EQ(calls.load(), rows < 2 * parts ? 1 : parts) << rows << " rows, " << parts << " parts";
    }
  }
}

TEST(RowParallel, RethrowsAPartsException) {
  std::atomic<int> finished{0};
  EXPECT_THROW(parallel_rows(100, 4,
                             [&](int begin, int) {
                               if (begin >= 50) throw std::runtime_error("part failed");
                               ++finished;
                             }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 2);  // the other parts still ran to their end
}

}  // namespace
}  // namespace saccade::model::scene
