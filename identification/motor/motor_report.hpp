// The outputs of `saccade identify motor`: the identified parameters as a YAML file that
// DcMotorParams::load_file reads directly, and a report (report.json, report.md, fit.png with
// measured against simulated channels, residuals.png).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "identification/motor/identify_motor.hpp"

namespace saccade::identification::motor {

/// The parameters YAML: every DcMotorParams key (estimated and fixed), 17 significant digits,
/// with a comment per estimated key giving its standard deviation.
[[nodiscard]] std::string motor_params_yaml(const MotorIdentificationResult& result);

/// The covariance of the estimates (delta method, identify_motor.hpp) in the format that
/// verification::load_parameter_covariance reads (verification/monte_carlo.hpp):
///   parameters: [inertia, viscous_friction, ...]   identification names (parameter_name);
///                                                  inertia is the total J = N^2 J_m + J_L
///   mean: [...]                                    the estimates, SI, 17 significant digits
///   covariance: [...]                              row-major n x n, SI
///   description: "..."                             the log it came from
/// @throws std::invalid_argument naming the log when the covariance is not available
///         (rank-deficient problem: the log does not determine every free parameter).
[[nodiscard]] std::string motor_covariance_yaml(const MotorIdentificationResult& result);

/// The report. Keys (SI units):
///   log {source, samples, duration_s, sample_rate_hz, input, channels[]}
///   parameters[] {name, unit, estimate, initial, std, relative_std, identifiable}
///   fixed {every DcMotorParams key that was not estimated: value}
///   correlation {names[], matrix[][]}, covariance_available
///   angle_offset_rad, angle_offset_std_rad
///   channels[] {name, unit, noise_std, noise_estimated, rms_residual, nrmse}
///   solver {iterations, initial_cost, final_cost, converged, termination}
///   settings {huber_scale, rtol, atol, max_relative_std, max_correlation}
///   warnings[]
/// NaN figures are written as null.
[[nodiscard]] nlohmann::json motor_report_json(const MotorIdentificationResult& result);

/// The same figures as a readable markdown page.
[[nodiscard]] std::string motor_report_markdown(const MotorIdentificationResult& result);

/// Writes `params_yaml`, when given `covariance_yaml` (motor_covariance_yaml) and, when
/// `report_dir` is given, report.json and report.md in it (created if missing) so that all or
/// none are replaced, then the two plots (fit.png, residuals.png; a missing gnuplot is
/// reported in the return value, never an error).
/// @returns notes about plots that could not be written (empty if none).
/// @throws std::runtime_error naming the file that could not be written; std::invalid_argument
///         (nothing written) when a covariance file is asked for and not available.
std::string write_motor_identification(const MotorIdentificationResult& result, const std::filesystem::path& params_yaml,
                                       const std::optional<std::filesystem::path>& report_dir,
                                       const std::optional<std::filesystem::path>& covariance_yaml = std::nullopt);

}  // namespace saccade::identification::motor
