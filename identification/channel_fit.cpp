// Residual figures of a fitted channel; see channel_fit.hpp.
#include "identification/channel_fit.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace saccade::identification {

double rms_about_mean(const std::vector<double>& y) {
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double s = 0.0;
  for (double v : y) s += (v - mean) * (v - mean);
  return std::sqrt(s / static_cast<double>(y.size()));
}

ChannelFit make_channel_fit(std::string name, std::string unit, std::vector<double> measured, std::vector<double> simulated,
                            double noise_std, bool noise_estimated) {
  if (measured.empty() || measured.size() != simulated.size()) {
    throw std::invalid_argument("channel fit '" + name + "': measured and simulated must be non-empty and of one size");
  }
  ChannelFit f{std::move(name), std::move(unit), std::move(measured), std::move(simulated), noise_std, noise_estimated, 0.0, 0.0};
  double ssr = 0.0;
  for (size_t k = 0; k < f.measured.size(); ++k) ssr += (f.measured[k] - f.simulated[k]) * (f.measured[k] - f.simulated[k]);
  f.rms_residual = std::sqrt(ssr / static_cast<double>(f.measured.size()));
  const double spread = rms_about_mean(f.measured);
  f.nrmse = spread > 0.0 ? f.rms_residual / spread : std::numeric_limits<double>::quiet_NaN();
  return f;
}

}  // namespace saccade::identification
