// DC motor axis: parameter checks, YAML loading, the shared right-hand side and the block.
#include "model/plants/dc_motor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "model/field_error.hpp"

namespace saccade::model::plants {

namespace {
/// The first field that violates its constraint: (field, "must be ... (got v)"), or empty.
struct Problem {
  std::string field;
  std::string what;
};

std::optional<Problem> first_problem(const DcMotorParams& p) {
  std::optional<Problem> problem;
  auto check = [&](bool ok, const char* field, const char* what, double value) {
    if (!ok && !problem) problem = Problem{field, fmt::format("must be {} (got {})", what, value)};
  };
  auto positive = [&](double v, const char* field) { check(std::isfinite(v) && v > 0.0, field, "finite and > 0", v); };
  auto non_negative = [&](double v, const char* field) {
    check(std::isfinite(v) && v >= 0.0, field, "finite and >= 0", v);
  };
  positive(p.resistance, "resistance");
  positive(p.inductance, "inductance");
  positive(p.torque_constant, "torque_constant");
  check(std::isfinite(p.gear_ratio) && p.gear_ratio >= 1.0, "gear_ratio", "finite and >= 1", p.gear_ratio);
  non_negative(p.rotor_inertia, "rotor_inertia");
  non_negative(p.load_inertia, "load_inertia");
  check(p.total_inertia() > 0.0, "load_inertia", "such that N^2 rotor_inertia + load_inertia > 0", p.load_inertia);
  non_negative(p.viscous_friction, "viscous_friction");
  non_negative(p.coulomb_friction, "coulomb_friction");
  positive(p.coulomb_smoothing_speed, "coulomb_smoothing_speed");
  // The limits may be +inf (no limit), so only NaN and non-positive values are rejected.
  check(p.voltage_limit > 0.0, "voltage_limit", "> 0", p.voltage_limit);
  check(p.current_limit > 0.0, "current_limit", "> 0", p.current_limit);
  positive(p.current_loop_time_constant, "current_loop_time_constant");
  return problem;
}
}  // namespace

void DcMotorParams::validate() const {
  if (const auto problem = first_problem(*this)) {
    throw FieldError("DcMotorParams", problem->field, problem->what);
  }
}

DcMotorParams DcMotorParams::from_yaml(const config::ConfigNode& node, const DcMotorParams& defaults) {
  DcMotorParams p = defaults;
  p.resistance = node.get_or("resistance", p.resistance);
  p.inductance = node.get_or("inductance", p.inductance);
  p.torque_constant = node.get_or("torque_constant", p.torque_constant);
  p.gear_ratio = node.get_or("gear_ratio", p.gear_ratio);
  p.rotor_inertia = node.get_or("rotor_inertia", p.rotor_inertia);
  p.load_inertia = node.get_or("load_inertia", p.load_inertia);
  p.viscous_friction = node.get_or("viscous_friction", p.viscous_friction);
  p.coulomb_friction = node.get_or("coulomb_friction", p.coulomb_friction);
  p.coulomb_smoothing_speed = node.get_or("coulomb_smoothing_speed", p.coulomb_smoothing_speed);
  p.voltage_limit = node.get_limit_or("voltage_limit", p.voltage_limit);
  p.current_limit = node.get_limit_or("current_limit", p.current_limit);
  p.current_loop_time_constant = node.get_or("current_loop_time_constant", p.current_loop_time_constant);
  if (const auto problem = first_problem(p)) node.fail(problem->field, problem->what);
  return p;
}

DcMotorParams DcMotorParams::from_yaml(const config::ConfigNode& node) { return from_yaml(node, DcMotorParams{}); }

DcMotorParams DcMotorParams::load_file(const std::string& file) {
  const auto doc = config::ConfigDocument::load_file(file);
  DcMotorParams p = from_yaml(doc.root());
  doc.check_all_used();
  return p;
}

double applied_voltage(const DcMotorParams& p, double voltage, double current, double omega) {
  const double back_emf = p.torque_constant * p.gear_ratio * omega;
  const double steer = p.inductance / p.current_loop_time_constant;
  double v = voltage;
  if (std::isfinite(p.current_limit)) {
    const double v_hi = p.resistance * p.current_limit + back_emf + steer * (p.current_limit - current);
    const double v_lo = -p.resistance * p.current_limit + back_emf + steer * (-p.current_limit - current);
    v = std::clamp(v, v_lo, v_hi);  // v_lo < v_hi always (they differ by 2 I_max (R + L/tau_i))
  }
  return std::clamp(v, -p.voltage_limit, p.voltage_limit);
}

double friction_torque(const DcMotorParams& p, double omega) {
  return p.viscous_friction * omega + p.coulomb_friction * std::tanh(omega / p.coulomb_smoothing_speed);
}

Eigen::Vector3d axis_derivatives(const DcMotorParams& p, double inertia, const Eigen::Vector3d& x, double voltage,
                                 double external_torque) {
  const double i = x[0];
  const double omega = x[2];
  const double v_a = applied_voltage(p, voltage, i, omega);
  const double motor_torque = p.gear_ratio * p.torque_constant * i;
  return {(v_a - p.resistance * i - p.torque_constant * p.gear_ratio * omega) / p.inductance, omega,
          (motor_torque - friction_torque(p, omega) - external_torque) / inertia};
}

LinearMotorModel linear_model(const DcMotorParams& p) {
  p.validate();
  const double R = p.resistance, L = p.inductance, K = p.torque_constant, N = p.gear_ratio;
  const double J = p.total_inertia(), b = p.viscous_friction;
  LinearMotorModel m;
  m.A << -R / L, 0.0, -K * N / L,  //
      0.0, 0.0, 1.0,               //
      N * K / J, 0.0, -b / J;
  m.B << 1.0 / L, 0.0,  //
      0.0, 0.0,         //
      0.0, -1.0 / J;
  m.C << 0.0, 1.0, 0.0,  //
      0.0, 0.0, 1.0,     //
      1.0, 0.0, 0.0;
  m.D.setZero();
  return m;
}

DcMotorAxis::DcMotorAxis(DcMotorParams params) : params_(params) {
  params_.validate();
  declare_input(PortSpec::vector("voltage", 1, "V"));
  declare_input(PortSpec::vector("load_torque", 1, "N*m"));
  declare_output(PortSpec::vector("angle", 1, "rad"));
  declare_output(PortSpec::vector("velocity", 1, "rad/s"));
  declare_output(PortSpec::vector("current", 1, "A"));
  declare_continuous_state(3);
}

void DcMotorAxis::derivatives(double, const BlockState& x, const InputPorts& u,
                              Eigen::Ref<Eigen::VectorXd> xdot) const {
  xdot = axis_derivatives(params_, params_.total_inertia(), x.xc.head<3>(), u[kVoltage][0], u[kLoadTorque][0]);
}

void DcMotorAxis::output(double, const BlockState& x, const InputPorts&, OutputPorts& y) const {
  y[kAngle][0] = x.xc[1];
  y[kVelocity][0] = x.xc[2];
  y[kCurrent][0] = x.xc[0];
}

bool DcMotorAxis::direct_feedthrough(int, int) const { return false; }

}  // namespace saccade::model::plants
