// The configs of `saccade verify CONFIG.yaml`: which loop to verify, how it is linearised and
// simulated, its spec and an optional Monte Carlo sweep; and the evaluation of one (nominal or
// sampled) set of plant parameters into margins and step metrics. docs/verification.md
// describes the file format and every modelling decision.
//
// Systems (key `system`):
//   joint_servo, oike2007, zhao2011  built from a system definition: the system config the
//                file names builds the system's own diagram, linearised block by block at the
//                operating point the file names (diagram_linearization.hpp) and simulated;
//                registered by the caller (systems/verify_systems.hpp), since the system
//                definitions live above this library.
//   lti          the direct-LTI loop of lti_config.hpp (users' own loops).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/config/yaml_config.hpp"
#include "model/plants/dc_motor.hpp"
#include "verification/diagram_verification.hpp"
#include "verification/loop_analysis.hpp"
#include "verification/monte_carlo.hpp"
#include "verification/spec.hpp"
#include "verification/step_info.hpp"
#include "verification/step_response.hpp"

namespace saccade::verification {

/// What one evaluation of a system gives.
struct VerifyOutcome {
  LoopTransfer loop;
  LoopAnalysis analysis;                    ///< margins and poles of L under unity feedback
  std::string step_label;                   ///< e.g. "pan angle [rad] for a 0.1745 rad reference step"
  std::optional<TimeResponse> linear_step;  ///< the linear model's reference step (output units)
  std::optional<StepInfo> linear_step_info;
  std::optional<TimeResponse> nonlinear_step;  ///< the simulated step (joint_servo only)
  std::optional<StepInfo> nonlinear_step_info;
  std::map<std::string, double> metrics;    ///< by spec metric name (docs/verification.md)
  std::vector<std::string> notes;           ///< model description for the report
  /// The linear model's small step next to the nonlinear simulation of the same diagram
  /// (systems built from their definition).
  std::optional<StepComparison> step_comparison;
};

/// One configured system; evaluate() is const and thread-safe (Monte Carlo calls it
/// concurrently).
class VerifySystem {
 public:
  virtual ~VerifySystem() = default;
  /// "joint_servo", "oike2007", "zhao2011" or "lti".
  [[nodiscard]] virtual std::string kind() const = 0;
  /// Names a Monte Carlo sample may set (e.g. DcMotorParams fields).
  [[nodiscard]] virtual std::vector<std::string> parameter_names() const = 0;
  /// Evaluates with `parameters` replacing the nominal values (empty: nominal).
  /// @throws std::invalid_argument for an unknown parameter name or invalid sampled values.
  [[nodiscard]] virtual VerifyOutcome evaluate(const ParameterSample& parameters) const = 0;
};

// ---- helpers for VerifySystem implementations --------------------------------------------

/// The names a Monte Carlo sample of a motor may set: the DcMotorParams fields
/// (model/plants/dc_motor.hpp) and `inertia`, the total output-side inertia J that motor
/// identification estimates (identification/motor/motor_parameters.hpp), so that its
/// covariance file (`saccade identify motor --covariance`) is sampled as written.
std::vector<std::string> motor_parameter_names();
/// `p` with the fields named in `sample` replaced, validated. `inertia` J (applied after the
/// fields, so a sampled gear ratio or rotor inertia counts) sets
///   load_inertia = J - N^2 J_m - external_inertia,
/// external_inertia being the part of J that the plant around the motor adds itself (the
/// camera head a PanTiltPlatform carries; 0 for a bare DcMotorAxis).
/// @throws std::invalid_argument for an unknown name or invalid values (a J below
///         N^2 J_m + external_inertia among them).
model::plants::DcMotorParams with_motor_parameters(model::plants::DcMotorParams p, const ParameterSample& sample,
                                                   double external_inertia = 0.0);
/// Step metrics under their spec names (rise_time_s, overshoot_pct, ...) with `prefix`
/// ("" for the nonlinear simulation, "linear_" for the linear model).
void add_step_metrics(std::map<std::string, double>& metrics, const StepInfo& s, const std::string& prefix);
/// loop_metrics without the step metrics of L / (1 + L) (for a loop whose reference step is a
/// different closed loop, e.g. a servo whose derivative acts on the measurement only).
std::map<std::string, double> margin_metrics(const LoopAnalysis& a);

/// A loaded CONFIG.yaml.
struct VerifyConfig {
  std::string source;
  std::string description;
  std::shared_ptr<const VerifySystem> system;
  std::vector<SpecLine> spec;
  std::optional<MonteCarloSpec> monte_carlo;
  std::optional<double> min_fraction_passing;  ///< monte_carlo.min_fraction_passing
};

/// Builds the VerifySystem of a `system:` kind from the config's root (it reads its own keys;
/// the loader checks afterwards that every key was used).
/// @throws model::config::ConfigError naming the file and key.
using VerifySystemFactory = std::function<std::shared_ptr<const VerifySystem>(const model::config::ConfigNode& root)>;

/// Reads and validates the whole file (unknown keys are errors). Relative file names inside
/// (axis.file, system_config, monte_carlo.covariance) are relative to the config's folder.
/// `systems` adds the kinds built from system definitions (systems/verify_systems.hpp); the
/// kind lti is this library's.
/// @throws model::config::ConfigError naming the file and key.
VerifyConfig load_verify_config(const std::string& path, const std::map<std::string, VerifySystemFactory>& systems = {});

/// The nominal verification: evaluate({}) and the spec verdict.
struct Verification {
  VerifyOutcome outcome;
  std::vector<SpecResult> spec;
  bool passed;
};

/// @throws std::invalid_argument naming the file and the line when a spec line names a metric
///         the system does not provide.
Verification verify(const VerifyConfig& config);

/// The Monte Carlo sweep of the config (its samples, or `samples_override` > 0), one shard,
/// on `jobs` threads (0 = all cores). @throws std::invalid_argument if the config has none.
MonteCarloRun run_config_monte_carlo(const VerifyConfig& config, Shard shard = {}, int jobs = 0,
                                     int samples_override = 0);

}  // namespace saccade::verification
