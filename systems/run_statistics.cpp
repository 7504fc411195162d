// Mean and Student-t confidence interval over runs; see run_statistics.hpp.
#include "systems/run_statistics.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <limits>
#include <numeric>

namespace saccade::systems {

double mean(const std::vector<double>& x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

std::optional<std::pair<double, double>> mean_confidence_interval(const std::vector<double>& x, double level) {
  const size_t n = x.size();
  if (n < 2 || !(level > 0.0 && level < 1.0)) return std::nullopt;
  for (double v : x) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  const double s = std::sqrt(ss / static_cast<double>(n - 1));
  const boost::math::students_t dist(static_cast<double>(n - 1));
  const double t = boost::math::quantile(dist, 0.5 * (1.0 + level));
  const double half = t * s / std::sqrt(static_cast<double>(n));
  return std::make_pair(m - half, m + half);
}

}  // namespace saccade::systems
