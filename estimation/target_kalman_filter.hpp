// Kalman filter on the tracked object's 3-D position and velocity from the triangulated
// positions (Zhao et al. eq. (14)), with a predict step that compensates the processing
// latency: the controller (controllers/weighted_centroid.hpp) can aim at where the object is
// now instead of where it was when the frame was exposed. docs/zhao2011.md explains the choices.
//
// Model, per world axis (x, y, z independent; state s = [p, v], sample period T):
//
//   s_k = F s_{k-1} + G a_k,   F = [1 T; 0 1],   G = [T^2/2; T],   a_k ~ N(0, sigma_a^2)
//   z_k = H s_k + n_k,         H = [1 0],        n_k ~ N(0, sigma_r^2)
//   (the discrete white-noise-acceleration model: Q = sigma_a^2 G G^T
//                                                  = sigma_a^2 [T^4/4 T^3/2; T^3/2 T^2])
//
//   predict  s^- = F s,  P^- = F P F^T + Q
//   update   K = P^- H^T / (H P^- H^T + sigma_r^2),  s = s^- + K (z - H s^-),  P = (I - K H) P^-
//   output   p_pred = p + lead v       (the estimate `lead` seconds after the measurement time)
//
// The steady-state gain K = [alpha, beta / T] has Kalata's closed form in the tracking index
// lambda = sigma_a T^2 / sigma_r (tested). Initialisation at the first measurement:
// p = z, v = 0, P = diag(sigma_r^2, sigma_v0^2). Without a measurement the filter only
// predicts (coasts); after `max_coast` samples without one it is reset and waits for the next.
//
// Motion model `kConstantAcceleration` (not in the paper; docs/zhao2011.md, section 9): state
// s = [p, v, a] per axis, the discrete Wiener-process-acceleration model (Bar-Shalom, Li and
// Kirubarajan 2001, sec. 6.3.3) with the acceleration increment per sample ~ N(0, (sigma_j T)^2),
// sigma_j [m/s^3] the jerk:
//
//   F = [1 T T^2/2; 0 1 T; 0 0 1],   G = [T^2/2; T; 1],   Q = (sigma_j T)^2 G G^T,  H = [1 0 0]
//   output   p_pred = p + lead v + lead^2 a / 2,   velocity v + lead a (both at the predicted instant)
//
// A constant-velocity filter lags a constant acceleration a by a bias that grows as a / (its
// bandwidth)^2 (the alpha-beta filter's steady-state error (1 - alpha) a T^2 / beta); the
// constant-acceleration filter follows it without bias, which matters where the target turns
// round (the 79 m/s^2 at the near end of Fig. 10's motion). Initialised with
// P = diag(sigma_r^2, sigma_v0^2, sigma_a0^2), a = 0.
//
// Innovation gate (gate_sigma > 0): a measurement whose normalised innovation
// sum_axes (z - p^-)^2 / (P^-_00 + sigma_r^2) exceeds gate_sigma^2 is rejected (the filter coasts
// on it): a triangulation corrupted by a wrong stereo pair must not drag the prediction.
//
// Mode kHold replaces the filter by "the last valid measurement, held" (no prediction, no
// velocity): what the controller sees with the predictor switched off.
#pragma once

#include <Eigen/Core>

#include <array>

#include "model/block.hpp"

namespace saccade::estimation {

/// One axis of the constant-velocity filter.
struct AxisFilter {
  double p = 0.0, v = 0.0;              ///< [m], [m/s]
  double P00 = 0.0, P01 = 0.0, P11 = 0.0;  ///< covariance [m^2], [m^2/s], [m^2/s^2]
};

/// Parameters of one axis.
struct AxisNoise {
  double sigma_a = 50.0;  ///< process noise: acceleration std per sample [m/s^2]
  double sigma_r = 1e-3;  ///< measurement noise std [m]
};

/// Predict step of one axis over `period` T [s].
[[nodiscard]] AxisFilter predict(const AxisFilter& f, const AxisNoise& noise, double period);
/// Update step of one axis with measurement z [m]; `gain` receives K = [K_p, K_v] if not null.
[[nodiscard]] AxisFilter correct(const AxisFilter& f, const AxisNoise& noise, double z,
                                 Eigen::Vector2d* gain = nullptr);

/// One axis of the constant-acceleration filter: s = [p, v, a] [m, m/s, m/s^2], covariance P.
struct AxisFilterCA {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
};

/// Predict step of the constant-acceleration model over T [s] with jerk std sigma_j [m/s^3].
[[nodiscard]] AxisFilterCA predict(const AxisFilterCA& f, double sigma_j, double period);
/// Update step with measurement z [m] of noise std sigma_r [m]; `gain` receives K (3) if not null.
[[nodiscard]] AxisFilterCA correct(const AxisFilterCA& f, double sigma_r, double z, Eigen::Vector3d* gain = nullptr);

/// The motion model of the Kalman filter.
enum class MotionModel {
  kConstantVelocity,      ///< [p, v], white-noise acceleration sigma_a (the default)
  kConstantAcceleration,  ///< [p, v, a], white-noise jerk sigma_j (not in the paper; file comment)
};

/// What the target filter block does.
enum class TargetFilterMode {
  kHold,    ///< output the last valid measurement (predictor off)
  kKalman,  ///< constant-velocity Kalman filter with the latency-compensating prediction
};

/// Parameters of the target filter block.
struct TargetFilterParams {
  TargetFilterMode mode = TargetFilterMode::kKalman;
  double period = 0.002;          ///< T [s]
  double offset = 0.0;            ///< first instant [s]
  std::array<AxisNoise, 3> noise{};  ///< per world axis x, y, z
  MotionModel motion_model = MotionModel::kConstantVelocity;
  std::array<double, 3> sigma_j{1000.0, 1000.0, 1000.0};  ///< jerk std per axis [m/s^3] (kConstantAcceleration)
  double initial_acceleration_sigma = 50.0;  ///< sigma_a0 [m/s^2] (kConstantAcceleration)
  double initial_velocity_sigma = 2.0;  ///< sigma_v0 [m/s]
  double lead = 0.0025;           ///< prediction horizon after the measurement time [s]
  int max_coast = 25;             ///< samples without a measurement before the filter resets
  double gate_sigma = 0.0;        ///< innovation gate [sigma]; 0 accepts every measurement

  /// @throws std::invalid_argument naming the field ("TargetFilterParams.lead ...")
  void validate() const;
};

/// The filter as a sampled block.
///
/// | port       | dir | size | unit | |
/// |------------|-----|------|------|-|
/// | position   | in  | 3    | m    | triangulated position in W (at the frame's time)
/// | valid      | in  | 1    | 1    | 1 when `position` is a new measurement
/// | prediction | out | 3    | m    | p + lead v (+ lead^2 a / 2) (kHold: the held measurement)
/// | velocity   | out | 3    | m/s  | v (+ lead a) (kHold: 0)
/// | estimate   | out | 3    | m    | p at the measurement time (kHold: the held measurement)
/// | valid      | out | 1    | 1    | 1 while the filter holds an estimate
///
/// Discrete state: 9 per axis [p, v, a, P00, P01, P02, P11, P12, P22] (the constant-velocity
/// model keeps a and the third row and column at 0), then [initialised, samples_since_measurement].
/// Direct feedthrough (the output at t_k includes the measurement of t_k).
class TargetFilterBlock final : public model::Block {
 public:
  static constexpr int kPosition = 0;
  static constexpr int kValidIn = 1;
  static constexpr int kPrediction = 0;
  static constexpr int kVelocity = 1;
  static constexpr int kEstimate = 2;
  static constexpr int kValidOut = 3;
  static constexpr int kStateSize = 29;

  /// @throws std::invalid_argument naming the bad field
  explicit TargetFilterBlock(TargetFilterParams params);
  [[nodiscard]] const TargetFilterParams& params() const { return params_; }

  [[nodiscard]] std::optional<model::Period> period() const override { return model::Period{params_.period, params_.offset}; }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  /// One filter step (prediction and correction) for the output and the next state.
  void output_and_update(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y,
                         Eigen::Ref<Eigen::VectorXd> xd_next) const override;

 private:
  void step(const Eigen::VectorXd& xd, const model::InputPorts& u, Eigen::Ref<Eigen::VectorXd> next) const;
  /// The outputs (estimate, velocity, prediction, valid) from the step's next state.
  void write_outputs(const Eigen::Ref<const Eigen::VectorXd>& next, model::OutputPorts& y) const;
  TargetFilterParams params_;
};

}  // namespace saccade::estimation
