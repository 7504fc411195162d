// YAML, JSON, markdown and plots of a motor identification; see motor_report.hpp.
#include "identification/motor/motor_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "identification/covariance_file.hpp"
#include "model/io/gnuplot.hpp"

namespace saccade::identification::motor {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

const ParameterEstimate* find_estimate(const MotorIdentificationResult& r, MotorParameter p) {
  for (const auto& e : r.estimates) {
    if (e.parameter == p) return &e;
  }
  return nullptr;
}

/// (key, value) of every DcMotorParams field, in the header's order.
std::vector<std::pair<std::string, double>> all_fields(const model::plants::DcMotorParams& p) {
  return {{"resistance", p.resistance},
          {"inductance", p.inductance},
          {"torque_constant", p.torque_constant},
          {"gear_ratio", p.gear_ratio},
          {"rotor_inertia", p.rotor_inertia},
          {"load_inertia", p.load_inertia},
          {"viscous_friction", p.viscous_friction},
          {"coulomb_friction", p.coulomb_friction},
          {"coulomb_smoothing_speed", p.coulomb_smoothing_speed},
          {"voltage_limit", p.voltage_limit},
          {"current_limit", p.current_limit},
          {"current_loop_time_constant", p.current_loop_time_constant}};
}

std::optional<MotorParameter> estimated_by_key(const std::string& key) {
  if (key == "load_inertia") return MotorParameter::kInertia;
  return parameter_from_name(key);
}

std::string yaml_number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{:.17g}", v);
}

}  // namespace

std::string motor_params_yaml(const MotorIdentificationResult& r) {
  std::string out = fmt::format(
      "# DcMotorAxis parameters identified by `saccade identify motor` from '{}'.\n"
      "# Read by saccade::model::plants::DcMotorParams::load_file. SI units. Estimated keys carry their\n"
      "# standard deviation; load_inertia = J - N^2 rotor_inertia, with J the estimated total inertia.\n",
      r.source);
  for (const auto& [key, value] : all_fields(r.params)) {
    out += fmt::format("{}: {}", key, yaml_number(value));
    const auto p = estimated_by_key(key);
    const ParameterEstimate* e = p ? find_estimate(r, *p) : nullptr;
    if (e) {
      out += std::isfinite(e->std) ? fmt::format("  # estimated{}, std {:.3g} {}", key == "load_inertia" ? " (via J)" : "",
                                                 e->std, parameter_unit(e->parameter))
                                   : std::string("  # estimated, std unknown");
      if (!e->identifiable) out += " -- NOT IDENTIFIABLE from this log, see the report";
    } else {
      out += "  # fixed";
    }
    out += "\n";
  }
  return out;
}

std::string motor_covariance_yaml(const MotorIdentificationResult& r) {
  if (!r.covariance_available) {
    throw std::invalid_argument(fmt::format(
        "motor log '{}': no covariance to write: the problem is rank deficient (the log does not determine every free "
        "parameter; run without --covariance for the warnings that name them), so the parameters have no finite "
        "covariance: fix the undetermined ones (--free) or add excitation",
        r.source));
  }
  const size_t n = r.estimates.size();
  std::string names, mean, cov;
  for (size_t a = 0; a < n; ++a) {
    names += fmt::format("{}{}", a ? ", " : "", parameter_name(r.estimates[a].parameter));
    mean += fmt::format("{}{}", a ? ", " : "", yaml_number(r.estimates[a].estimate));
    cov += a ? ",\n             " : "";
    for (size_t b = 0; b < n; ++b)
      cov += fmt::format("{}{}", b ? ", " : "",
                         yaml_number(r.covariance(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b))));
  }
  std::string units;
  for (const auto& e : r.estimates) units += fmt::format(" {} [{}]", parameter_name(e.parameter), parameter_unit(e.parameter));
  return fmt::format(
      "# Covariance of the motor parameters identified by `saccade identify motor` from '{}'\n"
      "# (docs/motor-identification.md, section 5): the Ceres covariance of log p at the solution, mapped\n"
      "# to p by the delta method, Cov(p_a, p_b) = p_a p_b Cov(log p_a, log p_b). Read by\n"
      "# verification::load_parameter_covariance (`monte_carlo: covariance:` of a verify config). It holds the\n"
      "# noise of this log only, not the mismatch between the model and the motor. SI units:{}.\n"
      "# inertia is the total output-side inertia J = N^2 J_m + J_L.\n"
      "description: \"identified from {}\"\n"
      "parameters: [{}]\n"
      "mean: [{}]\n"
      "covariance: [{}]\n",
      r.source, units, r.source, names, mean, cov);
}

nlohmann::json motor_report_json(const MotorIdentificationResult& r) {
  nlohmann::json j;
  const double duration = r.t.back() - r.t.front();
  nlohmann::json channel_names = nlohmann::json::array();
  for (const auto& c : r.channels) channel_names.push_back(c.name);
  j["log"] = {{"source", r.source},
              {"samples", r.t.size()},
              {"duration_s", duration},
              {"sample_rate_hz", static_cast<double>(r.t.size() - 1) / duration},
              {"input", to_string(r.input_kind)},
              {"channels", channel_names}};
  j["parameters"] = nlohmann::json::array();
  for (const auto& e : r.estimates) {
    j["parameters"].push_back({{"name", parameter_name(e.parameter)},
                               {"unit", parameter_unit(e.parameter)},
                               {"estimate", e.estimate},
                               {"initial", e.initial},
                               {"std", number(e.std)},
                               {"relative_std", number(e.relative_std)},
                               {"identifiable", e.identifiable}});
  }
  nlohmann::json fixed = nlohmann::json::object();
  for (const auto& [key, value] : all_fields(r.params)) {
    const auto p = estimated_by_key(key);
    if (!(p && find_estimate(r, *p))) fixed[key] = number(value);
  }
  j["fixed"] = fixed;
  nlohmann::json names = nlohmann::json::array(), matrix = nlohmann::json::array();
  for (const auto& e : r.estimates) names.push_back(parameter_name(e.parameter));
  for (Eigen::Index a = 0; a < r.correlation.rows(); ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index b = 0; b < r.correlation.cols(); ++b) row.push_back(number(r.correlation(a, b)));
    matrix.push_back(row);
  }
  j["correlation"] = {{"names", names}, {"matrix", matrix}};
  j["covariance_available"] = r.covariance_available;
  j["angle_offset_rad"] = r.angle_offset;
  j["angle_offset_std_rad"] = number(r.angle_offset_std);
  j["channels"] = nlohmann::json::array();
  for (const auto& c : r.channels) {
    j["channels"].push_back({{"name", c.name},
                             {"unit", c.unit},
                             {"noise_std", c.noise_std},
                             {"noise_estimated", c.noise_estimated},
                             {"rms_residual", c.rms_residual},
                             {"nrmse", number(c.nrmse)}});
  }
  j["solver"] = {{"iterations", r.solver.iterations},
                 {"initial_cost", r.solver.initial_cost},
                 {"final_cost", r.solver.final_cost},
                 {"converged", r.solver.converged},
                 {"termination", r.solver.termination}};
  j["settings"] = {{"huber_scale", r.options.huber_scale},
                   {"rtol", r.options.rtol},
                   {"atol", r.options.atol},
                   {"max_relative_std", r.options.max_relative_std},
                   {"max_correlation", r.options.max_correlation}};
  j["warnings"] = r.warnings;
  return j;
}

std::string motor_report_markdown(const MotorIdentificationResult& r) {
  std::string md = fmt::format("# Motor identification\n\nLog: `{}`, {} samples over {:.4g} s, input `{}`.\n\n", r.source,
                               r.t.size(), r.t.back() - r.t.front(), to_string(r.input_kind));
  md += "## Estimates\n\n| parameter | estimate | std | relative std | initial | identifiable |\n|---|---|---|---|---|---|\n";
  for (const auto& e : r.estimates) {
    md += fmt::format("| {} [{}] | {:.6g} | {} | {} | {:.6g} | {} |\n", parameter_name(e.parameter), parameter_unit(e.parameter),
                      e.estimate, std::isfinite(e.std) ? fmt::format("{:.3g}", e.std) : "n/a",
                      std::isfinite(e.relative_std) ? fmt::format("{:.3g} %", 100 * e.relative_std) : "n/a", e.initial,
                      e.identifiable ? "yes" : "**no**");
  }
  md += fmt::format("\nAngle offset: {:.6g} rad.\n\n## Fit\n\n| channel | noise std | RMS residual | NRMSE |\n|---|---|---|---|\n",
                    r.angle_offset);
  for (const auto& c : r.channels) {
    md += fmt::format("| {} [{}] | {:.3g}{} | {:.3g} | {:.4g} |\n", c.name, c.unit, c.noise_std, c.noise_estimated ? " (estimated)" : "",
                      c.rms_residual, c.nrmse);
  }
  if (r.covariance_available) {
    md += "\n## Correlations (of log parameters)\n\n|";
    for (const auto& e : r.estimates) md += fmt::format(" | {}", parameter_name(e.parameter));
    md += " |\n|---";
    for (size_t k = 0; k < r.estimates.size(); ++k) md += "|---";
    md += "|\n";
    for (Eigen::Index a = 0; a < r.correlation.rows(); ++a) {
      md += fmt::format("| {}", parameter_name(r.estimates[static_cast<size_t>(a)].parameter));
      for (Eigen::Index b = 0; b < r.correlation.cols(); ++b) md += fmt::format(" | {:.3f}", r.correlation(a, b));
      md += " |\n";
    }
  }
  md += fmt::format("\nSolver: {} iterations, cost {:.6g} -> {:.6g}, {}.\n", r.solver.iterations, r.solver.initial_cost,
                    r.solver.final_cost, r.solver.termination);
  md += "\n## Warnings\n\n";
  if (r.warnings.empty()) md += "None.\n";
  for (const auto& w : r.warnings) md += "- " + w + "\n";
  md += "\n![measured and simulated](fit.png)\n\n![residuals](residuals.png)\n";
  return md;
}

std::string write_motor_identification(const MotorIdentificationResult& r, const std::filesystem::path& params_yaml,
                                       const std::optional<std::filesystem::path>& report_dir,
                                       const std::optional<std::filesystem::path>& covariance_yaml) {
  IdentificationOutputs out;
  out.params_file = params_yaml;
  out.params_text = motor_params_yaml(r);
  out.load_params = [](const model::config::ConfigNode& root) { (void)model::plants::DcMotorParams::from_yaml(root); };
  if (covariance_yaml) out.covariance.emplace(*covariance_yaml, motor_covariance_yaml(r));
  if (report_dir) {
    out.folder = *report_dir;
    out.more.emplace_back(*report_dir / "report.json", motor_report_json(r).dump(2) + "\n");
    out.more.emplace_back(*report_dir / "report.md", motor_report_markdown(r));
  }
  write_identification_outputs(out);
  if (!report_dir) return {};

  model::io::Figure fit{"Motor identification: measured and simulated", {}, 1000, 0};
  model::io::Figure residuals{"Motor identification: residuals (measured - simulated)", {}, 1000, 0};
  for (const auto& c : r.channels) {
    fit.panels.push_back({c.name, "t [s]", fmt::format("{} [{}]", c.name, c.unit),
                          {{r.t, c.measured, "measured", "lines"}, {r.t, c.simulated, "simulated", "lines"}}, false, false, ""});
    std::vector<double> e;
    for (size_t k = 0; k < c.measured.size(); ++k) e.push_back(c.measured[k] - c.simulated[k]);
    residuals.panels.push_back({c.name, "t [s]", fmt::format("{} residual [{}]", c.name, c.unit), {{r.t, e, "residual", "points"}},
                                false, false, ""});
  }
  std::string notes, error;
  if (!model::io::save_png(fit, (*report_dir / "fit.png").string(), &error)) notes += "fit.png not written: " + error + "\n";
  if (!model::io::save_png(residuals, (*report_dir / "residuals.png").string(), &error)) {
    notes += "residuals.png not written: " + error + "\n";
  }
  return notes;
}

}  // namespace saccade::identification::motor
