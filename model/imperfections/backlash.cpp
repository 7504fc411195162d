// The play operator between motor and load; see backlash.hpp.
#include "model/imperfections/backlash.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saccade::model::imperfections {

Backlash::Backlash(const BacklashParams& params) : params_(params) {
  if (!(std::isfinite(params_.width) && params_.width >= 0.0)) throw std::invalid_argument("Backlash: width must be >= 0");
  if (!(std::isfinite(params_.step) && params_.step > 0.0)) throw std::invalid_argument("Backlash: step must be > 0");
  if (!(std::isfinite(params_.offset) && params_.offset >= 0.0)) throw std::invalid_argument("Backlash: offset must be >= 0");
  if (!params_.initial_load_angles.allFinite()) throw std::invalid_argument("Backlash: initial_load_angles must be finite");
  declare_input(PortSpec::vector("angles", 2, "rad"));
  declare_input(PortSpec::vector("rates", 2, "rad/s"));
  declare_output(PortSpec::vector("angles", 2, "rad"));
  declare_output(PortSpec::vector("rates", 2, "rad/s"));
  declare_discrete_state(2);
}

double play_load_angle(double held, double motor, double width) {
  const double half = 0.5 * width;
  return std::clamp(held, motor - half, motor + half);
}

double play_load_rate(double held, double motor, double motor_rate, double width) {
  const double half = 0.5 * width;
  const bool forward = held <= motor - half && motor_rate > 0.0;   // the lower flank pushes the load up
  const bool backward = held >= motor + half && motor_rate < 0.0;  // the upper flank pushes it down
  return forward || backward ? motor_rate : 0.0;
}

BlockState Backlash::initial_state() const { return BlockState{Eigen::VectorXd(), params_.initial_load_angles}; }

double Backlash::load_angle(double held, double motor) const { return play_load_angle(held, motor, params_.width); }

double Backlash::load_rate(double held, double motor, double motor_rate) const {
  return play_load_rate(held, motor, motor_rate, params_.width);
}

void Backlash::update(double, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xd_next) const {
  for (int i = 0; i < 2; ++i) xd_next[i] = load_angle(x.xd[i], u[0][i]);
}

void Backlash::output(double, const BlockState& x, const InputPorts& u, OutputPorts& y) const {
  Eigen::Vector2d angles, rates;
  for (int i = 0; i < 2; ++i) {
    angles[i] = load_angle(x.xd[i], u[0][i]);
    rates[i] = load_rate(x.xd[i], u[0][i], u[1][i]);
  }
  y[0] = angles;
  y[1] = rates;
}

}  // namespace saccade::model::imperfections
