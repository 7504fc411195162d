// A unit's angles at a past instant from its recent reads; see exposure_angle_history.hpp.
#include "estimation/exposure_angle_history.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saccade::estimation {

void ExposureAngleHistoryParams::validate() const {
  if (!(std::isfinite(period) && period > 0.0)) throw std::invalid_argument("ExposureAngleHistory: period must be > 0");
  if (!(std::isfinite(offset) && offset >= 0.0)) throw std::invalid_argument("ExposureAngleHistory: offset must be >= 0");
  if (ages.empty()) throw std::invalid_argument("ExposureAngleHistory: ages must list at least one age");
  for (double a : ages) {
    if (!(std::isfinite(a) && a >= 0.0 && a <= 1.0)) {
      throw std::invalid_argument("ExposureAngleHistory: every age must lie in [0, 1] s");
    }
  }
}

int ExposureAngleHistoryParams::capacity() const {
  const double longest = *std::max_element(ages.begin(), ages.end());
  // 1e-9: an age of exactly n cycles needs n reads besides the current one, not n + 1.
  return static_cast<int>(std::ceil(longest / period - 1e-9)) + 1;
}

ExposureAngleHistory::ExposureAngleHistory(const ExposureAngleHistoryParams& params) : params_(params) {
  params_.validate();
  declare_input(model::PortSpec::vector("angle", 2, "rad"));
  declare_input(model::PortSpec::vector("rate", 2, "rad/s"));
  for (size_t k = 0; k < params_.ages.size(); ++k) declare_output(model::PortSpec::vector(fmt::format("angles_{}", k), 2, "rad"));
  declare_discrete_state(1 + kRead * params_.capacity());
}

Eigen::Vector2d ExposureAngleHistory::angles_at(double tau, double t, const Eigen::Vector2d& angle,
                                                const Eigen::Vector2d& rate, const Eigen::VectorXd& xd) const {
  if (tau >= t) return angle;
  const int stored = static_cast<int>(xd[0]);
  // The newer end of the interval: the current read, then the stored ones, newest first.
  double t_new = t;
  Eigen::Vector2d q_new = angle, r_new = rate;
  for (int j = 0; j < stored; ++j) {
    const auto read = xd.segment<kRead>(1 + kRead * j);
    const double t_old = read[0];
    const Eigen::Vector2d q_old = read.segment<2>(1), r_old = read.segment<2>(3);
    if (tau >= t_old) {
      const double d = t_new - t_old;
      if (!(d > 0.0)) return q_new;
      const double s = (tau - t_old) / d, s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * q_old + (s3 - 2 * s2 + s) * d * r_old + (-2 * s3 + 3 * s2) * q_new +
             (s3 - s2) * d * r_new;
    }
    t_new = t_old;
    q_new = q_old;
    r_new = r_old;
  }
  return q_new;  // older than every read: the unit stood at its oldest read
}

void ExposureAngleHistory::update(double t, const model::BlockState& x, const model::InputPorts& u,
                                  Eigen::Ref<Eigen::VectorXd> xd_next) const {
  const int cap = params_.capacity();
  const int stored = std::min(static_cast<int>(x.xd[0]), cap - 1);
  // Shift the line by one read (the oldest falls off), the current read first.
  for (int j = stored; j >= 1; --j) xd_next.segment<kRead>(1 + kRead * j) = x.xd.segment<kRead>(1 + kRead * (j - 1));
  xd_next.segment<kRead>(1) << t, u[0][0], u[0][1], u[1][0], u[1][1];
  xd_next[0] = stored + 1;
}

void ExposureAngleHistory::output(double t, const model::BlockState& x, const model::InputPorts& u,
                                  model::OutputPorts& y) const {
  for (size_t k = 0; k < params_.ages.size(); ++k) y[k] = angles_at(t - params_.ages[k], t, u[0], u[1], x.xd);
}

}  // namespace saccade::estimation
