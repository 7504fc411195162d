// Statistics over repeated runs of an experiment (`runs: N`): the mean of a figure over the runs
// and its two-sided Student-t confidence interval, as summary.json reports them
// (e.g. table1.method3.avg_deg and table1.method3.avg_deg_ci95).
#pragma once

#include <optional>
#include <utility>
#include <vector>

namespace saccade::systems {

/// Mean of x (NaN for an empty x).
[[nodiscard]] double mean(const std::vector<double>& x);

/// The two-sided confidence interval of the mean of x at `level` (0.95: the 95 % interval):
/// mean -/+ t_{(1 + level)/2, n-1} s / sqrt(n), s the sample standard deviation (n - 1 in the
/// denominator) and t the Student-t quantile with n - 1 degrees of freedom (Boost.Math).
/// Empty for n < 2 (one run has no spread) or a non-finite x.
[[nodiscard]] std::optional<std::pair<double, double>> mean_confidence_interval(const std::vector<double>& x,
                                                                               double level = 0.95);

}  // namespace saccade::systems
