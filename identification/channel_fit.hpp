// One measured channel of an identification log against the model's response at the estimate
// (the motor identification's angle, current and velocity; the PTU identification's angle and
// rate): what the reports and `saccade identify` print about the fit.
#pragma once

#include <string>
#include <vector>

namespace saccade::identification {

struct ChannelFit {
  std::string name;  ///< the log column: "angle", "current", "velocity", "rate"
  std::string unit;
  std::vector<double> measured;
  std::vector<double> simulated;  ///< at the estimate (angle includes the offset)
  double noise_std = 0.0;         ///< sigma_c used as the residual scale
  bool noise_estimated = true;
  double rms_residual = 0.0;      ///< sqrt(mean((y - yhat)^2))
  double nrmse = 0.0;             ///< ||y - yhat|| / ||y - mean(y)||; NaN for a constant channel
};

/// The fit of one channel, its rms_residual and nrmse computed from `measured` and `simulated`
/// (same size, not empty). @throws std::invalid_argument otherwise.
[[nodiscard]] ChannelFit make_channel_fit(std::string name, std::string unit, std::vector<double> measured,
                                          std::vector<double> simulated, double noise_std, bool noise_estimated);

/// sqrt(mean((y - mean(y))^2)), the spread nrmse divides by.
[[nodiscard]] double rms_about_mean(const std::vector<double>& y);

}  // namespace saccade::identification
