// YAML outputs of a PTU identification; see ptu_report.hpp.
#include "identification/ptu/ptu_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "identification/covariance_file.hpp"

namespace saccade::identification::ptu {

namespace {
std::string number(double v) { return fmt::format("{:.17g}", v); }
}  // namespace

std::string ptu_params_yaml(const PtuIdentificationResult& r) {
  const auto& p = r.params;
  const std::string tau_std = std::isfinite(r.servo_time_constant_std) ? fmt::format("{:.3g} s", r.servo_time_constant_std) : "unknown";
  const std::string l_std = std::isfinite(r.latency_std) ? fmt::format("{:.3g} s", r.latency_std) : "unknown";
  return fmt::format(
      "# PTU velocity unit identified by `saccade identify ptu` from '{}'.\n"
      "# Read by saccade::model::plants::PtuVelocityUnitParams::from_yaml (a `ptu:` section). SI units.\n"
      "servo_time_constant: {}  # estimated, std {}\n"
      "max_speed: {}  # fixed\n"
      "max_acceleration: {}  # fixed\n"
      "latency: {}  # estimated {:.6g} s (std {}), rounded to whole delay_step slots\n"
      "delay_step: {}  # fixed\n",
      r.source, number(p.servo_time_constant), tau_std, number(p.max_speed), number(p.max_acceleration), number(p.latency),
      r.latency, l_std, number(p.delay_step));
}

std::string ptu_covariance_yaml(const PtuIdentificationResult& r, const std::string& command) {
  if (!r.covariance_available) {
    throw std::invalid_argument(fmt::format(
        "PTU log '{}': no covariance to write: the problem is rank deficient (the log does not separate the servo time "
        "constant from the latency; run without --covariance for the warnings), so the parameters have no finite "
        "covariance: hold each step for several time constants",
        r.source));
  }
  const auto& c = r.covariance;
  return fmt::format(
      "# Covariance of the PTU velocity unit's servo time constant and command latency identified by\n"
      "# `saccade identify ptu` from '{}' (docs/ptu-identification.md): the Ceres covariance of\n"
      "# (tau, L) at the solution of the lag-and-delay fit ({} command steps, peak demanded\n"
      "# acceleration {:.4g} rad/s^2). L is the continuous delay the fit estimates (the unit's delay line\n"
      "# holds whole slots: a log synchronised with them gives N slots exactly). Read by\n"
      "# verification::load_parameter_covariance (`monte_carlo: covariance:` of a verify config). It holds the\n"
      "# noise of this log only, not the mismatch between the model and the unit. SI units: servo_time_constant [s]\n"
      "# latency [s].{}\n"
      "description: \"identified from {}\"\n"
      "parameters: [servo_time_constant, latency]\n"
      "mean: [{}, {}]\n"
      "covariance: [{}, {},\n"
      "             {}, {}]\n",
      r.source, r.command_steps, r.peak_acceleration, command.empty() ? "" : fmt::format("\n# Regenerate: {}", command),
      r.source, number(r.servo_time_constant), number(r.latency), number(c(0, 0)), number(c(0, 1)), number(c(1, 0)),
      number(c(1, 1)));
}

void write_ptu_identification(const PtuIdentificationResult& r, const std::filesystem::path& params_yaml,
                              const std::optional<std::filesystem::path>& covariance_yaml, const std::string& command) {
  IdentificationOutputs out;
  out.params_file = params_yaml;
  out.params_text = ptu_params_yaml(r);
  out.load_params = [](const model::config::ConfigNode& root) { (void)model::plants::PtuVelocityUnitParams::from_yaml(root); };
  if (covariance_yaml) out.covariance.emplace(*covariance_yaml, ptu_covariance_yaml(r, command));
  write_identification_outputs(out);
}

}  // namespace saccade::identification::ptu
