// Rate-limited first-order focus mechanism with a dioptre-linear focus scale; see
// focus_mechanism.hpp.
#include "model/plants/focus_mechanism.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/field_error.hpp"

namespace saccade::model::plants {

void FocusMechanismParams::validate() const {
  auto bad = [](const char* field, const char* what) {
    throw FieldError("FocusMechanismParams", field, what);
  };
  if (!(std::isfinite(near_distance) && near_distance > 0.0)) bad("near_distance", "must be > 0");
  if (!(std::isfinite(far_distance) && far_distance > near_distance)) bad("far_distance", "must be > near_distance");
  if (!(std::isfinite(time_constant) && time_constant > 0.0)) bad("time_constant", "must be > 0");
  if (!(std::isfinite(max_rate) && max_rate > 0.0)) bad("max_rate", "must be > 0");
  if (!(initial_position >= 0.0 && initial_position <= 1.0)) bad("initial_position", "must lie in [0, 1]");
}

FocusMechanismParams FocusMechanismParams::from_yaml(const config::ConfigNode& node) {
  FocusMechanismParams p;
  p.near_distance = node.get_or("near_distance", p.near_distance);
  p.far_distance = node.get_or("far_distance", p.far_distance);
  p.time_constant = node.get_or("time_constant", p.time_constant);
  p.max_rate = node.get_or("max_rate", p.max_rate);
  p.initial_position = node.get_or("initial_position", p.initial_position);
  node.build([&] { p.validate(); });  // its own checks, reported against this node
  return p;
}

double FocusMechanismParams::in_focus_distance(double position) const {
  const double p = std::clamp(position, 0.0, 1.0);
  return 1.0 / ((1.0 - p) / near_distance + p / far_distance);
}

FocusMechanism::FocusMechanism(const FocusMechanismParams& params) : params_(params) {
  params_.validate();
  declare_input(PortSpec::vector("focus_command", 1, "1"));
  declare_output(PortSpec::vector("focus_position", 1, "1"));
  declare_output(PortSpec::vector("focus_distance", 1, "m"));
  declare_continuous_state(1);
}

BlockState FocusMechanism::initial_state() const {
  return BlockState{Eigen::VectorXd::Constant(1, params_.initial_position), Eigen::VectorXd()};
}

void FocusMechanism::derivatives(double, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xdot) const {
  const double p_ref = std::clamp(u[0][0], 0.0, 1.0);
  xdot[0] = std::clamp((p_ref - x.xc[0]) / params_.time_constant, -params_.max_rate, params_.max_rate);
}

void FocusMechanism::output(double, const BlockState& x, const InputPorts&, OutputPorts& y) const {
  y[0][0] = x.xc[0];
  y[1][0] = params_.in_focus_distance(x.xc[0]);
}

}  // namespace saccade::model::plants
