// Ceres problem of the rig calibration. Two autodiff functors cover every observation: a
// camera that is its view's anchor sees the board pose directly; any other camera sees it
// through its own extrinsics and the inverse of the anchor's (camera 1's extrinsics are a
// constant identity block, so one functor serves both "anchor is camera 1" and "observer is
// camera 1"). Ceres forbids the same block twice in one residual, hence the split.
#include "identification/calibration/bundle_adjustment.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <fmt/format.h>

#include "identification/calibration/opencv_camera_model.hpp"

namespace saccade::identification::calibration {

namespace {

using Block6 = std::array<double, 6>;

Block6 to_block(const RigidTransform& X) {
  const Eigen::Vector3d r = X.rvec();
  return {r.x(), r.y(), r.z(), X.t.x(), X.t.y(), X.t.z()};
}

RigidTransform from_block(const Block6& b) {
  return RigidTransform::from_rvec_tvec(Eigen::Vector3d(b[0], b[1], b[2]),
                                        Eigen::Vector3d(b[3], b[4], b[5]));
}

// Board point P_B -> camera A: p_A = R(board) P_B + t(board).
template <typename T>
void board_to_camera(const T* board, const T* P, T* p) {
  ceres::AngleAxisRotatePoint(board, P, p);
  p[0] += board[3];
  p[1] += board[4];
  p[2] += board[5];
}

struct DirectCornerCost {
  DirectCornerCost(const cv::Point3d& P, const cv::Point2d& uv) : P_{P.x, P.y, P.z}, uv_{uv.x, uv.y} {}

  template <typename T>
  bool operator()(const T* intr, const T* board, T* residual) const {
    const T P[3] = {T(P_[0]), T(P_[1]), T(P_[2])};
    T p[3];
    board_to_camera(board, P, p);
    T uv[2];
    model::optics::project(intr, p, uv);
    residual[0] = uv[0] - T(uv_[0]);
    residual[1] = uv[1] - T(uv_[1]);
    return true;
  }

  std::array<double, 3> P_;
  std::array<double, 2> uv_;
};

struct ChainedCornerCost {
  ChainedCornerCost(const cv::Point3d& P, const cv::Point2d& uv) : P_{P.x, P.y, P.z}, uv_{uv.x, uv.y} {}

  // X_CcB = X_CcC1 * inverse(X_CaC1) * X_CaB.
  template <typename T>
  bool operator()(const T* intr, const T* observer, const T* anchor, const T* board,
                  T* residual) const {
    const T P[3] = {T(P_[0]), T(P_[1]), T(P_[2])};
    T p_a[3];
    board_to_camera(board, P, p_a);
    // p_1 = R_a^T (p_a - t_a): rotating by -rvec is the inverse rotation.
    const T d[3] = {p_a[0] - anchor[3], p_a[1] - anchor[4], p_a[2] - anchor[5]};
    const T minus_r[3] = {-anchor[0], -anchor[1], -anchor[2]};
    T p_1[3];
    ceres::AngleAxisRotatePoint(minus_r, d, p_1);
    T p_c[3];
    board_to_camera(observer, p_1, p_c);
    T uv[2];
    model::optics::project(intr, p_c, uv);
    residual[0] = uv[0] - T(uv_[0]);
    residual[1] = uv[1] - T(uv_[1]);
    return true;
  }

  std::array<double, 3> P_;
  std::array<double, 2> uv_;
};

}  // namespace

BundleAdjustmentSolution bundle_adjust(const std::vector<CameraCorners>& cameras,
                                       const ChessboardSpec& board, const RigParameters& initial,
                                       const BundleAdjustmentOptions& options) {
  const std::size_t n = cameras.size();
  if (initial.intrinsics.size() != n || initial.camera_from_first.size() != n ||
      (n > 0 && initial.boards.size() != cameras.front().views.size())) {
    throw std::invalid_argument("bundle_adjust: initial rig does not match the cameras' sizes");
  }
  if (!(options.huber_scale_px > 0.0)) {
    throw std::invalid_argument("bundle_adjust: huber_scale_px must be > 0");
  }
  std::vector<std::array<double, 9>> intr(n);
  std::vector<Block6> ext(n);
  std::vector<Block6> boards(initial.boards.size());
  for (std::size_t c = 0; c < n; ++c) {
    intr[c] = initial.intrinsics[c].to_array();
    ext[c] = c == 0 ? Block6{} : to_block(initial.camera_from_first[c]);
  }
  for (std::size_t v = 0; v < boards.size(); ++v) {
    if (initial.boards[v].anchor >= 0) {
      boards[v] = to_block(initial.boards[v].camera_from_board);
    }
  }

  ceres::Problem problem;
  ceres::LossFunction* loss = new ceres::HuberLoss(options.huber_scale_px);
  bool loss_owned = false;
  int corner_count = 0;
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t v = 0; v < cameras[c].views.size(); ++v) {
      const CameraView& view = cameras[c].views[v];
      if (!view.found) {
        continue;
      }
      const int a = initial.boards[v].anchor;
      if (a < 0) {
        throw std::invalid_argument(fmt::format("bundle_adjust: view {} has no anchor", v));
      }
      const auto object = board.object_points(view.ids);
      for (std::size_t i = 0; i < view.corners.size(); ++i) {
        if (static_cast<int>(c) == a) {
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<DirectCornerCost, 2, 9, 6>(
                  new DirectCornerCost(object[i], view.corners[i])),
              loss, intr[c].data(), boards[v].data());
        } else {
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<ChainedCornerCost, 2, 9, 6, 6, 6>(
                  new ChainedCornerCost(object[i], view.corners[i])),
              loss, intr[c].data(), ext[c].data(), ext[static_cast<std::size_t>(a)].data(),
              boards[v].data());
        }
        loss_owned = true;
        ++corner_count;
      }
    }
  }
  if (!loss_owned) {
    delete loss;
    throw std::invalid_argument("bundle_adjust: no observation to adjust");
  }
  if (problem.HasParameterBlock(ext[0].data())) {
    problem.SetParameterBlockConstant(ext[0].data());
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-14;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);

  BundleAdjustmentSolution out;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.termination = summary.message;
  out.rig = initial;
  for (std::size_t c = 0; c < n; ++c) {
    out.rig.intrinsics[c] = Intrinsics::from_array(intr[c].data());
    out.rig.camera_from_first[c] = c == 0 ? RigidTransform{} : from_block(ext[c]);
  }
  for (std::size_t v = 0; v < boards.size(); ++v) {
    if (initial.boards[v].anchor >= 0) {
      out.rig.boards[v].camera_from_board = from_block(boards[v]);
    }
  }
  out.reprojection = evaluate_rig(cameras, board, out.rig);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.intrinsics_std.assign(n, {nan, nan, nan, nan, nan, nan, nan, nan, nan});
  out.rotation_std_rad.assign(n, {nan, nan, nan});
  out.translation_std_m.assign(n, {nan, nan, nan});
  out.baseline_std_m.assign(n, nan);
  out.rotation_std_rad[0] = {0.0, 0.0, 0.0};
  out.translation_std_m[0] = {0.0, 0.0, 0.0};
  out.baseline_std_m[0] = 0.0;
  const int dof = 2 * corner_count - problem.NumParameters() +
                  (problem.HasParameterBlock(ext[0].data()) ? 6 : 0);
  out.sigma_px = dof > 0 ? std::sqrt(out.reprojection.sum_squared_px2 / dof) : nan;
  if (!options.compute_covariance || !(dof > 0)) {
    return out;
  }

  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::SPARSE_QR;
  cov_options.num_threads = 1;
  ceres::Covariance covariance(cov_options);
  std::vector<const double*> blocks;
  for (std::size_t c = 0; c < n; ++c) {
    blocks.push_back(intr[c].data());
    if (c > 0) {
      blocks.push_back(ext[c].data());
    }
  }
  // Every pair of blocks (the cross terms too): the joint covariance a draw of the whole rig needs.
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i; j < blocks.size(); ++j) {
      pairs.emplace_back(blocks[i], blocks[j]);
    }
  }
  if (!covariance.Compute(pairs, &problem)) {
    return out;
  }
  const auto size = static_cast<Eigen::Index>(9 * n + 6 * (n - 1));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> joint(size, size);
  if (!covariance.GetCovarianceMatrix(blocks, joint.data())) {
    return out;
  }
  out.covariance_available = true;
  const double s2 = out.sigma_px * out.sigma_px;
  out.parameter_covariance = s2 * joint;
  out.parameter_covariance = 0.5 * (out.parameter_covariance + out.parameter_covariance.transpose()).eval();
  const Eigen::MatrixXd& C = out.parameter_covariance;
  const auto sd = [&](Eigen::Index i) { return std::sqrt(std::max(0.0, C(i, i))); };
  Eigen::Index row = 0;  // the first row of camera c's blocks
  for (std::size_t c = 0; c < n; ++c) {
    for (int i = 0; i < 9; ++i) {
      out.intrinsics_std[c][static_cast<std::size_t>(i)] = sd(row + i);
    }
    row += 9;
    if (c == 0) {
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      out.rotation_std_rad[c][static_cast<std::size_t>(i)] = sd(row + i);
      out.translation_std_m[c][static_cast<std::size_t>(i)] = sd(row + 3 + i);
    }
    // baseline = |t|: d baseline / d t = t^T / |t|.
    const Eigen::Vector3d t(ext[c][3], ext[c][4], ext[c][5]);
    const Eigen::Vector3d u = t.normalized();
    const Eigen::Matrix3d Ct = C.block<3, 3>(row + 3, row + 3);
    out.baseline_std_m[c] = std::sqrt(std::max(0.0, u.dot(Ct * u)));
    row += 6;
  }
  return out;
}

}  // namespace saccade::identification::calibration
