// Discrete PID: parameter checks, YAML, the step function and the sampled block; the
// difference equations are in pid.hpp.
#include "controllers/pid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "model/field_error.hpp"

namespace saccade::controllers {

AntiWindup anti_windup_from_string(const std::string& text) {
  if (text == "none") return AntiWindup::kNone;
  if (text == "clamping") return AntiWindup::kClamping;
  if (text == "back_calculation") return AntiWindup::kBackCalculation;
  throw std::invalid_argument(fmt::format("must be none, clamping or back_calculation, got '{}'", text));
}

PidForm pid_form_from_string(const std::string& text) {
  if (text == "position") return PidForm::kPosition;
  if (text == "velocity") return PidForm::kVelocity;
  throw std::invalid_argument(fmt::format("must be position or velocity, got '{}'", text));
}

DerivativeInput derivative_input_from_string(const std::string& text) {
  if (text == "error") return DerivativeInput::kError;
  if (text == "measurement") return DerivativeInput::kMeasurement;
  throw std::invalid_argument(fmt::format("must be error or measurement, got '{}'", text));
}

namespace {
struct Problem {
  std::string field;
  std::string what;
};

std::optional<Problem> first_problem(const PidParams& p) {
  std::optional<Problem> problem;
  auto check = [&](bool ok, const char* field, const char* what, double value) {
    if (!ok && !problem) problem = Problem{field, fmt::format("must be {} (got {})", what, value)};
  };
  check(std::isfinite(p.period) && p.period > 0.0, "period", "finite and > 0", p.period);
  check(std::isfinite(p.kp) && p.kp >= 0.0, "kp", "finite and >= 0", p.kp);
  check(std::isfinite(p.ki) && p.ki >= 0.0, "ki", "finite and >= 0", p.ki);
  check(std::isfinite(p.kd) && p.kd >= 0.0, "kd", "finite and >= 0", p.kd);
  check(std::isfinite(p.derivative_filter_time) && p.derivative_filter_time >= 0.0, "derivative_filter_time",
        "finite and >= 0", p.derivative_filter_time);
  check(!std::isnan(p.output_min) && p.output_min < std::numeric_limits<double>::infinity(), "output_min",
        "a number below +inf", p.output_min);
  check(!std::isnan(p.output_max) && p.output_max > p.output_min, "output_max", "greater than output_min",
        p.output_max);
  if (p.anti_windup == AntiWindup::kBackCalculation) {
    check(std::isfinite(p.tracking_time) && p.tracking_time > 0.0, "tracking_time",
          "finite and > 0 with anti_windup back_calculation", p.tracking_time);
  }
  if (!problem && p.input_unit.empty()) problem = Problem{"input_unit", "must not be empty"};
  if (!problem && p.output_unit.empty()) problem = Problem{"output_unit", "must not be empty"};
  return problem;
}
}  // namespace

void PidParams::validate() const {
  if (const auto problem = first_problem(*this)) {
    throw model::FieldError("PidParams", problem->field, problem->what);
  }
}

PidParams PidParams::from_yaml(const model::config::ConfigNode& node, const PidParams& defaults) {
  PidParams p = defaults;
  p.period = node.get_or("period", p.period);
  p.kp = node.get_or("kp", p.kp);
  p.ki = node.get_or("ki", p.ki);
  p.kd = node.get_or("kd", p.kd);
  p.derivative_filter_time = node.get_or("derivative_filter_time", p.derivative_filter_time);
  p.output_min = node.get_or("output_min", p.output_min);
  p.output_max = node.get_or("output_max", p.output_max);
  p.tracking_time = node.get_or("tracking_time", p.tracking_time);
  p.input_unit = node.get_or("input_unit", p.input_unit);
  p.output_unit = node.get_or("output_unit", p.output_unit);
  // Each enumeration is parsed where it is read so the error names its key.
  if (const auto text = node.get_optional<std::string>("anti_windup")) {
    try {
      p.anti_windup = anti_windup_from_string(*text);
    } catch (const std::invalid_argument& e) {
      node.fail("anti_windup", e.what());
    }
  }
  if (const auto text = node.get_optional<std::string>("form")) {
    try {
      p.form = pid_form_from_string(*text);
    } catch (const std::invalid_argument& e) {
      node.fail("form", e.what());
    }
  }
  if (const auto text = node.get_optional<std::string>("derivative_input")) {
    try {
      p.derivative_input = derivative_input_from_string(*text);
    } catch (const std::invalid_argument& e) {
      node.fail("derivative_input", e.what());
    }
  }
  if (const auto problem = first_problem(p)) node.fail(problem->field, problem->what);
  return p;
}

PidParams PidParams::from_yaml(const model::config::ConfigNode& node) { return from_yaml(node, PidParams{}); }

void PidState::write(Eigen::Ref<Eigen::VectorXd> xd) const {
  xd << integral, accumulator, derivative, previous_error, previous_derivative_input, primed ? 1.0 : 0.0;
}

PidState PidState::read(const Eigen::Ref<const Eigen::VectorXd>& xd) {
  PidState s;
  s.integral = xd[0];
  s.accumulator = xd[1];
  s.derivative = xd[2];
  s.previous_error = xd[3];
  s.previous_derivative_input = xd[4];
  s.primed = xd[5] != 0.0;
  return s;
}

PidStep pid_step(const PidParams& p, const PidState& s, double reference, double measurement, double additive) {
  const double T = p.period;
  const double e = reference - measurement;
  const double x = p.derivative_input == DerivativeInput::kError ? e : -measurement;
  const double x_prev = s.primed ? s.previous_derivative_input : x;

  const double P = p.kp * e;
  const double D = (p.derivative_filter_time * s.derivative + p.kd * (x - x_prev)) / (p.derivative_filter_time + T);
  const double dI_free = p.ki * T * e;
  const double c_free = p.form == PidForm::kPosition
                            ? P + s.integral + dI_free + D
                            : s.accumulator + p.kp * (e - s.previous_error) + dI_free + (D - s.derivative);
  const double v_free = c_free + additive;

  double dI = dI_free;
  switch (p.anti_windup) {
    case AntiWindup::kNone:
      break;
    case AntiWindup::kClamping:
      // Integrate only into the remaining headroom, never past the limit and never backwards
      // (the plain "freeze when v_free saturates" rule would park u below the limit forever).
      if (v_free > p.output_max && dI > 0.0) dI = std::max(0.0, p.output_max - (v_free - dI_free));
      if (v_free < p.output_min && dI < 0.0) dI = std::min(0.0, p.output_min - (v_free - dI_free));
      break;
    case AntiWindup::kBackCalculation: {
      const double a = T / p.tracking_time;
      if (v_free > p.output_max) dI -= a / (1.0 + a) * (v_free - p.output_max);
      if (v_free < p.output_min) dI -= a / (1.0 + a) * (v_free - p.output_min);
      break;
    }
  }

  PidStep out;
  const double c = c_free - (dI_free - dI);
  out.unsaturated = c + additive;
  out.output = std::clamp(out.unsaturated, p.output_min, p.output_max);
  out.next.integral = s.integral + dI;
  out.next.accumulator = c;
  out.next.derivative = D;
  out.next.previous_error = e;
  out.next.previous_derivative_input = x;
  out.next.primed = true;
  return out;
}

PidBlock::PidBlock(PidParams params, double offset) : params_(std::move(params)), offset_(offset) {
  params_.validate();
  if (!(std::isfinite(offset_) && offset_ >= 0.0)) {
    throw std::invalid_argument(fmt::format("PidBlock offset must be finite and >= 0 (got {})", offset_));
  }
  declare_input(model::PortSpec::vector("reference", 1, params_.input_unit));
  declare_input(model::PortSpec::vector("measurement", 1, params_.input_unit));
  declare_output(model::PortSpec::vector("command", 1, params_.output_unit));
  declare_discrete_state(PidState::kSize);
}

std::optional<model::Period> PidBlock::period() const { return model::Period{params_.period, offset_}; }

void PidBlock::update(double, const model::BlockState& x, const model::InputPorts& u,
                      Eigen::Ref<Eigen::VectorXd> xd_next) const {
  pid_step(params_, PidState::read(x.xd), u[kReference][0], u[kMeasurement][0]).next.write(xd_next);
}

void PidBlock::output(double, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const {
  y[kCommand][0] = pid_step(params_, PidState::read(x.xd), u[kReference][0], u[kMeasurement][0]).output;
}

void PidBlock::output_and_update(double, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y,
                                 Eigen::Ref<Eigen::VectorXd> xd_next) const {
  const PidStep step = pid_step(params_, PidState::read(x.xd), u[kReference][0], u[kMeasurement][0]);
  y[kCommand][0] = step.output;
  step.next.write(xd_next);
}

bool PidBlock::direct_feedthrough(int, int) const { return true; }

}  // namespace saccade::controllers
