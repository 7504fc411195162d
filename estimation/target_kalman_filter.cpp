// Constant-velocity and constant-acceleration Kalman filters on the target position; equations in
// target_kalman_filter.hpp.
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

AxisFilterCA predict(const AxisFilterCA& f, double sigma_j, double T) {
  Eigen::Matrix3d F;
  F << 1.0, T, 0.5 * T * T, 0.0, 1.0, T, 0.0, 0.0, 1.0;
  const Eigen::Vector3d G(0.5 * T * T, T, 1.0);
  const double q = sigma_j * T * sigma_j * T;
  AxisFilterCA n;
  n.s = F * f.s;
  n.P = F * f.P * F.transpose() + q * G * G.transpose();
  return n;
}

AxisFilterCA correct(const AxisFilterCA& f, double sigma_r, double z, Eigen::Vector3d* gain) {
  const double s = f.P(0, 0) + sigma_r * sigma_r;
  const Eigen::Vector3d K = f.P.col(0) / s;
  AxisFilterCA n;
  n.s = f.s + K * (z - f.s[0]);
  n.P = f.P - K * f.P.row(0);  // (I - K H) P^-
  n.P = 0.5 * (n.P + n.P.transpose());
  if (gain) *gain = K;
  return n;
}

namespace {

constexpr int kAxisState = 9;           // [p, v, a, P00, P01, P02, P11, P12, P22]
constexpr int kInitialised = 3 * kAxisState;
constexpr int kSinceMeasurement = kInitialised + 1;

AxisFilterCA unpack(const Eigen::VectorXd& xd, int i) {
  const auto x = xd.segment<kAxisState>(kAxisState * i);
  AxisFilterCA f;
  f.s << x[0], x[1], x[2];
  f.P << x[3], x[4], x[5], x[4], x[6], x[7], x[5], x[7], x[8];
  return f;
}

void pack(const AxisFilterCA& f, int i, Eigen::Ref<Eigen::VectorXd> next) {
  next.segment<kAxisState>(kAxisState * i) << f.s[0], f.s[1], f.s[2], f.P(0, 0), f.P(0, 1), f.P(0, 2), f.P(1, 1),
      f.P(1, 2), f.P(2, 2);
}

}  // namespace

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
  for (int i = 0; i < 3; ++i) {
    const double j = sigma_j[static_cast<size_t>(i)];
    if (!(std::isfinite(j) && j > 0.0)) fail(fmt::format("sigma_j[{}] must be finite and > 0 (got {})", i, j));
  }
  if (!(std::isfinite(initial_acceleration_sigma) && initial_acceleration_sigma > 0.0)) {
    fail(fmt::format("initial_acceleration_sigma must be finite and > 0 (got {})", initial_acceleration_sigma));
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
  const bool initialised = xd[kInitialised] > 0.5;
  if (params_.mode == TargetFilterMode::kHold) {
    if (measured) {
      for (int i = 0; i < 3; ++i) {
        next.segment<kAxisState>(kAxisState * i).setZero();
        next[kAxisState * i] = u[kPosition][i];
      }
      next[kInitialised] = 1.0;
    }
    return;
  }
  const bool ca = params_.motion_model == MotionModel::kConstantAcceleration;
  if (!initialised) {
    if (!measured) return;
    for (int i = 0; i < 3; ++i) {
      const double sr = params_.noise[static_cast<size_t>(i)].sigma_r;
      AxisFilterCA f;
      f.s << u[kPosition][i], 0.0, 0.0;
      f.P.diagonal() << sr * sr, params_.initial_velocity_sigma * params_.initial_velocity_sigma,
          ca ? params_.initial_acceleration_sigma * params_.initial_acceleration_sigma : 0.0;
      pack(f, i, next);
    }
    next[kInitialised] = 1.0;
    next[kSinceMeasurement] = 0.0;
    return;
  }
  std::array<AxisFilterCA, 3> f;
  double d2 = 0.0;  // normalised innovation squared
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<size_t>(i);
    const auto& noise = params_.noise[k];
    const AxisFilterCA x = unpack(xd, i);
    if (ca) {
      f[k] = predict(x, params_.sigma_j[k], params_.period);
    } else {
      const AxisFilter cv = predict(AxisFilter{x.s[0], x.s[1], x.P(0, 0), x.P(0, 1), x.P(1, 1)}, noise, params_.period);
      f[k].s << cv.p, cv.v, 0.0;
      f[k].P.topLeftCorner<2, 2>() << cv.P00, cv.P01, cv.P01, cv.P11;
    }
    const double r = u[kPosition][i] - f[k].s[0];
    d2 += r * r / (f[k].P(0, 0) + noise.sigma_r * noise.sigma_r);
  }
  const bool accepted = measured && (params_.gate_sigma <= 0.0 || d2 <= params_.gate_sigma * params_.gate_sigma);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<size_t>(i);
    AxisFilterCA g = f[k];
    if (accepted && ca) {
      g = correct(g, params_.noise[k].sigma_r, u[kPosition][i]);
    } else if (accepted) {
      const AxisFilter cv = correct(AxisFilter{g.s[0], g.s[1], g.P(0, 0), g.P(0, 1), g.P(1, 1)}, params_.noise[k], u[kPosition][i]);
      g.s << cv.p, cv.v, 0.0;
      g.P.topLeftCorner<2, 2>() << cv.P00, cv.P01, cv.P01, cv.P11;
    }
    pack(g, i, next);
  }
  next[kSinceMeasurement] = accepted ? 0.0 : xd[kSinceMeasurement] + 1.0;
  if (next[kSinceMeasurement] > params_.max_coast) next[kInitialised] = 0.0;  // lost: wait for a new measurement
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
  const bool valid = next[kInitialised] > 0.5;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double L = params_.lead;
  for (int i = 0; i < 3; ++i) {
    // a = 0 in the constant-velocity model and in hold mode.
    const double p = next[kAxisState * i], v = next[kAxisState * i + 1], a = next[kAxisState * i + 2];
    y[kEstimate][i] = valid ? p : nan;
    y[kVelocity][i] = valid ? v + L * a : nan;
    y[kPrediction][i] = valid ? p + L * v + 0.5 * L * L * a : nan;
  }
  y[kValidOut][0] = valid ? 1.0 : 0.0;
}

}  // namespace saccade::estimation
