// Loading and evaluation of `saccade verify` configs; see verify_config.hpp.
#include "verification/verify_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "model/plants/dc_motor.hpp"
#include "verification/lti_config.hpp"

namespace saccade::verification {

using model::config::ConfigDocument;
using model::config::ConfigNode;
using model::plants::DcMotorParams;

namespace {

const std::vector<std::pair<std::string, double DcMotorParams::*>>& motor_fields() {
  static const std::vector<std::pair<std::string, double DcMotorParams::*>> fields{
      {"resistance", &DcMotorParams::resistance},
      {"inductance", &DcMotorParams::inductance},
      {"torque_constant", &DcMotorParams::torque_constant},
      {"gear_ratio", &DcMotorParams::gear_ratio},
      {"rotor_inertia", &DcMotorParams::rotor_inertia},
      {"load_inertia", &DcMotorParams::load_inertia},
      {"viscous_friction", &DcMotorParams::viscous_friction},
      {"coulomb_friction", &DcMotorParams::coulomb_friction},
      {"coulomb_smoothing_speed", &DcMotorParams::coulomb_smoothing_speed},
      {"voltage_limit", &DcMotorParams::voltage_limit},
      {"current_limit", &DcMotorParams::current_limit},
      {"current_loop_time_constant", &DcMotorParams::current_loop_time_constant}};
  return fields;
}

}  // namespace

/// The identification's name of the total inertia J = N^2 J_m + J_L (motor_parameters.hpp).
constexpr const char* kTotalInertia = "inertia";

std::vector<std::string> motor_parameter_names() {
  std::vector<std::string> out;
  for (const auto& [name, member] : motor_fields()) out.push_back(name);
  out.emplace_back(kTotalInertia);
  return out;
}

DcMotorParams with_motor_parameters(DcMotorParams p, const ParameterSample& sample, double external_inertia) {
  for (const auto& entry : sample) {  // not a structured binding: clang 14 cannot capture one
    const auto& name = entry.first;
    const auto& value = entry.second;
    if (name == kTotalInertia) continue;
    const auto& f = motor_fields();
    const auto it = std::find_if(f.begin(), f.end(), [&](const auto& e) { return e.first == name; });
    if (it == f.end()) throw std::invalid_argument(fmt::format("'{}' is not a DcMotorParams field", name));
    p.*(it->second) = value;
  }
  if (const auto j = sample.find(kTotalInertia); j != sample.end()) {
    if (sample.count("load_inertia"))
      throw std::invalid_argument("a sample sets both 'inertia' (the total J) and 'load_inertia': give one");
    const double fixed = p.gear_ratio * p.gear_ratio * p.rotor_inertia + external_inertia;
    if (!(j->second > fixed))
      throw std::invalid_argument(fmt::format("inertia J = {:g} kg m^2 is not above the rotor's and the plant's share "
                                              "N^2 J_m + {:g} = {:g} kg m^2", j->second, external_inertia, fixed));
    p.load_inertia = j->second - fixed;
  }
  p.validate();
  return p;
}

void add_step_metrics(std::map<std::string, double>& m, const StepInfo& s, const std::string& prefix) {
  m[prefix + "rise_time_s"] = s.rise_time;
  m[prefix + "settling_time_s"] = s.settling_time;
  m[prefix + "settling_min"] = s.settling_min;
  m[prefix + "settling_max"] = s.settling_max;
  m[prefix + "overshoot_pct"] = s.overshoot_pct;
  m[prefix + "undershoot_pct"] = s.undershoot_pct;
  m[prefix + "peak"] = s.peak;
  m[prefix + "peak_time_s"] = s.peak_time;
  m[prefix + "steady_state_value"] = s.steady_state_value;
  m[prefix + "steady_state_error"] = s.steady_state_error;
}

std::map<std::string, double> margin_metrics(const LoopAnalysis& a) {
  std::map<std::string, double> m = loop_metrics(a);
  for (const char* key : {"rise_time_s", "settling_time_s", "settling_min", "settling_max", "overshoot_pct",
                          "undershoot_pct", "peak", "peak_time_s", "steady_state_value", "steady_state_error"})
    m.erase(key);
  return m;
}

namespace {

class LtiSystem final : public VerifySystem {
 public:
  explicit LtiSystem(LtiLoopConfig config) : config_(std::move(config)) {}
  [[nodiscard]] std::string kind() const override { return "lti"; }
  [[nodiscard]] std::vector<std::string> parameter_names() const override { return {"gain", "delay"}; }
  [[nodiscard]] VerifyOutcome evaluate(const ParameterSample& parameters) const override {
    double gain = 1.0, delay = config_.loop.delay();
    for (const auto& [name, value] : parameters) {
      if (name == "gain") {
        gain = value;
      } else if (name == "delay") {
        if (config_.loop.is_discrete())
          throw std::invalid_argument("'delay' can be sampled only for a continuous loop");
        if (!(value >= 0.0)) throw std::invalid_argument(fmt::format("sampled delay {} s is negative", value));
        delay = value;
      } else {
        throw std::invalid_argument(fmt::format("'{}' is not a parameter of an lti loop (gain, delay)", name));
      }
    }
    const StateSpace& r = config_.loop.rational();
    const LoopTransfer loop(StateSpace(r.a(), r.b(), gain * r.c(), gain * r.d(), r.dt()),
                            config_.loop.is_discrete() ? 0.0 : delay);
    AnalysisOptions options;
    options.pade_order = config_.pade_order;
    VerifyOutcome out{loop, analyse_loop(loop, options), "", {}, {}, {}, {}, {}, {}, {}};
    out.metrics = loop_metrics(out.analysis);
    out.step_label = "closed-loop output for a unit reference step";
    out.linear_step = out.analysis.step;
    out.linear_step_info = out.analysis.step_info;
    out.notes = {fmt::format("Direct LTI loop ({}), {} states, delay {:g} s, negative unity feedback.",
                             describe_time_domain(r.dt()), r.num_states(), config_.loop.delay())};
    return out;
  }

 private:
  LtiLoopConfig config_;
};

std::string known_kinds(const std::map<std::string, VerifySystemFactory>& systems) {
  std::vector<std::string> names;
  for (const auto& entry : systems) names.push_back(entry.first);
  names.push_back("lti");
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

VerifyConfig load_verify_config(const std::string& path, const std::map<std::string, VerifySystemFactory>& systems) {
  const ConfigDocument doc = ConfigDocument::load_file(path);
  const ConfigNode root = doc.root();
  VerifyConfig c;
  c.source = path;
  if (!root.has("system"))
    root.fail("system", fmt::format("is missing ({}; a bare LOOP.yaml is read by `saccade verify lti`)", known_kinds(systems)));
  const auto kind = root.get<std::string>("system");
  if (kind == "lti") {
    LtiLoopConfig lti = parse_lti_loop(root);
    c.description = lti.description;
    c.spec = lti.spec;
    c.system = std::make_shared<LtiSystem>(std::move(lti));
  } else {
    c.description = root.get_or<std::string>("description", "");
    c.spec = read_spec_lines(root);
    try {
      if (const auto it = systems.find(kind); it != systems.end()) {
        c.system = it->second(root);
      } else {
        root.fail("system", fmt::format("must be one of {}, got '{}'", known_kinds(systems), kind));
      }
    } catch (const std::invalid_argument& e) {
      root.fail({}, e.what());  // a check no read above names: the file, without a key
    }
  }
  if (const auto mc = root.optional_child("monte_carlo")) {
    c.monte_carlo = read_monte_carlo_spec(*mc);
    if (mc->has("min_fraction_passing")) {
      const double f = mc->get<double>("min_fraction_passing");
      if (!(f >= 0.0 && f <= 1.0)) mc->fail("min_fraction_passing", "must be in [0, 1]");
      c.min_fraction_passing = f;
    }
    const auto known = c.system->parameter_names();
    auto check = [&](const std::string& name, const std::string& key, const std::string& what) {
      if (std::find(known.begin(), known.end(), name) == known.end())
        mc->fail(key, fmt::format("{} is not a parameter of system '{}' (known: {})", what, kind, fmt::join(known, ", ")));
    };
    for (const ParameterRange& r : c.monte_carlo->ranges) check(r.name, "parameters." + r.name, "this");
    if (c.monte_carlo->covariance)
      for (const std::string& n : c.monte_carlo->covariance->names)
        check(n, "covariance", "'" + n + "' (in " + c.monte_carlo->covariance_source + ")");
  }
  doc.check_all_used();
  return c;
}

Verification verify(const VerifyConfig& config) {
  VerifyOutcome outcome = config.system->evaluate({});
  std::vector<SpecResult> results;
  try {
    results = check_spec(config.spec, outcome.metrics);
  } catch (const std::invalid_argument& e) {
    const std::string why =
        outcome.analysis.stable ? "" : " (the closed loop is unstable, so it has no step metrics)";
    throw std::invalid_argument(config.source + ": " + e.what() + why);
  }
  const bool passed = all_passed(results);
  return {std::move(outcome), std::move(results), passed};
}

MonteCarloRun run_config_monte_carlo(const VerifyConfig& config, Shard shard, int jobs, int samples_override) {
  if (!config.monte_carlo) throw std::invalid_argument(config.source + ": no monte_carlo section");
  MonteCarloSpec spec = *config.monte_carlo;
  if (samples_override > 0) spec.samples = samples_override;
  const auto system = config.system;
  return run_monte_carlo(
      spec, config.spec, [system](const ParameterSample& p) { return system->evaluate(p).metrics; }, shard, jobs);
}

}  // namespace saccade::verification
