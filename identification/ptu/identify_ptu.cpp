// The Ceres problem of PTU identification; the formulation is in identify_ptu.hpp.
#include "identification/ptu/identify_ptu.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "identification/log_time_column.hpp"
#include "identification/ptu/lag_delay_response.hpp"

namespace saccade::identification::ptu {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinTimeConstant = 1e-6;  // s: the lower bound of tau (the model divides by it)

struct Channel {
  std::string name, unit;
  bool angle = true;  // angle (with the offset) or rate
  const std::vector<double>* measured = nullptr;
  std::optional<double> given_std;
  double sigma = 1.0;
};

/// Every residual of the log at once: one pass of the model gives all samples (O(n)).
struct LagDelayResiduals {
  const PtuLog* log;
  const std::vector<Channel>* channels;

  template <typename T>
  bool operator()(const T* p, const T* offset, T* residuals) const {
    const size_t n = log->size();
    std::vector<T> angle(n), rate(n);
    lag_delay_response(log->t, log->rate_command, p[0], p[1], angle.data(), rate.data());
    size_t i = 0;
    for (const Channel& c : *channels) {
      const double w = 1.0 / c.sigma;
      for (size_t k = 0; k < n; ++k) {
        const T yhat = c.angle ? angle[k] + offset[0] : rate[k];
        residuals[i++] = w * ((*c.measured)[k] - yhat);
      }
    }
    return true;
  }
};

// Refuses a log the fit cannot learn from, saying why, before any solving.
void check_log_identifiable(const PtuLog& log, const model::plants::PtuVelocityUnitParams& unit) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("PTU log '{}': not identifiable: {}", log.source, what));
  };
  if (const auto problem = time_column_not_in_seconds(log.t)) fail(*problem);
  const auto [c_min, c_max] = std::minmax_element(log.rate_command.begin(), log.rate_command.end());
  if (!(*c_max > *c_min)) {
    fail(fmt::format("the column 'rate_command' is constant ({:g} rad/s) over the whole log: no velocity step, so "
                     "neither the lag nor the latency shows; command steps (docs/ptu-identification.md)",
                     *c_min));
  }
  const double peak_command = std::max(std::abs(*c_min), std::abs(*c_max));
  if (peak_command > unit.max_speed) {
    fail(fmt::format("the column 'rate_command' reaches {:g} rad/s, above the unit's max_speed {:g} rad/s: the unit "
                     "clamps it and the linear model does not hold; command smaller rates (or give the unit's max_speed "
                     "in --initial)",
                     peak_command, unit.max_speed));
  }
  const auto [a_min, a_max] = std::minmax_element(log.angle.begin(), log.angle.end());
  if (!(*a_max > *a_min)) {
    fail(fmt::format("the column 'angle' is flat ({:g} rad throughout): the axis did not move (the unit off, the "
                     "command sent to the other axis, or the wrong angle column)",
                     *a_min));
  }
}

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace

PtuIdentificationResult identify_ptu(const PtuIdentificationRequest& request) {
  const PtuLog& log = request.log;
  log.validate();
  const auto& opt = request.options;
  const model::plants::PtuVelocityUnitParams& guess = request.initial;
  if (!(std::isfinite(guess.servo_time_constant) && guess.servo_time_constant >= kMinTimeConstant)) {
    throw std::invalid_argument(fmt::format("PTU identification: the initial servo_time_constant must be >= {:g} s", kMinTimeConstant));
  }
  if (!(std::isfinite(guess.latency) && guess.latency >= 0.0)) {
    throw std::invalid_argument("PTU identification: the initial latency must be >= 0");
  }
  if (!(std::isfinite(guess.max_speed) && guess.max_speed > 0.0 && std::isfinite(guess.max_acceleration) &&
        guess.max_acceleration > 0.0 && std::isfinite(guess.delay_step) && guess.delay_step > 0.0)) {
    throw std::invalid_argument("PTU identification: max_speed, max_acceleration and delay_step must be > 0");
  }
  if (!(opt.max_relative_std > 0.0)) throw std::invalid_argument("PtuIdentificationOptions.max_relative_std must be > 0");
  if (opt.max_iterations < 1) throw std::invalid_argument("PtuIdentificationOptions.max_iterations must be >= 1");
  check_log_identifiable(log, guess);

  std::vector<Channel> channels;
  channels.push_back({"angle", "rad", true, &log.angle, opt.angle_noise_std});
  if (log.has_rate() && opt.use_rate) channels.push_back({"rate", "rad/s", false, &log.rate, opt.rate_noise_std});
  for (auto& c : channels) {
    if (c.given_std && !(std::isfinite(*c.given_std) && *c.given_std > 0.0)) {
      throw std::invalid_argument(fmt::format("the {} noise standard deviation must be > 0", c.name));
    }
    // A first scale for the unweighted first pass: 1e-3 of the channel's range.
    const auto [lo, hi] = std::minmax_element(c.measured->begin(), c.measured->end());
    c.sigma = c.given_std ? *c.given_std : 1e-3 * std::max(*hi - *lo, 1e-12);
  }
  const size_t n = log.size();
  const size_t total = n * channels.size();
  const double duration = log.t.back() - log.t.front();

  double p[2] = {guess.servo_time_constant, guess.latency};
  double offset = log.angle.front();
  PtuIdentificationResult result;
  result.source = log.source;
  for (size_t k = 1; k < n; ++k) result.command_steps += log.rate_command[k] != log.rate_command[k - 1] ? 1 : 0;

  auto build = [&](ceres::Problem& problem) {
    auto* cost = new ceres::AutoDiffCostFunction<LagDelayResiduals, ceres::DYNAMIC, 2, 1>(
        new LagDelayResiduals{&log, &channels}, static_cast<int>(total));
    problem.AddResidualBlock(cost, nullptr, p, &offset);
    problem.SetParameterLowerBound(p, 0, kMinTimeConstant);
    problem.SetParameterLowerBound(p, 1, 0.0);
    problem.SetParameterUpperBound(p, 1, duration);
  };
  auto solve = [&](ceres::Problem& problem) {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = opt.max_iterations;
    so.num_threads = 1;
    so.function_tolerance = 1e-12;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-12;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    result.converged = summary.termination_type == ceres::CONVERGENCE;
    result.termination = summary.message;
  };
  auto responses = [&](std::vector<double>& angle, std::vector<double>& rate, double* peak_gap) {
    angle.assign(n, 0.0);
    rate.assign(n, 0.0);
    lag_delay_response(log.t, log.rate_command, p[0], p[1], angle.data(), rate.data(), peak_gap);
    for (double& a : angle) a += offset;
  };
  auto estimate_sigmas = [&] {
    std::vector<double> angle, rate;
    responses(angle, rate, nullptr);
    const double dof = static_cast<double>(total) / static_cast<double>(total - 3);
    for (auto& c : channels) {
      if (c.given_std) continue;
      const double s = rms(*c.measured, c.angle ? angle : rate) * std::sqrt(dof);
      if (s > 0.0) c.sigma = s;
    }
  };

  ceres::Problem::Options po;
  {
    ceres::Problem first(po);
    build(first);
    solve(first);
    estimate_sigmas();
  }
  bool any_estimated = false;
  for (const auto& c : channels) any_estimated = any_estimated || !c.given_std;
  if (any_estimated && channels.size() > 1) {
    // The first pass weighted the channels by guessed scales; with the estimated sigmas the
    // weighted optimum moves, so solve once more before the final noise estimate.
    ceres::Problem second(po);
    build(second);
    solve(second);
    estimate_sigmas();
  }
  // The covariance at the solution, with the residuals whitened by the final sigmas.
  ceres::Problem problem(po);
  build(problem);
  solve(problem);
  if (!result.converged) result.warnings.push_back(fmt::format("the solver did not converge: {}", result.termination));

  result.servo_time_constant = p[0];
  result.latency = p[1];
  result.angle_offset = offset;
  const double ratio = p[0] / guess.servo_time_constant;
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !(ratio <= 1e6 && ratio >= 1e-6) || p[0] <= kMinTimeConstant) {
    throw std::invalid_argument(fmt::format(
        "PTU log '{}': the fit is not usable: servo_time_constant = {:g} s (initial guess {:g} s), latency = {:g} s: the "
        "log does not determine them (check the units of t and of the columns, and that the steps are held long "
        "enough for the response to settle)",
        log.source, p[0], guess.servo_time_constant, p[1]));
  }

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  result.covariance = Eigen::Matrix2d::Constant(kNaN);
  result.servo_time_constant_std = result.latency_std = result.correlation = kNaN;
  const std::vector<std::pair<const double*, const double*>> blocks = {{p, p}, {p, &offset}, {&offset, &offset}};
  if (covariance.Compute(blocks, &problem)) {
    Eigen::Matrix<double, 2, 2, Eigen::RowMajor> c;
    if (covariance.GetCovarianceBlock(p, p, c.data()) && c.allFinite()) {
      result.covariance_available = true;
      result.covariance = 0.5 * (c + c.transpose());
      result.servo_time_constant_std = std::sqrt(result.covariance(0, 0));
      result.latency_std = std::sqrt(result.covariance(1, 1));
      result.correlation = result.covariance(0, 1) / (result.servo_time_constant_std * result.latency_std);
    }
  }
  if (!result.covariance_available) {
    result.warnings.push_back("the covariance is not available (rank-deficient problem): the log does not separate the "
                              "lag from the latency; hold each step longer than several time constants");
  }

  // Channel fits and the acceleration the fitted response asks of the servo.
  std::vector<double> angle, rate;
  double peak_gap = 0.0;
  responses(angle, rate, &peak_gap);
  result.peak_acceleration = peak_gap / p[0];
  for (const auto& c : channels) {
    result.channels.push_back(make_channel_fit(c.name, c.unit, *c.measured, c.angle ? angle : rate, c.sigma, !c.given_std));
  }
  if (result.peak_acceleration > guess.max_acceleration) {
    throw std::invalid_argument(fmt::format(
        "PTU log '{}': not identifiable with the linear model: the fitted response asks {:.4g} rad/s^2 of the servo "
        "(largest step {:.4g} rad/s over tau = {:.4g} s), above the unit's max_acceleration {:g} rad/s^2, so the "
        "acceleration limit was active during the log; command steps smaller than max_acceleration x tau = {:.3g} rad/s "
        "(or give the unit's max_acceleration in --initial)",
        log.source, result.peak_acceleration, peak_gap, p[0], guess.max_acceleration, guess.max_acceleration * p[0]));
  }

  if (p[1] <= 1e-9 * std::max(p[0], 1.0)) {
    result.warnings.push_back("the latency is at its bound 0: the log shows no delay (or the command column leads the "
                              "angle); its standard deviation is not meaningful at a bound");
  }
  if (result.covariance_available) {
    if (result.servo_time_constant_std > opt.max_relative_std * p[0]) {
      result.warnings.push_back(fmt::format("servo_time_constant is poorly determined: std {:.3g} s is {:.3g} % of it",
                                            result.servo_time_constant_std, 100.0 * result.servo_time_constant_std / p[0]));
    }
    if (p[1] > 0.0 && result.latency_std > opt.max_relative_std * p[1]) {
      result.warnings.push_back(fmt::format("latency is poorly determined: std {:.3g} s is {:.3g} % of it", result.latency_std,
                                            100.0 * result.latency_std / p[1]));
    }
    if (std::abs(result.correlation) > opt.max_correlation) {
      result.warnings.push_back(fmt::format("servo_time_constant and latency are correlated (rho = {:.4f}): the log mostly "
                                            "determines their sum; hold the steps shorter, or add larger steps",
                                            result.correlation));
    }
  }

  result.params = guess;
  result.params.servo_time_constant = p[0];
  result.params.latency = std::round(p[1] / guess.delay_step) * guess.delay_step;
  try {
    result.params.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("PTU log '{}': the fit is not usable: {}", log.source, e.what()));
  }
  return result;
}

}  // namespace saccade::identification::ptu
