// Constant-velocity Kalman filter on the target position; equations in target_kalman_filter.hpp.
#include "estimation/target_kalman_filter.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace saccade::estimation {

AxisFilter predict(const AxisFilter& f, const AxisNoise& noise, double T) {
  const double q = noise.sigma_a * noise.sigma_a;
  AxisFilter n;
  n.p = f.p + T * f.v;
  n.v = f.v;
  // P^- = F P F^T + sigma_a^2 G G^T, G = [T^2/2, T].
  n.P00 = f.P00 + 2.0 * T * f.P01 + T * T * f.P11 + q * T * T * T * T / 4.0;
  n.P01 = f.P01 + T * f.P11 + q * T * T * T / 2.0;
  n.P11 = f.P11 + q * T * T;
  return n;
}

AxisFilter correct(const AxisFilter& f, const AxisNoise& noise, double z, Eigen::Vector2d* gain) {
  const double s = f.P00 + noise.sigma_r * noise.sigma_r;
  const double k0 = f.P00 / s, k1 = f.P01 / s;
  const double r = z - f.p;
  AxisFilter n;
  n.p = f.p + k0 * r;
  n.v = f.v + k1 * r;
  // P = (I - K H) P^-.
  n.P00 = (1.0 - k0) * f.P00;
  n.P01 = (1.0 - k0) * f.P01;
  n.P11 = f.P11 - k1 * f.P01;
  if (gain) *gain = {k0, k1};
  return n;
}

void TargetFilterParams::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("TargetFilterParams." + what); };
  if (!(std::isfinite(period) && period > 0.0)) fail(fmt::format("period must be finite and > 0 (got {})", period));
  if (!(std::isfinite(offset) && offset >= 0.0)) fail(fmt::format("offset must be finite and >= 0 (got {})", offset));
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(noise[static_cast<size_t>(i)].sigma_a) && noise[static_cast<size_t>(i)].sigma_a > 0.0)) {
      fail(fmt::format("noise[{}].sigma_a must be finite and > 0 (got {})", i, noise[static_cast<size_t>(i)].sigma_a));
    }
    if (!(std::isfinite(noise[static_cast<size_t>(i)].sigma_r) && noise[static_cast<size_t>(i)].sigma_r > 0.0)) {
      fail(fmt::format("noise[{}].sigma_r must be finite and > 0 (got {})", i, noise[static_cast<size_t>(i)].sigma_r));
    }
  }
  if (!(std::isfinite(initial_velocity_sigma) && initial_velocity_sigma > 0.0)) {
    fail(fmt::format("initial_velocity_sigma must be finite and > 0 (got {})", initial_velocity_sigma));
  }
  if (!(std::isfinite(lead) && lead >= 0.0)) fail(fmt::format("lead must be finite and >= 0 (got {})", lead));
  if (!(std::isfinite(gate_sigma) && gate_sigma >= 0.0)) fail(fmt::format("gate_sigma must be finite and >= 0 (got {})", gate_sigma));
  if (max_coast < 0) fail(fmt::format("max_coast must be >= 0 (got {})", max_coast));
}

TargetFilterBlock::TargetFilterBlock(TargetFilterParams params) : params_(params) {
  params_.validate();
  declare_input(model::PortSpec::vector("position", 3, "m"));
  declare_input(model::PortSpec::vector("valid", 1, "1"));
  declare_output(model::PortSpec::vector("prediction", 3, "m"));
  declare_output(model::PortSpec::vector("velocity", 3, "m/s"));
  declare_output(model::PortSpec::vector("estimate", 3, "m"));
  declare_output(model::PortSpec::vector("valid", 1, "1"));
  declare_discrete_state(kStateSize);
}

void TargetFilterBlock::step(const Eigen::VectorXd& xd, const model::InputPorts& u, Eigen::Ref<Eigen::VectorXd> next) const {
  next = xd;
  const bool measured = u[kValidIn][0] > 0.5 && u[kPosition].allFinite();
  const bool initialised = xd[15] > 0.5;
  if (params_.mode == TargetFilterMode::kHold) {
    if (measured) {
      for (int i = 0; i < 3; ++i) {
        next[5 * i] = u[kPosition][i];
        next[5 * i + 1] = 0.0;
      }
      next[15] = 1.0;
    }
    return;
  }
  if (!initialised) {
    if (!measured) return;
    for (int i = 0; i < 3; ++i) {
      const double sr = params_.noise[static_cast<size_t>(i)].sigma_r;
      next.segment<5>(5 * i) << u[kPosition][i], 0.0, sr * sr, 0.0,
          params_.initial_velocity_sigma * params_.initial_velocity_sigma;
    }
    next[15] = 1.0;
    next[16] = 0.0;
    return;
  }
  std::array<AxisFilter, 3> f;
  double d2 = 0.0;  // normalised innovation squared
  for (int i = 0; i < 3; ++i) {
    const auto& noise = params_.noise[static_cast<size_t>(i)];
    f[static_cast<size_t>(i)] = predict(AxisFilter{xd[5 * i], xd[5 * i + 1], xd[5 * i + 2], xd[5 * i + 3], xd[5 * i + 4]},
                                        noise, params_.period);
    const double r = u[kPosition][i] - f[static_cast<size_t>(i)].p;
    d2 += r * r / (f[static_cast<size_t>(i)].P00 + noise.sigma_r * noise.sigma_r);
  }
  const bool accepted = measured && (params_.gate_sigma <= 0.0 || d2 <= params_.gate_sigma * params_.gate_sigma);
  for (int i = 0; i < 3; ++i) {
    AxisFilter g = f[static_cast<size_t>(i)];
    if (accepted) g = correct(g, params_.noise[static_cast<size_t>(i)], u[kPosition][i]);
    next.segment<5>(5 * i) << g.p, g.v, g.P00, g.P01, g.P11;
  }
  next[16] = accepted ? 0.0 : xd[16] + 1.0;
  if (next[16] > params_.max_coast) next[15] = 0.0;  // lost: wait for a new measurement
}

void TargetFilterBlock::update(double /*t*/, const model::BlockState& x, const model::InputPorts& u,
                               Eigen::Ref<Eigen::VectorXd> xd_next) const {
  step(x.xd, u, xd_next);
}

void TargetFilterBlock::output(double /*t*/, const model::BlockState& x, const model::InputPorts& u,
                               model::OutputPorts& y) const {
  Eigen::Matrix<double, kStateSize, 1> next;
  step(x.xd, u, next);
  write_outputs(next, y);
}

void TargetFilterBlock::output_and_update(double /*t*/, const model::BlockState& x, const model::InputPorts& u,
                                          model::OutputPorts& y, Eigen::Ref<Eigen::VectorXd> xd_next) const {
  step(x.xd, u, xd_next);
  write_outputs(xd_next, y);
}

void TargetFilterBlock::write_outputs(const Eigen::Ref<const Eigen::VectorXd>& next, model::OutputPorts& y) const {
  const bool valid = next[15] > 0.5;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3; ++i) {
    const double p = next[5 * i], v = next[5 * i + 1];
    y[kEstimate][i] = valid ? p : nan;
    y[kVelocity][i] = valid ? v : nan;
    y[kPrediction][i] = valid ? p + params_.lead * v : nan;
  }
  y[kValidOut][0] = valid ? 1.0 : 0.0;
}

}  // namespace saccade::estimation
