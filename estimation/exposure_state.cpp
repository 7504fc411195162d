// The unit's state at a frame's exposure (exposure_state.hpp).
#include "estimation/exposure_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saccade::estimation {

namespace {

// A frame stamped later than the previous one by no more than this [s] is the same frame.
constexpr double kNewFrame = 1e-6;

Eigen::Vector2d mean_rate(const Eigen::VectorXd& xd, const model::InputPorts& u) {
  if (xd[0] == 0.0) return u[2];
  const double dt = u[1][0] - xd[3];
  if (!(dt > kNewFrame)) return xd.segment<2>(4);
  return (u[0] - xd.segment<2>(1)) / dt;
}

}  // namespace

ExposureAngles::ExposureAngles() {
  declare_input(model::PortSpec::vector("angle", 2, "rad"));
  declare_input(model::PortSpec::vector("rate", 2, "rad/s"));
  declare_input(model::PortSpec::vector("now", 1, "s"));
  declare_input(model::PortSpec::vector("stamp", 1, "s"));
  declare_output(model::PortSpec::vector("angles", 2, "rad"));
}

void ExposureAngles::output(double, const model::BlockState&, const model::InputPorts& u, model::OutputPorts& y) const {
  const double age = std::max(0.0, u[2][0] - u[3][0]);
  y[0] = u[0] - age * u[1];
}

ExposureRate::ExposureRate(double frame_period) : period_(frame_period) {
  if (!std::isfinite(frame_period) || frame_period <= 0.0) {
    throw std::invalid_argument("ExposureRate: 'frame_period' must be finite and > 0");
  }
  declare_input(model::PortSpec::vector("angles", 2, "rad"));
  declare_input(model::PortSpec::vector("stamp", 1, "s"));
  declare_input(model::PortSpec::vector("rate", 2, "rad/s"));
  declare_output(model::PortSpec::vector("v_cam", 2, "rad/s"));
  declare_discrete_state(6);
}

void ExposureRate::update(double, const model::BlockState& x, const model::InputPorts& u,
                          Eigen::Ref<Eigen::VectorXd> xd_next) const {
  // A reused frame changes nothing: the reference stays the last distinct frame (its exposure
  // angles, recomputed from a later read, would only add the read-rate error back).
  if (x.xd[0] != 0.0 && !(u[1][0] - x.xd[3] > kNewFrame)) {
    xd_next = x.xd;
    return;
  }
  const Eigen::Vector2d v = mean_rate(x.xd, u);
  xd_next << 1.0, u[0][0], u[0][1], u[1][0], v[0], v[1];
}

void ExposureRate::output(double, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const {
  y[0] = mean_rate(x.xd, u);
}

}  // namespace saccade::estimation
