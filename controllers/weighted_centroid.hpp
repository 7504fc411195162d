// The weighted-centroid gaze controller of Zhao et al. 2011, III-B step (6): the pan/tilt
// correction that minimises the weighted sum of squared image-centroid errors of the cameras,
//
//   F = sum_i w_i || c_i - x_i ||^2                                   Zhao et al., eq. (15)
//
// with the depth-dependent weights of eq. (16) (breakpoints D_1..D_I of eq. (17)-(20), from the
// switching points in force), linearised through each camera's pan/tilt image Jacobian
// J_i = d c_i / d(pan, tilt) (model/optics/image_jacobian.hpp): c_i(q + delta) ~ c_i + J_i delta,
// so the minimiser is one weighted Gauss-Newton step
//
//   delta = -( sum_i w_i J_i^T J_i )^-1  sum_i w_i J_i^T (c_i - x_i)
//
// and the angle reference is q_base + delta, q_base being the platform angles at which the
// centroids c_i hold. The block feeds that reference to the joint servo (controllers/
// joint_servo.hpp). Not in the paper (an addition, off by default: `feed_forward`): the rate of
// that reference along the target's estimated velocity v (the Kalman filter's),
//   thetadot_ref = d/dt (q_base + delta(p + v t)) at fixed q_base
//                ~ (ref(p + v h) - ref(p - v h)) / (2 h),   h = T / 2,
// for the servo's reference-rate feed-forward. Also an addition (`weights: selected`, default
// `eq16`): the weights of eq. (16) with their ramps collapsed to steps at the switching points,
// w = e_s with s the well-focused camera of eq. (7) at the estimate's depth: the head centres the
// camera whose centroid is the tracking output. With eq. (16)'s ramps the step is a compromise
// between two cameras whose axes are 23 mm apart, which leaves the selected camera off centre by
// w_other x (parallax) across the whole ramp (docs/zhao2011.md, section 9). docs/zhao2011.md says what x_i is (the principal point by default, the
// paper's (256, 256) on request) and how cameras that do not see the object are handled.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <span>
#include <vector>

#include "model/block.hpp"
#include "model/optics/camera_head.hpp"

namespace saccade::controllers {

/// Zhao et al., eq. (16), generalised to I cameras: the weights of the cameras at depth z [m]
/// for breakpoints D_1 < ... < D_I [m] (eq. (17)-(20)):
///   w = e_1                                              z <= D_1
///   w_k = (D_{k+1} - z)/(D_{k+1} - D_k), w_{k+1} = (z - D_k)/(D_{k+1} - D_k)   D_k < z <= D_{k+1}
///   w = e_I                                              z > D_I
/// Element k belongs to camera k + 1; the weights sum to 1. A NaN depth gives e_1.
/// @throws std::invalid_argument if fewer than 2 breakpoints or not strictly ascending
[[nodiscard]] std::vector<double> centroid_weights(double z, const std::vector<double>& breakpoints);

/// One camera's term of eq. (15).
struct CentroidTerm {
  Eigen::Vector2d centroid;  ///< c_i [px]
  Eigen::Vector2d target;    ///< x_i [px], the image point the controller drives c_i to
  Eigen::Matrix2d jacobian;  ///< J_i = d c_i / d(pan, tilt) [px/rad]
  double weight = 0.0;       ///< w_i (>= 0)
};

/// Result of one Gauss-Newton step.
struct GazeCorrection {
  bool ok = false;                      ///< false: no weight, or sum w J^T J is singular
  Eigen::Vector2d delta = Eigen::Vector2d::Zero();  ///< [pan, tilt] correction [rad]
  double cost = 0.0;                    ///< F before the step [px^2]
  double predicted_cost = 0.0;          ///< F of the linearised model after the step [px^2]
};

/// The weighted Gauss-Newton step of eq. (15) (file comment). Terms with zero weight are
/// skipped; the step is refused (ok = false) when the normal matrix has reciprocal condition
/// number below 1e-12 or no term has weight. No allocation, no exceptions.
[[nodiscard]] GazeCorrection weighted_centroid_step(std::span<const CentroidTerm> terms);

/// Where the controller's image target x_i lies.
enum class ImageTarget {
  kPrincipalPoint,  ///< (c_x, c_y) of each camera: (255.5, 255.5) for the ideal 512 x 512 head
  kFixed,           ///< one fixed pixel for every camera, e.g. the paper's (256, 256)
};

/// Which weights eq. (15) uses.
enum class CentroidWeighting {
  kEq16,      ///< eq. (16) as written
  kSelected,  ///< the eq. (7) camera alone (not in the paper; file comment)
};

/// Parameters of the controller block.
struct WeightedCentroidParams {
  double period = 0.002;                  ///< T [s] (500 Hz, Zhao et al. III-B)
  double offset = 0.0;                    ///< first instant [s]
  std::vector<double> breakpoints;        ///< D_1..D_I [m] (eq. (17)-(20))
  ImageTarget image_target = ImageTarget::kPrincipalPoint;
  Eigen::Vector2d fixed_target{256.0, 256.0};  ///< x for kFixed [px] (Zhao et al. III-B(6))
  bool use_prediction = false;            ///< aim at the target filter's predicted point
  double fallback_depth = 0.35;           ///< depth [m] used before any 3-D estimate exists
  double max_correction = 0.5;            ///< |delta| limit per axis [rad]
  Eigen::Vector2d initial_reference = Eigen::Vector2d::Zero();  ///< held until the first step [rad]
  bool feed_forward = false;              ///< output the reference rate along target_velocity (not in the paper)
  CentroidWeighting weighting = CentroidWeighting::kEq16;  ///< kSelected: not in the paper
  std::vector<double> switching_points;   ///< z_12, z_23, ... [m] (eq. (7)), for kSelected

  /// @throws std::invalid_argument naming the field ("WeightedCentroidParams.period ...")
  void validate(int camera_count) const;
};

/// The controller as a sampled block (period T).
///
/// | port         | dir | size | unit | |
/// |--------------|-----|------|------|-|
/// | centroids    | in  | 2I   | px   | c_i = (u, v) of camera i at elements 2(i-1), 2(i-1)+1; NaN: not seen
/// | frame_angles | in  | 2    | rad  | q_f: platform angles at which the centroids hold
/// | angles       | in  | 2    | rad  | q: current platform angles (encoder)
/// | target       | in  | 3    | m    | p_W: 3-D target estimate (the predicted point in prediction mode)
/// | target_valid | in  | 1    | 1    | 1 when `target` holds an estimate
/// | target_velocity | in | 3  | m/s  | v: the target's estimated velocity in W (read only with feed_forward)
/// | reference    | out | 2    | rad  | [pan, tilt] angle reference for the joint servo
/// | weights      | out | I    | 1    | w_i of eq. (15) used for that reference (renormalised; 0: camera dropped)
/// | reference_rate | out | 2  | rad/s | d reference / dt along v (feed_forward; else 0)
///
/// Measured mode (use_prediction = false): c_i are the measured centroids, q_base = q_f, and
/// J_i is evaluated at p_W (or, without an estimate, at the point of c_i's ray at
/// fallback_depth); the weights come from the depth of p_W in the head frame at q_f.
/// Prediction mode: c_i = projection of the predicted p_W into camera i at the current q,
/// q_base = q, the weights from p_W's depth at q; cameras the point does not project into are
/// skipped. In both modes the weights of cameras without a usable centroid are dropped and the
/// rest renormalised; if none is left, the visible camera with the lowest number (the widest
/// view) is used alone; if none is visible, the reference is held.
///
/// Discrete state [pan_ref, tilt_ref]: the last reference (initial_reference at start).
/// Direct feedthrough from every input to the reference.
class WeightedCentroidController final : public model::Block {
 public:
  static constexpr int kCentroids = 0;
  static constexpr int kFrameAngles = 1;
  static constexpr int kAngles = 2;
  static constexpr int kTarget = 3;
  static constexpr int kTargetValid = 4;
  static constexpr int kTargetVelocity = 5;
  static constexpr int kReference = 0;
  static constexpr int kWeights = 1;
  static constexpr int kReferenceRate = 2;

  /// @throws std::invalid_argument naming the bad field
  WeightedCentroidController(model::optics::CameraHead head, WeightedCentroidParams params);

  [[nodiscard]] const WeightedCentroidParams& params() const { return params_; }
  [[nodiscard]] const model::optics::CameraHead& head() const { return head_; }

  /// The reference the block outputs for inputs `u` and held reference `held` (exposed for
  /// tests and for a hardware loop). `weights`, if not empty (I elements), receives the w_i of
  /// eq. (15) that gave it: all zero when no camera was usable and the reference is held.
  [[nodiscard]] Eigen::Vector2d reference(const model::InputPorts& u, const Eigen::Vector2d& held,
                                          std::span<double> weights = {}) const;
  /// The reference rate [rad/s] for inputs `u` (zero without feed_forward, a valid target or a
  /// finite velocity): the central difference of the prediction-mode reference at the current
  /// angles along target_velocity (file comment).
  [[nodiscard]] Eigen::Vector2d reference_rate(const model::InputPorts& u) const;

  [[nodiscard]] std::optional<model::Period> period() const override;
  [[nodiscard]] model::BlockState initial_state() const override;
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;

 private:
  [[nodiscard]] Eigen::Vector2d image_target(int number) const;
  /// eq. (15)-(16) for centroids c (measured mode, `centroids` not null) or for the projections
  /// of p_W at q_base (`centroids` null); `held` when no camera is usable.
  [[nodiscard]] Eigen::Vector2d solve(const Eigen::VectorXd* centroids, bool have_target, const Eigen::Vector3d& p_W,
                                      const Eigen::Vector2d& q_base, const Eigen::Vector2d& held,
                                      std::span<double> weights) const;
  model::optics::CameraHead head_;
  WeightedCentroidParams params_;
};

}  // namespace saccade::controllers
