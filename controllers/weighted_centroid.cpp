// Weighted-centroid gaze control (Zhao et al. eq. (15)-(16)); see weighted_centroid.hpp.
#include "controllers/weighted_centroid.hpp"

#include <fmt/format.h>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/optics/image_jacobian.hpp"
#include "model/optics/switching_points.hpp"

namespace saccade::controllers {

namespace {
constexpr int kMaxCameras = 16;

void check_breakpoints(const std::vector<double>& d) {
  if (d.size() < 2) throw std::invalid_argument("centroid weights need at least 2 breakpoints D_i");
  for (size_t k = 0; k < d.size(); ++k) {
    if (!std::isfinite(d[k])) throw std::invalid_argument(fmt::format("breakpoint D_{} is not finite", k + 1));
    if (k > 0 && !(d[k] > d[k - 1])) {
      throw std::invalid_argument(fmt::format("breakpoints must ascend strictly (D_{} = {} <= D_{} = {})", k + 1, d[k], k, d[k - 1]));
    }
  }
}

// Weights of eq. (16) into `w` (size = breakpoints), no allocation.
void weights_into(double z, const std::vector<double>& d, std::span<double> w) {
  std::fill(w.begin(), w.end(), 0.0);
  const size_t n = d.size();
  if (!(z > d.front())) {  // z <= D_1, and NaN
    w[0] = 1.0;
    return;
  }
  if (z > d.back()) {
    w[n - 1] = 1.0;
    return;
  }
  for (size_t k = 0; k + 1 < n; ++k) {
    if (z <= d[k + 1]) {  // Zhao et al., eq. (16): D_k < z <= D_{k+1}
      const double span = d[k + 1] - d[k];
      w[k] = (d[k + 1] - z) / span;
      w[k + 1] = (z - d[k]) / span;
      return;
    }
  }
}
}  // namespace

std::vector<double> centroid_weights(double z, const std::vector<double>& breakpoints) {
  check_breakpoints(breakpoints);
  std::vector<double> w(breakpoints.size());
  weights_into(z, breakpoints, w);
  return w;
}

GazeCorrection weighted_centroid_step(std::span<const CentroidTerm> terms) {
  GazeCorrection out;
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  double total_weight = 0.0;
  for (const CentroidTerm& term : terms) {
    if (!(term.weight > 0.0)) continue;
    const Eigen::Vector2d e = term.centroid - term.target;
    normal += term.weight * term.jacobian.transpose() * term.jacobian;
    gradient += term.weight * term.jacobian.transpose() * e;
    out.cost += term.weight * e.squaredNorm();  // Zhao et al., eq. (15)
    total_weight += term.weight;
  }
  if (!(total_weight > 0.0)) return out;
  // Reciprocal condition number of the symmetric 2 x 2 normal matrix from its eigenvalues.
  const double tr = normal.trace(), det = normal.determinant();
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double l_max = 0.5 * tr + disc, l_min = 0.5 * tr - disc;
  if (!(l_max > 0.0) || !(l_min / l_max > 1e-12)) return out;
  out.delta = -normal.inverse() * gradient;
  out.ok = out.delta.allFinite();
  if (!out.ok) {
    out.delta.setZero();
    return out;
  }
  for (const CentroidTerm& term : terms) {
    if (!(term.weight > 0.0)) continue;
    out.predicted_cost += term.weight * (term.centroid + term.jacobian * out.delta - term.target).squaredNorm();
  }
  return out;
}

void WeightedCentroidParams::validate(int camera_count) const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("WeightedCentroidParams." + what); };
  if (!(std::isfinite(period) && period > 0.0)) fail(fmt::format("period must be finite and > 0 (got {})", period));
  if (!(std::isfinite(offset) && offset >= 0.0)) fail(fmt::format("offset must be finite and >= 0 (got {})", offset));
  if (static_cast<int>(breakpoints.size()) != camera_count) {
    fail(fmt::format("breakpoints must have one value per camera ({}), got {}", camera_count, breakpoints.size()));
  }
  try {
    check_breakpoints(breakpoints);
  } catch (const std::invalid_argument& e) {
    fail(std::string("breakpoints: ") + e.what());
  }
  if (!fixed_target.allFinite()) fail("fixed_target must be finite");
  if (!(std::isfinite(fallback_depth) && fallback_depth > 0.0)) fail(fmt::format("fallback_depth must be > 0 (got {})", fallback_depth));
  if (!(max_correction > 0.0)) fail(fmt::format("max_correction must be > 0 (got {})", max_correction));
  if (!initial_reference.allFinite()) fail("initial_reference must be finite");
  if (weighting == CentroidWeighting::kSelected && static_cast<int>(switching_points.size()) != camera_count - 1) {
    fail(fmt::format("switching_points must have {} values for weighting 'selected' (got {})", camera_count - 1,
                     switching_points.size()));
  }
}

WeightedCentroidController::WeightedCentroidController(model::optics::CameraHead head, WeightedCentroidParams params)
    : head_(std::move(head)), params_(std::move(params)) {
  if (head_.camera_count() > kMaxCameras) {
    throw std::invalid_argument(fmt::format("WeightedCentroidController supports at most {} cameras", kMaxCameras));
  }
  params_.validate(head_.camera_count());
  declare_input(model::PortSpec::vector("centroids", 2 * head_.camera_count(), "px"));
  declare_input(model::PortSpec::vector("frame_angles", 2, "rad"));
  declare_input(model::PortSpec::vector("angles", 2, "rad"));
  declare_input(model::PortSpec::vector("target", 3, "m"));
  declare_input(model::PortSpec::vector("target_valid", 1, "1"));
  declare_output(model::PortSpec::vector("reference", 2, "rad"));
  declare_input(model::PortSpec::vector("target_velocity", 3, "m/s"));
  declare_output(model::PortSpec::vector("weights", head_.camera_count(), "1"));
  declare_output(model::PortSpec::vector("reference_rate", 2, "rad/s"));
  declare_discrete_state(2);
}

std::optional<model::Period> WeightedCentroidController::period() const {
  return model::Period{params_.period, params_.offset};
}

model::BlockState WeightedCentroidController::initial_state() const {
  model::BlockState s;
  s.xd = params_.initial_reference;
  return s;
}

Eigen::Vector2d WeightedCentroidController::image_target(int number) const {
  if (params_.image_target == ImageTarget::kFixed) return params_.fixed_target;
  const auto& K = head_.camera(number).intrinsics;
  return {K.cx(), K.cy()};
}

Eigen::Vector2d WeightedCentroidController::reference(const model::InputPorts& u, const Eigen::Vector2d& held,
                                                      std::span<double> weights) const {
  const bool have_target = u[kTargetValid][0] > 0.5 && u[kTarget].allFinite();
  const Eigen::Vector3d p_W = have_target ? Eigen::Vector3d(u[kTarget]) : Eigen::Vector3d::Zero();
  const bool predict = params_.use_prediction && have_target;
  const Eigen::Vector2d q_base = predict ? Eigen::Vector2d(u[kAngles]) : Eigen::Vector2d(u[kFrameAngles]);
  const Eigen::VectorXd& centroids = u[kCentroids];
  return solve(predict ? nullptr : &centroids, have_target, p_W, q_base, held, weights);
}

Eigen::Vector2d WeightedCentroidController::reference_rate(const model::InputPorts& u) const {
  if (!params_.feed_forward) return Eigen::Vector2d::Zero();
  const bool have_target = u[kTargetValid][0] > 0.5 && u[kTarget].allFinite() && u[kTargetVelocity].allFinite();
  if (!have_target) return Eigen::Vector2d::Zero();
  const Eigen::Vector3d p_W(u[kTarget]), v(u[kTargetVelocity]);
  const Eigen::Vector2d q(u[kAngles]);
  const double h = 0.5 * params_.period;
  const Eigen::Vector2d nan = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector2d ahead = solve(nullptr, true, p_W + h * v, q, nan, {});
  const Eigen::Vector2d behind = solve(nullptr, true, p_W - h * v, q, nan, {});
  const Eigen::Vector2d rate = (ahead - behind) / (2.0 * h);
  return rate.allFinite() ? rate : Eigen::Vector2d::Zero();
}

Eigen::Vector2d WeightedCentroidController::solve(const Eigen::VectorXd* centroids, bool have_target,
                                                  const Eigen::Vector3d& p_W, const Eigen::Vector2d& q_base,
                                                  const Eigen::Vector2d& held, std::span<double> weights) const {
  const int n = head_.camera_count();
  for (double& wi : weights) wi = 0.0;
  const bool predict = centroids == nullptr;
  std::array<CentroidTerm, kMaxCameras> terms{};
  std::array<bool, kMaxCameras> usable{};
  std::array<double, kMaxCameras> w{};
  for (int i = 1; i <= n; ++i) {
    const auto k = static_cast<size_t>(i - 1);
    CentroidTerm& term = terms[k];
    term.target = image_target(i);
    Eigen::Vector3d p_jac;
    if (predict) {
      const Eigen::Vector3d p_C = head_.X_WC(i, q_base[0], q_base[1]).inverse() * p_W;
      const auto c = head_.camera(i).intrinsics.project(p_C);
      if (!c) continue;
      term.centroid = *c;
      p_jac = p_W;
    } else {
      term.centroid = centroids->segment<2>(2 * (i - 1));
      if (!term.centroid.allFinite()) continue;
      if (have_target) {
        p_jac = p_W;
      } else {
        const Eigen::Isometry3d X_WC = head_.X_WC(i, q_base[0], q_base[1]);
        p_jac = X_WC * head_.camera(i).intrinsics.unproject(term.centroid, params_.fallback_depth);
      }
    }
    const auto J = model::optics::image_jacobian_pan_tilt(head_, i, q_base[0], q_base[1], p_jac);
    if (!J) continue;
    term.jacobian = *J;
    usable[k] = true;
  }

  // Zhao et al., eq. (16): weights from the depth along the head's optical axes at q_base.
  const double z = have_target ? (head_.X_WH(q_base[0], q_base[1]).inverse() * p_W).z() : params_.fallback_depth;
  weights_into(z, params_.breakpoints, std::span<double>(w.data(), static_cast<size_t>(n)));
  if (params_.weighting == CentroidWeighting::kSelected && have_target) {
    // eq. (16)'s ramps collapsed onto eq. (7)'s switching points (file comment).
    const int selected = model::optics::camera_for_depth(z, params_.switching_points);
    if (selected >= 1 && selected <= n && usable[static_cast<size_t>(selected - 1)]) {
      for (int k = 0; k < n; ++k) w[static_cast<size_t>(k)] = k == selected - 1 ? 1.0 : 0.0;
    }
  }
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    if (!usable[static_cast<size_t>(k)]) w[static_cast<size_t>(k)] = 0.0;
    sum += w[static_cast<size_t>(k)];
  }
  if (!(sum > 0.0)) {
    for (int k = 0; k < n; ++k) {
      if (usable[static_cast<size_t>(k)]) {
        w[static_cast<size_t>(k)] = 1.0;
        sum = 1.0;
        break;
      }
    }
  }
  if (!(sum > 0.0)) return held;
  for (int k = 0; k < n; ++k) terms[static_cast<size_t>(k)].weight = w[static_cast<size_t>(k)] / sum;
  for (size_t k = 0; k < weights.size() && k < static_cast<size_t>(n); ++k) weights[k] = terms[k].weight;

  const GazeCorrection step = weighted_centroid_step(std::span<const CentroidTerm>(terms.data(), static_cast<size_t>(n)));
  if (!step.ok) return held;
  const Eigen::Vector2d delta = step.delta.cwiseMax(-params_.max_correction).cwiseMin(params_.max_correction);
  return q_base + delta;
}

void WeightedCentroidController::update(double /*t*/, const model::BlockState& x, const model::InputPorts& u,
                                        Eigen::Ref<Eigen::VectorXd> xd_next) const {
  xd_next = reference(u, x.xd.head<2>());
}

void WeightedCentroidController::output(double /*t*/, const model::BlockState& x, const model::InputPorts& u,
                                        model::OutputPorts& y) const {
  Eigen::VectorXd& w = y[kWeights];
  y[kReference] = reference(u, x.xd.head<2>(), std::span<double>(w.data(), static_cast<size_t>(w.size())));
  y[kReferenceRate] = reference_rate(u);
}

}  // namespace saccade::controllers
