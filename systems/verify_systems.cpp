// The verify system kinds built from system definitions; see verify_systems.hpp.
#include "systems/verify_systems.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "model/recorder.hpp"
#include "verification/diagram_verification.hpp"
#include "verification/linearize.hpp"

#include "systems/oike2007/oike_verification.hpp"
#include "systems/step/servo_step_verification.hpp"
#include "systems/zhao2011/zhao_verification.hpp"

namespace saccade::systems {

model::config::ConfigDocument load_system_config(const model::config::ConfigNode& root) {
  const std::string file = root.resolve_path(root.get<std::string>("system_config"));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    root.fail("system_config", fmt::format("'{}' is not a readable file", file));
  return model::config::ConfigDocument::load_file(file);
}

model::DiagramContext copy_states(const model::Diagram& diagram, const model::Simulator& sim) {
  model::DiagramContext ctx = diagram.create_context();
  for (int k = 0; k < diagram.num_blocks(); ++k) ctx.state(k) = sim.context().state(k);
  return ctx;
}

Eigen::VectorXd record_samples(model::Simulator& sim, double T, double t0, int samples, const std::string& port,
                               const std::string& output) {
  model::Recorder rec(sim, model::Period{T, t0}, {port});
  sim.advance_to(t0 + (samples - 1) * T + 0.5 * T);
  const auto& y = rec.column(output);
  if (static_cast<int>(y.size()) != samples)
    throw std::runtime_error(fmt::format("verification: {} samples of {} recorded, {} expected", y.size(), output, samples));
  return Eigen::Map<const Eigen::VectorXd>(y.data(), samples);
}

void add_target_step(verification::VerifyOutcome& out, const verification::StateSpace& target_model,
                     double input_amplitude, const Eigen::VectorXd& simulated, double y0, double amplitude, double T,
                     const std::string& output) {
  namespace v = verification;
  const auto samples = static_cast<int>(simulated.size());
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(samples, 0.0, (samples - 1) * T);
  const Eigen::VectorXd lin = v::linear_step_samples(target_model, input_amplitude, samples);
  const Eigen::VectorXd sim = simulated.array() - y0;
  v::StepInfoOptions info;
  info.y_init = y0;
  info.reference = y0 + amplitude;
  out.linear_step = v::TimeResponse{t, (y0 + lin.array()).matrix()};
  out.nonlinear_step = v::TimeResponse{t, simulated};
  const double dc = v::remove_unused_states(target_model).dc_gain()(0, 0);
  if (out.analysis.stable && std::isfinite(dc)) {
    out.linear_step_info = v::step_info(t, out.linear_step->y, y0 + input_amplitude * dc, info);
    v::add_step_metrics(out.metrics, *out.linear_step_info, "linear_");
  }
  out.nonlinear_step_info = v::step_info(t, out.nonlinear_step->y, out.nonlinear_step->y(samples - 1), info);
  v::add_step_metrics(out.metrics, *out.nonlinear_step_info, "");
  out.step_comparison = v::compare_steps(lin, sim, amplitude, T, output + " [rad]");
  out.metrics["step_comparison_error_fraction"] = out.step_comparison->max_abs_error_fraction;
}

const std::map<std::string, verification::VerifySystemFactory>& verify_system_factories() {
  static const std::map<std::string, verification::VerifySystemFactory> factories{
      {"joint_servo", &step::make_servo_step_verification},
      {"oike2007", &oike2007::make_oike_verification},
      {"zhao2011", &zhao2011::make_zhao_verification}};
  return factories;
}

verification::VerifyConfig load_system_verify_config(const std::string& path) {
  return verification::load_verify_config(path, verify_system_factories());
}

}  // namespace saccade::systems
