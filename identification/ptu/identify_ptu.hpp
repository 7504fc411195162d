// PTU identification: estimates the two parameters of the PTU velocity unit's linearised loop
// (model/plants/ptu_velocity_unit.hpp), the velocity servo's time constant tau and the command
// latency L, from a velocity-step log (ptu_log.hpp) in a Ceres problem, with their covariance
// in the Monte Carlo format of `saccade verify` (verification/monte_carlo.hpp).
//
// Problem (docs/ptu-identification.md):
//   unknowns   (tau, L) in seconds, bounded below (tau >= 1e-6 s, L >= 0), and the angle offset
//              q_0 = q(t_0) (rad, linear)
//   model      lag_delay_response.hpp: the logged command delayed by a continuous L, then the
//              first-order lag, solved exactly; yhat_angle = q(t_k) + q_0, yhat_rate = v(t_k)
//   residuals  r_{c,k} = (y_c(t_k) - yhat_c(t_k)) / sigma_c, c in {angle, rate (when logged)}
//   Jacobian   automatic differentiation of the model (ceres::Jet)
//   noise      sigma_c: given, or estimated from a first pass as sqrt(SSR_c / n_c * N / (N - P))
//              (N residuals, P = 3 unknowns), a second pass with those weights when both
//              channels are fitted, and the final estimate from the last solution
//   covariance ceres::Covariance (dense SVD) of (tau, L, q_0) at the solution: the noise of this
//              log only, not the mismatch between the model and the unit
// What L estimates: the unit's delay line holds the command for N whole slots h (1/300 s); a
// command that changes on the slot grid (the 30 Hz controller, or a log synchronised with the
// unit's cycle) is delayed by exactly N h, which the continuous L then estimates; a command
// changing between slot instants waits for the next one, so the fit estimates N h plus the mean
// wait of the log's changes (up to h).
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "identification/channel_fit.hpp"
#include "identification/ptu/ptu_log.hpp"
#include "model/plants/ptu_velocity_unit.hpp"

namespace saccade::identification::ptu {

struct PtuIdentificationOptions {
  bool use_rate = true;                   ///< fit the rate column when the log has one
  std::optional<double> angle_noise_std;  ///< rad; estimated when not given
  std::optional<double> rate_noise_std;   ///< rad/s; estimated when not given
  int max_iterations = 100;               ///< Ceres iterations per pass
  double max_relative_std = 0.1;          ///< identifiability threshold on std(p) / p
  double max_correlation = 0.99;          ///< correlation above which the pair is reported
};

struct PtuIdentificationRequest {
  PtuLog log;
  /// servo_time_constant and latency: the initial guess (the latency need not be on the delay
  /// grid here); max_speed and max_acceleration: the unit's limits the log must stay within;
  /// delay_step: the grid of the latency written to the parameters file.
  model::plants::PtuVelocityUnitParams initial;
  PtuIdentificationOptions options;
};


struct PtuIdentificationResult {
  std::string source;
  double servo_time_constant = 0.0;  ///< tau [s]
  double latency = 0.0;              ///< L [s], continuous
  double angle_offset = 0.0;         ///< q_0 [rad]
  bool covariance_available = false;
  Eigen::Matrix2d covariance;        ///< of (tau, L) [s^2]; NaN if unavailable
  double servo_time_constant_std = 0.0, latency_std = 0.0, correlation = 0.0;  ///< NaN if unavailable
  /// max |w - v| / tau of the fitted response: the acceleration it asks of the servo [rad/s^2].
  double peak_acceleration = 0.0;
  int command_steps = 0;             ///< changes of the command in the log
  model::plants::PtuVelocityUnitParams params;  ///< initial with tau and L (rounded to delay_step) estimated
  std::vector<ChannelFit> channels;  ///< "angle", "rate"
  int iterations = 0;
  bool converged = false;
  std::string termination;
  std::vector<std::string> warnings;
};

/// Runs the identification. @throws std::invalid_argument naming the log: an invalid log or
/// options, a log that cannot identify the parameters, saying why (t not in seconds, a command
/// that never changes, a flat angle, a command above max_speed, a fitted response that asks
/// more than max_acceleration of the servo, so that the limit the linear model leaves out was
/// active), or a fit whose estimates are non-finite or more than 1e6 off their guess.
[[nodiscard]] PtuIdentificationResult identify_ptu(const PtuIdentificationRequest& request);

}  // namespace saccade::identification::ptu
