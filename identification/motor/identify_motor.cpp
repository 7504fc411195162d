// The Ceres problem of motor identification; the formulation is in identify_motor.hpp.
#include "identification/motor/identify_motor.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "identification/log_time_column.hpp"
#include "identification/motor/log_replay.hpp"

namespace saccade::identification::motor {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The replay at the latest parameter point, shared by every residual block: Ceres evaluates
/// all blocks at one point in sequence (one thread), so the log is replayed once per point,
/// with sensitivities only when a Jacobian is asked for.
class ReplayCache {
 public:
  explicit ReplayCache(ReplaySpec spec) : spec_(std::move(spec)) {}
  const ReplayResult& at(const double* theta, bool sensitivities) {
    const size_t m = spec_.free.size();
    const bool same = valid_ && std::equal(theta, theta + m, key_.begin());
    if (!same || (sensitivities && !has_sensitivities_)) {
      valid_ = false;
      result_ = replay_log(spec_, theta, sensitivities);
      key_.assign(theta, theta + m);
      has_sensitivities_ = sensitivities;
      valid_ = true;
    }
    return result_;
  }
  [[nodiscard]] const ReplaySpec& spec() const { return spec_; }

 private:
  ReplaySpec spec_;
  std::vector<double> key_;
  bool valid_ = false;
  bool has_sensitivities_ = false;
  ReplayResult result_;
};

struct Channel {
  std::string name, unit;
  int state = 0;  // row of x = [i, theta, omega]
  const std::vector<double>* measured = nullptr;
  std::optional<double> given_std;
  double sigma = 1.0;
};

/// r = (y_k - yhat_k) / sigma for one sample of one channel.
class SampleResidual final : public ceres::CostFunction {
 public:
  SampleResidual(ReplayCache* cache, const Channel* channel, size_t k) : cache_(cache), channel_(channel), k_(k) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(cache->spec().free.size()));
    mutable_parameter_block_sizes()->push_back(1);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const bool jac = jacobians != nullptr && (jacobians[0] != nullptr || jacobians[1] != nullptr);
    try {
      const ReplayResult& r = cache_->at(parameters[0], jac);
      const bool angle = channel_->state == 1;
      const auto k = static_cast<Eigen::Index>(k_);
      const double w = 1.0 / channel_->sigma;
      const double yhat = r.x(k, channel_->state) + (angle ? parameters[1][0] : 0.0);
      residuals[0] = w * ((*channel_->measured)[k_] - yhat);
      if (jacobians && jacobians[0]) {
        const auto& s = r.dx_dtheta[k_];
        for (Eigen::Index j = 0; j < s.cols(); ++j) jacobians[0][j] = -w * s(channel_->state, j);
      }
      if (jacobians && jacobians[1]) jacobians[1][0] = angle ? -w : 0.0;
    } catch (const std::runtime_error&) {
      return false;  // CVODES failed at this trial point: Ceres rejects the step
    }
    return true;
  }

 private:
  ReplayCache* cache_;
  const Channel* channel_;
  size_t k_;
};

std::vector<MotorParameter> default_free(MotorInputKind kind) {
  if (kind == MotorInputKind::kVoltage) return {kAllMotorParameters.begin(), kAllMotorParameters.end()};
  return {MotorParameter::kInertia, MotorParameter::kViscousFriction, MotorParameter::kCoulombFriction};
}

std::string signed_list(const Eigen::VectorXd& v, const std::vector<MotorParameter>& free) {
  std::string out;
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (std::abs(v[j]) < 0.1) continue;
    out += fmt::format("{}{:+.2f} log {}", out.empty() ? "" : " ", v[j], parameter_name(free[static_cast<size_t>(j)]));
  }
  return out;
}

// Refuses a log the fit cannot learn from, saying why, before any solving: a time column not
// in seconds (log_time_column.hpp), an input that never changes (nothing
// excites the axis) or an angle that never changes (the axis did not move, or the encoder
// column is wrong).
void check_log_identifiable(const MotorLog& log) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("motor log '{}': not identifiable: {}", log.source, what));
  };
  if (const auto problem = time_column_not_in_seconds(log.t)) fail(*problem);
  const auto [in_min, in_max] = std::minmax_element(log.input.begin(), log.input.end());
  if (!(*in_max > *in_min)) {
    fail(fmt::format("the input column '{}' is constant ({:g}) over the whole log: nothing excites the axis; record a "
                     "chirp, steps or PRBS (docs/motor-identification.md)",
                     to_string(log.input_kind), *in_min));
  }
  const auto [a_min, a_max] = std::minmax_element(log.angle.begin(), log.angle.end());
  if (!(*a_max > *a_min)) {
    fail(fmt::format("the column 'angle' is flat ({:g} rad throughout): the axis did not move (amplifier off, brake on, "
                     "or the wrong encoder column)",
                     *a_min));
  }
}

// What the fit may hand back: every estimate finite and > 0, within 1e6 of its initial guess
// either way (the parameters are estimated as log p; a run-away to 1e300 or .inf is a fit that
// found no minimum, not a motor), and parameters the plant model accepts.
void check_result_plausible(const MotorIdentificationResult& r) {
  constexpr double kMaxRatio = 1e6;
  for (const ParameterEstimate& e : r.estimates) {
    const double ratio = e.estimate / e.initial;
    if (!std::isfinite(e.estimate) || !(e.estimate > 0.0) || !(ratio <= kMaxRatio && ratio >= 1.0 / kMaxRatio)) {
      throw std::invalid_argument(fmt::format(
          "motor log '{}': the fit is not usable: {} = {:g} (initial guess {:g}) is non-finite or implausible (more than "
          "{:g} times off its guess); the log does not determine it: check the units of t and of the columns, add "
          "excitation, or fix it (--free)",
          r.source, parameter_name(e.parameter), e.estimate, e.initial, kMaxRatio));
    }
  }
  try {
    r.params.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("motor log '{}': the fit is not usable: {}", r.source, e.what()));
  }
}

}  // namespace

MotorIdentificationResult identify_motor(const MotorIdentificationRequest& request) {
  const MotorLog& log = request.log;
  log.validate();
  check_log_identifiable(log);
  const auto& opt = request.options;
  request.initial.validate();
  if (!(opt.huber_scale > 0.0)) throw std::invalid_argument("MotorIdentificationOptions.huber_scale must be > 0");
  if (!(opt.max_relative_std > 0.0)) throw std::invalid_argument("MotorIdentificationOptions.max_relative_std must be > 0");
  const std::vector<MotorParameter> free = opt.free ? *opt.free : default_free(log.input_kind);
  if (free.empty()) throw std::invalid_argument(fmt::format("motor identification of '{}': no free parameter", log.source));
  for (size_t a = 0; a < free.size(); ++a) {
    for (size_t b = a + 1; b < free.size(); ++b) {
      if (free[a] == free[b]) throw std::invalid_argument(fmt::format("parameter '{}' is listed twice as free", parameter_name(free[a])));
    }
  }
  const size_t m = free.size();

  ReplaySpec spec;
  spec.t = log.t;
  spec.input = log.input;
  spec.input_kind = log.input_kind;
  spec.fixed = request.initial;
  spec.free = free;
  spec.rtol = opt.rtol;
  spec.atol = opt.atol;
  ReplayCache cache(spec);

  std::vector<Channel> channels;
  channels.push_back({"angle", "rad", 1, &log.angle, opt.angle_noise_std});
  if (log.has_current() && opt.use_current) channels.push_back({"current", "A", 0, &log.current, opt.current_noise_std});
  if (log.has_velocity() && opt.use_velocity) channels.push_back({"velocity", "rad/s", 2, &log.velocity, opt.velocity_noise_std});
  for (auto& c : channels) {
    const double spread = rms_about_mean(*c.measured);
    c.sigma = c.given_std ? *c.given_std : 1e-3 * (spread > 0.0 ? spread : 1.0);
    if (!(c.sigma > 0.0)) throw std::invalid_argument(fmt::format("the {} noise standard deviation must be > 0", c.name));
  }

  std::vector<double> theta(m);
  for (size_t j = 0; j < m; ++j) theta[j] = std::log(parameter_value(request.initial, free[j]));
  double offset = log.angle[0];
  {
    const auto initial_replay = replay_log(spec, theta.data(), false);  // fails loudly on a bad guess
    (void)initial_replay;
  }

  const size_t n = log.size();
  const size_t total = n * channels.size();
  MotorIdentificationResult result;
  result.source = log.source;
  result.input_kind = log.input_kind;
  result.t = log.t;
  result.input = log.input;
  result.options = opt;
  result.options.free = free;

  // Builds and solves one pass; returns the problem so the covariance can use it.
  auto huber = std::make_unique<ceres::HuberLoss>(opt.huber_scale);
  auto solve = [&](bool robust, ceres::Problem& problem) {
    for (const auto& c : channels) {
      for (size_t k = 0; k < n; ++k) {
        problem.AddResidualBlock(new SampleResidual(&cache, &c, k), robust ? huber.get() : nullptr, theta.data(), &offset);
      }
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = opt.max_iterations;
    so.num_threads = 1;  // the replay cache is shared by all residual blocks
    so.function_tolerance = 1e-12;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-10;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (result.solver.iterations == 0) result.solver.initial_cost = summary.initial_cost;
    result.solver.iterations += static_cast<int>(summary.iterations.size()) - 1;
    result.solver.final_cost = summary.final_cost;
    result.solver.converged = summary.termination_type == ceres::CONVERGENCE;
    result.solver.termination = summary.message;
  };
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;

  auto estimate_sigmas = [&] {
    const auto& r = cache.at(theta.data(), false);
    const double dof = static_cast<double>(total) / static_cast<double>(total - (m + 1));
    for (auto& c : channels) {
      if (c.given_std) continue;
      double ssr = 0.0;
      for (size_t k = 0; k < n; ++k) {
        const double yhat = r.x(static_cast<Eigen::Index>(k), c.state) + (c.state == 1 ? offset : 0.0);
        ssr += std::pow((*c.measured)[k] - yhat, 2);
      }
      const double s = std::sqrt(ssr / static_cast<double>(n) * dof);
      if (s > 0.0) c.sigma = s;
    }
  };

  {
    // A plain least-squares pass first: from a poor initial guess every residual would be an
    // "outlier" to the Huber loss, whose near-L1 behaviour then converges slowly or to a
    // different point. Its residuals also give the noise estimates.
    ceres::Problem first(po);
    solve(false, first);
    estimate_sigmas();
  }
  bool any_estimated = false;
  for (const auto& c : channels) any_estimated = any_estimated || !c.given_std;
  if (any_estimated && channels.size() > 1) {
    // The first pass weighted the channels by guessed scales; with the estimated sigmas the
    // weighted optimum moves, so solve once more before the final noise estimate.
    ceres::Problem second(po);
    solve(false, second);
    estimate_sigmas();
  }
  ceres::Problem problem(po);
  solve(true, problem);
  if (!result.solver.converged) {
    result.warnings.push_back(fmt::format("the solver did not converge: {}", result.solver.termination));
  }

  // Covariance of (theta, offset).
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {theta.data(), theta.data()}, {theta.data(), &offset}, {&offset, &offset}};
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(m + 1), static_cast<Eigen::Index>(m + 1), kNaN);
  // Ceres' covariance needs the Jacobian at the solution; where the replay fails there (CVODES
  // refusing the tolerances, say) ceres::Covariance::Compute does not report it but crashes, so
  // the Jacobian is evaluated first (the replay cache makes the second evaluation free).
  ceres::Problem::EvaluateOptions probe_options;
  probe_options.parameter_blocks = {theta.data(), &offset};
  ceres::CRSMatrix probe;
  const bool jacobian_ok = problem.Evaluate(probe_options, nullptr, nullptr, nullptr, &probe);
  if (!jacobian_ok) {
    result.warnings.push_back("the replay failed at the solution when its sensitivities were asked for: no covariance "
                              "(loosen rtol/atol)");
  }
  result.covariance_available = jacobian_ok && covariance.Compute(blocks, &problem);
  if (result.covariance_available) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full(m + 1, m + 1);
    result.covariance_available = covariance.GetCovarianceMatrix({theta.data(), &offset}, full.data());
    cov = full;
  }

  // Estimates.
  result.params = request.initial;
  for (size_t j = 0; j < m; ++j) {
    if (set_parameter_value(result.params, free[j], std::exp(theta[j]))) {
      result.warnings.push_back(fmt::format(
          "the estimated inertia {:.4g} kg*m^2 is below the fixed reflected rotor inertia N^2 J_m = {:.4g}: written as "
          "rotor_inertia = J / N^2, load_inertia = 0",
          std::exp(theta[j]), request.initial.gear_ratio * request.initial.gear_ratio * request.initial.rotor_inertia));
    }
  }
  result.angle_offset = offset;
  result.angle_offset_std = std::sqrt(cov(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m)));
  const Eigen::MatrixXd cov_theta = cov.topLeftCorner(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  result.correlation = Eigen::MatrixXd::Constant(cov_theta.rows(), cov_theta.cols(), kNaN);
  for (size_t j = 0; j < m; ++j) {
    ParameterEstimate e;
    e.parameter = free[j];
    e.initial = parameter_value(request.initial, free[j]);
    e.estimate = std::exp(theta[j]);
    const auto jj = static_cast<Eigen::Index>(j);
    e.relative_std = std::sqrt(cov_theta(jj, jj));
    e.std = e.estimate * e.relative_std;
    e.identifiable = result.covariance_available && e.relative_std <= opt.max_relative_std;
    result.estimates.push_back(e);
  }
  result.covariance = result.correlation;
  if (result.covariance_available) {
    const Eigen::VectorXd s = cov_theta.diagonal().cwiseSqrt();
    result.correlation = cov_theta.cwiseQuotient(s * s.transpose());
    Eigen::VectorXd p(static_cast<Eigen::Index>(m));
    for (size_t j = 0; j < m; ++j) p[static_cast<Eigen::Index>(j)] = result.estimates[j].estimate;
    result.covariance = p.asDiagonal() * cov_theta * p.asDiagonal();  // delta method, D Sigma_theta D
    result.covariance = 0.5 * (result.covariance + result.covariance.transpose());
  }

  // Identifiability: the poorly determined directions and the parameters they move.
  std::vector<Eigen::VectorXd> weak_directions;
  if (result.covariance_available) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov_theta);
    for (Eigen::Index d = 0; d < eig.eigenvalues().size(); ++d) {
      const double sd = std::sqrt(std::max(0.0, eig.eigenvalues()[d]));
      if (sd > opt.max_relative_std) {
        weak_directions.push_back(eig.eigenvectors().col(d));
        result.warnings.push_back(fmt::format(
            "the log does not determine the direction ({}) in log-parameter space: its standard deviation is {:.3g} "
            "(threshold {:.3g}); only combinations orthogonal to it are identified",
            signed_list(eig.eigenvectors().col(d), free), sd, opt.max_relative_std));
      }
    }
  } else if (jacobian_ok) {
    // Rank deficient: find the null space from the Jacobian itself.
    const ceres::CRSMatrix& crs = probe;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r) {
      for (int q = crs.rows[static_cast<size_t>(r)]; q < crs.rows[static_cast<size_t>(r) + 1]; ++q) {
        J(r, crs.cols[static_cast<size_t>(q)]) = crs.values[static_cast<size_t>(q)];
      }
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    const auto& sv = svd.singularValues();
    for (Eigen::Index d = 0; d < sv.size(); ++d) {
      if (sv[d] <= 1e-7 * sv[0]) {
        const Eigen::VectorXd v = svd.matrixV().col(d).head(static_cast<Eigen::Index>(m));
        weak_directions.push_back(v);
        result.warnings.push_back(fmt::format("the Jacobian is rank deficient: the direction ({}) does not change the fit at all",
                                              signed_list(v, free)));
      }
    }
    result.warnings.push_back("the covariance is not available (rank-deficient problem): standard deviations are unknown");
  }
  for (auto& e : result.estimates) {
    bool in_weak = false;
    size_t j = static_cast<size_t>(&e - result.estimates.data());
    for (const auto& v : weak_directions) in_weak = in_weak || std::abs(v[static_cast<Eigen::Index>(j)]) >= 0.1;
    if (in_weak) e.identifiable = false;
    if (e.identifiable) continue;
    std::string why;
    const MotorParameter p = e.parameter;
    const bool voltage = log.input_kind == MotorInputKind::kVoltage;
    const bool current_used = log.has_current() && opt.use_current;
    if (!voltage && (p == MotorParameter::kResistance || p == MotorParameter::kInductance)) {
      why = "with a current command the electrical equation is bypassed, so R and L have no effect on the log";
    } else if (!voltage && (p == MotorParameter::kTorqueConstant || p == MotorParameter::kInertia ||
                            p == MotorParameter::kViscousFriction || p == MotorParameter::kCoulombFriction)) {
      why = "with a current command only K/J, b/J and tau_c/J are observable: fix one of K or J";
    } else if (voltage && !current_used) {
      why = "without a current column, voltage to angle determines only N K/(L J), b/J + R/L, (R b + N^2 K^2)/(L J) "
            "and tau_c/J, four combinations of the six parameters (for example J, b, tau_c up by c and R, L down by c "
            "fit equally): log the current, or fix the resistance and the inductance";
    } else if (p == MotorParameter::kInductance) {
      why = fmt::format("L shows only near the electrical corner R/(2 pi L) = {:.0f} Hz and within a few samples of each "
                        "input change; the log samples at {:.0f} Hz: log the current at a higher rate and excite with fast "
                        "steps or PRBS, or fix the inductance",
                        result.params.resistance / (2.0 * std::numbers::pi * result.params.inductance),
                        static_cast<double>(n - 1) / (log.t.back() - log.t.front()));
    } else if (p == MotorParameter::kCoulombFriction) {
      why = "the excitation rarely reverses or holds the speed near zero, where Coulomb friction shows";
    } else if (p == MotorParameter::kViscousFriction) {
      why = "b omega is small beside the back-EMF damping N^2 K^2 / R at the speeds reached: excite at higher speed";
    } else {
      why = "the excitation does not separate it from the other parameters";
    }
    const std::string spread = std::isfinite(e.relative_std) ? fmt::format("relative std {:.3g} %", 100.0 * e.relative_std)
                                                             : std::string("no standard deviation");
    result.warnings.push_back(fmt::format("parameter '{}' is not identifiable from this log ({}): {}", parameter_name(p),
                                          spread, why));
  }
  if (result.covariance_available) {
    for (size_t a = 0; a < m; ++a) {
      for (size_t b = a + 1; b < m; ++b) {
        const double rho = result.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
        if (std::abs(rho) > opt.max_correlation) {
          result.warnings.push_back(fmt::format("parameters '{}' and '{}' are correlated (rho = {:.4f}): the log mostly "
                                                "determines a combination of the two",
                                                parameter_name(free[a]), parameter_name(free[b]), rho));
        }
      }
    }
  }

  // Channel fits at the estimate.
  const auto& r = cache.at(theta.data(), false);
  for (const auto& c : channels) {
    std::vector<double> simulated;
    for (size_t k = 0; k < n; ++k) simulated.push_back(r.x(static_cast<Eigen::Index>(k), c.state) + (c.state == 1 ? offset : 0.0));
    ChannelFit f = make_channel_fit(c.name, c.unit, *c.measured, std::move(simulated), c.sigma, !c.given_std);
    result.channels.push_back(std::move(f));
  }
  check_result_plausible(result);
  return result;
}

}  // namespace saccade::identification::motor
