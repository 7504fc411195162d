// Motor identification: estimates the DcMotorAxis parameters (inertia, viscous and Coulomb
// friction, torque constant = back-EMF constant, resistance, inductance; gear ratio, limits and
// the friction smoothing fixed) from a log (motor_log.hpp) by replaying the log's input
// through the same plant dynamics (log_replay.hpp) inside a Ceres problem.
//
// Problem (docs/motor-identification.md):
//   unknowns   theta_j = log p_j (positivity) for the free parameters, and the angle offset
//              theta_0 of the encoder (rad, linear)
//   residuals  r_{c,k} = (y_c(t_k) - yhat_c(t_k; theta)) / sigma_c for every sample k of every
//              logged channel c in {angle, current, velocity}; yhat_angle = theta(t_k) + theta_0
//   loss       Huber, rho(s) = s for s <= a^2, 2 a sqrt(s) - a^2 otherwise, on each residual,
//              a = huber_scale (in noise standard deviations; default 3)
//   Jacobian   CVODES forward sensitivities d x(t_k)/d theta (log_replay.hpp)
//   noise      sigma_c: given, or estimated in a first, plain least-squares pass as
//              sqrt(SSR_c / n_c * N / (N - P)) (N residuals, P unknowns), repeated once with
//              those weights when several channels are fitted; the robust pass then starts
//              from that solution
//   covariance ceres::Covariance (dense SVD) of (theta, theta_0) at the solution:
//              std(p_j) = p_j std(theta_j) (delta method), correlations of theta, and the
//              covariance of the estimates p themselves, Cov(p_a, p_b) = p_a p_b Cov(theta_a,
//              theta_b) (the delta method's first order, D Sigma_theta D with D = diag(p))
//   identifiability: a parameter is flagged when std(theta_j) > max_relative_std, when the
//              covariance is rank deficient in its direction, and pairs with |correlation| >
//              max_correlation are reported; warnings name the parameter and say why.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "identification/channel_fit.hpp"
#include "identification/motor/motor_log.hpp"
#include "identification/motor/motor_parameters.hpp"
#include "model/plants/dc_motor.hpp"

namespace saccade::identification::motor {

struct MotorIdentificationOptions {
  /// Parameters to estimate. Default: all six for a voltage input; inertia, viscous and Coulomb
  /// friction for a current command (with the torque constant fixed: see the docs).
  std::optional<std::vector<MotorParameter>> free;
  bool use_current = true;        ///< fit the current column when the log has one
  bool use_velocity = true;       ///< fit the velocity column when the log has one
  double huber_scale = 3.0;       ///< a of the Huber loss, in noise standard deviations (> 0)
  std::optional<double> angle_noise_std;     ///< rad; estimated when not given
  std::optional<double> current_noise_std;   ///< A; estimated when not given
  std::optional<double> velocity_noise_std;  ///< rad/s; estimated when not given
  double rtol = 1e-6;             ///< CVODES relative tolerance of the replay
  double atol = 1e-8;             ///< CVODES absolute tolerance of the replay (A, rad, rad/s)
  int max_iterations = 100;       ///< Ceres iterations per pass
  double max_relative_std = 0.1;  ///< identifiability threshold on std(log p)
  double max_correlation = 0.99;  ///< correlation above which a pair is reported
};

struct MotorIdentificationRequest {
  MotorLog log;
  /// Initial guess of the free parameters and value of every fixed field (gear ratio, rotor
  /// inertia, limits, friction smoothing, current-loop time constant).
  model::plants::DcMotorParams initial;
  MotorIdentificationOptions options;
};

struct ParameterEstimate {
  MotorParameter parameter = MotorParameter::kInertia;
  double initial = 0.0;
  double estimate = 0.0;
  double std = 0.0;           ///< SI units; NaN when the covariance is not available
  double relative_std = 0.0;  ///< std(log p); NaN when not available
  bool identifiable = true;
};

/// One fitted channel: "angle", "current", "velocity".
using identification::ChannelFit;

struct SolverReport {
  int iterations = 0;  ///< both passes
  double initial_cost = 0.0;
  double final_cost = 0.0;
  bool converged = false;
  std::string termination;
};

struct MotorIdentificationResult {
  std::string source;
  MotorInputKind input_kind = MotorInputKind::kVoltage;
  std::vector<double> t, input;
  model::plants::DcMotorParams params;  ///< estimates plus the fixed fields; loads with DcMotorParams::load_file
  std::vector<ParameterEstimate> estimates;
  bool covariance_available = false;
  Eigen::MatrixXd correlation;  ///< of log p, in `estimates` order (NaN if unavailable)
  Eigen::MatrixXd covariance;   ///< of the estimates p in SI units, `estimates` order (NaN if unavailable)
  double angle_offset = 0.0;    ///< rad
  double angle_offset_std = 0.0;
  std::vector<ChannelFit> channels;
  SolverReport solver;
  MotorIdentificationOptions options;
  std::vector<std::string> warnings;
};

/// Runs the identification. @throws std::invalid_argument naming the log (invalid log, no free
/// parameter, bad options; a log that cannot identify anything, saying why: the time column not
/// in seconds, a constant input, a flat angle; a fit whose estimates are non-finite, more than
/// 1e6 off their initial guess or rejected by DcMotorParams::validate) and std::runtime_error
/// if the replay fails at the initial guess.
[[nodiscard]] MotorIdentificationResult identify_motor(const MotorIdentificationRequest& request);

}  // namespace saccade::identification::motor
