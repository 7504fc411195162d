// The mean and Student-t interval over runs against hand calculations (t quantiles from a table).
#include <gtest/gtest.h>

#include <cmath>

#include "systems/run_statistics.hpp"

namespace saccade::systems {
namespace {

// x = 1, 2, 3: mean 2, s = 1, t_{0.975, 2} = 4.302653 (table), half width 4.302653 / sqrt(3) = 2.484138.
TEST(RunStatistics, StudentTIntervalOfThreeRuns) {
  const auto ci = mean_confidence_interval({1.0, 2.0, 3.0});
  ASSERT_TRUE(ci);
  EXPECT_NEAR(ci->first, 2.0 - 2.484138, 1e-6);
  EXPECT_NEAR(ci->second, 2.0 + 2.484138, 1e-6);
  EXPECT_DOUBLE_EQ(mean({1.0, 2.0, 3.0}), 2.0);
}

// x = 0, 2: mean 1, s = sqrt(2), t_{0.975, 1} = 12.706205, half width 12.706205 sqrt(2) / sqrt(2).
TEST(RunStatistics, StudentTIntervalOfTwoRuns) {
  const auto ci = mean_confidence_interval({0.0, 2.0});
  ASSERT_TRUE(ci);
  EXPECT_NEAR(ci->first, 1.0 - 12.706205, 1e-6);
  EXPECT_NEAR(ci->second, 1.0 + 12.706205, 1e-6);
}

TEST(RunStatistics, NoIntervalFromOneRunOrNaN) {
  EXPECT_FALSE(mean_confidence_interval({0.5}));
  EXPECT_FALSE(mean_confidence_interval({0.5, std::nan("")}));
  EXPECT_TRUE(std::isnan(mean({})));
}

}  // namespace
}  // namespace saccade::systems
