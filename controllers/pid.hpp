// Discrete PID controller at period T: position and velocity (incremental) forms, a first-order
// derivative filter, output limits and an explicit anti-windup mode. The algorithm is one pure
// function of explicit state (pid_step); PidBlock wraps it as a sampled block.
//
// Difference equations at sample k (t_k = offset + k T), inputs r_k (reference), y_k
// (measurement) and an optional additive term w_k (e.g. velocity feedback of a servo):
//
//   e_k   = r_k - y_k
//   x_k   = e_k  (derivative on error)  or  -y_k  (derivative on measurement: no setpoint kick)
//           on the first step (state not primed) x_{k-1} := x_k, so D starts without a kick
//   P_k   = K_p e_k
//   D_k   = (T_f D_{k-1} + K_d (x_k - x_{k-1})) / (T_f + T)
//           backward Euler of T_f dD/dt + D = K_d dx/dt (T_f = 0: plain backward difference;
//           with Astrom's N, T_f = K_d / (K_p N))
//   dI_k  = K_i T e_k                      backward Euler of dI/dt = K_i e
//   c_free= P_k + I_{k-1} + dI_k + D_k     (position form)
//         = c_{k-1} + K_p (e_k - e_{k-1}) + dI_k + (D_k - D_{k-1})   (velocity form)
//   v_free= c_free + w_k
//
// Anti-windup corrects dI_k before it is committed:
//   none              dI_k unchanged
//   clamping          conditional integration: while the integrator would push further into a
//                     limit it only fills the remaining headroom:
//                     dI_k := max(0, u_max - (v_free - dI_k))   if v_free > u_max and dI_k > 0
//                     dI_k := min(0, u_min - (v_free - dI_k))   if v_free < u_min and dI_k < 0
//                     (so v_k reaches the limit exactly and I never grows beyond it; freezing
//                     dI_k to 0 instead would leave u stuck below the limit under a constant
//                     error)
//   back_calculation  backward Euler of dI/dt = K_i e + (sat(v) - v) / T_t, solved exactly for
//                     the implicit v_k: with a = T / T_t,
//                     dI_k := dI_k - a/(1+a) (v_free - u_max)   if v_free > u_max
//                     dI_k := dI_k - a/(1+a) (v_free - u_min)   if v_free < u_min
//                     so that v_k - u_max = (v_free - u_max) / (1 + a)
//
//   I_k = I_{k-1} + dI_k,   c_k = c_free - (dI_free - dI_k),   v_k = c_k + w_k
//   u_k = clamp(v_k, u_min, u_max)                            (the output command)
//
// The velocity form stores c_{k-1} (the unsaturated controller sum, w excluded) instead of
// I_{k-1}; with c_{k-1} = P_{k-1} + I_{k-1} + D_{k-1} both forms produce identical u_k in every
// mode (docs/motor-model.md says why the velocity form keeps c and not the saturated u). Its
// use is bumpless start and gain changes: seed `accumulator` with the current command.
//
// Sampled-block semantics (model/block.hpp): at t_k the output u_k is computed from x_d[k] and
// (r_k, y_k) and held until t_{k+1}; update() at t_k writes x_d[k+1] from the same step.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <string>

#include "model/block.hpp"
#include "model/config/yaml_config.hpp"

namespace saccade::controllers {

enum class AntiWindup { kNone, kClamping, kBackCalculation };
enum class PidForm { kPosition, kVelocity };
enum class DerivativeInput { kError, kMeasurement };

/// "none" | "clamping" | "back_calculation". @throws std::invalid_argument for other text.
AntiWindup anti_windup_from_string(const std::string& text);
/// "position" | "velocity". @throws std::invalid_argument for other text.
PidForm pid_form_from_string(const std::string& text);
/// "error" | "measurement". @throws std::invalid_argument for other text.
DerivativeInput derivative_input_from_string(const std::string& text);

/// PID parameters. Gains act on the error in `input_unit` and produce `output_unit`.
struct PidParams {
  double period = 0.002;                 ///< T, s (> 0)
  double kp = 1.0;                       ///< K_p, output/input
  double ki = 0.0;                       ///< K_i, output/(input s)
  double kd = 0.0;                       ///< K_d, output s/input
  double derivative_filter_time = 0.0;   ///< T_f, s (>= 0)
  double output_min = -std::numeric_limits<double>::infinity();  ///< u_min
  double output_max = std::numeric_limits<double>::infinity();   ///< u_max (> u_min)
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_time = 0.0;            ///< T_t, s (> 0 for back_calculation)
  PidForm form = PidForm::kPosition;
  DerivativeInput derivative_input = DerivativeInput::kError;
  std::string input_unit = "1";          ///< unit of reference and measurement ports
  std::string output_unit = "1";         ///< unit of the command port

  /// @throws std::invalid_argument naming the bad field ("PidParams.tracking_time ...").
  void validate() const;
  /// Reads period, kp, ki, kd, derivative_filter_time, output_min, output_max, anti_windup,
  /// tracking_time, form, derivative_input, input_unit, output_unit (all optional, defaults
  /// from `defaults`). @throws config::ConfigError naming file and key.
  static PidParams from_yaml(const model::config::ConfigNode& node, const PidParams& defaults);
  /// from_yaml(node, PidParams{}).
  static PidParams from_yaml(const model::config::ConfigNode& node);
};

/// Discrete state of one PID. Stored in a block's x_d as [integral, accumulator, derivative,
/// previous_error, previous_derivative_input, primed].
struct PidState {
  double integral = 0.0;                   ///< I_{k-1} (position form)
  double accumulator = 0.0;                ///< c_{k-1} (velocity form)
  double derivative = 0.0;                 ///< D_{k-1}
  double previous_error = 0.0;             ///< e_{k-1} (velocity form)
  double previous_derivative_input = 0.0;  ///< x_{k-1}
  bool primed = false;                     ///< false until the first step

  static constexpr int kSize = 6;
  void write(Eigen::Ref<Eigen::VectorXd> xd) const;
  static PidState read(const Eigen::Ref<const Eigen::VectorXd>& xd);
};

/// One step's result.
struct PidStep {
  double output = 0.0;       ///< u_k (limited)
  double unsaturated = 0.0;  ///< v_k
  PidState next;             ///< x_d[k+1]
};

/// One step of the difference equations in the file comment. `params` must be valid.
[[nodiscard]] PidStep pid_step(const PidParams& params, const PidState& state, double reference,
                               double measurement, double additive = 0.0);

/// The PID as a sampled block, period T, offset `offset`.
///
/// | port        | dir | size | unit                |
/// |-------------|-----|------|---------------------|
/// | reference   | in  | 1    | params.input_unit   | r
/// | measurement | in  | 1    | params.input_unit   | y
/// | command     | out | 1    | params.output_unit  | u (held between samples)
///
/// Discrete state: PidState (6). The command depends on both inputs at t_k (direct feedthrough).
class PidBlock final : public model::Block {
 public:
  static constexpr int kReference = 0;
  static constexpr int kMeasurement = 1;
  static constexpr int kCommand = 0;

  /// @throws std::invalid_argument naming the bad field (or "offset").
  explicit PidBlock(PidParams params, double offset = 0.0);
  [[nodiscard]] const PidParams& params() const { return params_; }

  [[nodiscard]] std::optional<model::Period> period() const override;
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  /// One PID step for the output and the next state.
  void output_and_update(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y,
                         Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  [[nodiscard]] bool direct_feedthrough(int input_port, int output_port) const override;

 private:
  PidParams params_;
  double offset_;
};

}  // namespace saccade::controllers
