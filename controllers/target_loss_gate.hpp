// The lost-target rule: a tracker that has lost its target is a state, not a command. One
// discrete block between a system's gaze controller and its pan-tilt command, used by the
// simulation and by `saccade run` alike (Oike: per unit after mux_<side>; Zhao: after the
// weighted-centroid controller). docs/safety.md, "A lost target".
//
// Detection at each sample k (period T), from whichever inputs the block was built with:
//   bad_k = any(status != 0) or any(reliability < min_reliability) or any(valid <= 0.5)
//   LOST is entered after lost_cycles consecutive bad samples and left (tracking resumes)
//   after found_cycles consecutive good ones.
// With enabled = false no sample is bad (the rule is off: the papers' loops exactly).
// While tracking the command passes unchanged (the papers' control laws as written). While
// LOST, per axis with limits v_max, a_max, [p_min, p_max] (the run: the safety supervisor's;
// the simulation: the plant's), the rate r_k is
//   desired  r*_k = 0                                               policy hold
//            r*_k = sgn(e) min(v_max, braking_velocity(|e|, a_max, T)),  e = g_k - p_k
//                     g_k = clamp(home, p_min, p_max)                 policy return_home
//                     g_k = clamp(a + A sin(2 pi (t_k - t_lost) / P), p_min, p_max)
//                                                                     policy search
//   ramped   r_k = clamp(r*_k, r_{k-1} - a_max T, r_{k-1} + a_max T)
// (braking_velocity: controllers/braking.hpp, the supervisor's law; a = the angle where the
// target was lost, A = search amplitude, P = search period), and the output is
//   velocity commands:  u_k = r_k                 (p_k = the measured angle)
//   position commands:  u_k = u_{k-1} + r_k T     (p_k = u_{k-1}, the reference itself)
// r_{k-1} is the previous output rate (velocity: u_{k-1}; position: (u_{k-1} - u_{k-2}) / dt,
// clamped to +-v_max), so the command comes to rest from where it was at a_max, never faster,
// and a target position is approached without overshoot. T in the ramp, the position step and
// the rate is the time since the previous sample, dt = T round((t_k - t_{k-1}) / T): one period
// in simulation, several after a fixed-rate loop skipped periods (an overrun), so neither the
// rate nor the reference's advance assumes a sample that never ran.
//
// | port        | dir | size | unit          |                                            |
// |-------------|-----|------|---------------|--------------------------------------------|
// | command     | in  | 2    | rad/s or rad  | the controller's (pan, tilt) command        |
// | angles      | in  | 2    | rad           | measured (pan, tilt)                        |
// | status      | in  | n_s  | 1             | tracker status per camera (0 ok); if n_s > 0|
// | reliability | in  | n_r  | 1             | tracker reliability per camera; if n_r > 0  |
// | valid       | in  | n_v  | 1             | measurement valid (1) per source; if n_v > 0|
// | command     | out | 2    | rad/s or rad  | the command to the unit                     |
// | state       | out | 1    | 1             | 0 tracking, 1 LOST                          |
// Sampled at T (offset as the controller's); the output at t_k uses the inputs at t_k.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "model/block.hpp"
#include "model/config/yaml_config.hpp"

namespace saccade::controllers {

/// What the units do while the target is lost.
enum class ReacquirePolicy { kHold, kReturnHome, kSearch };
std::string_view to_string(ReacquirePolicy p);
/// "hold" | "return_home" | "search". @throws std::invalid_argument otherwise.
ReacquirePolicy reacquire_policy_from_string(std::string_view text);

/// Motion limits of one axis for the lost-target rule (SI).
struct LossAxisLimits {
  double position_min = -3.14159, position_max = 3.14159;  ///< rad
  double velocity_max = 1.0;                               ///< rad/s, > 0
  double acceleration_max = 5.0;                           ///< rad/s^2, > 0
};

struct TargetLossParams {
  enum class Command { kVelocity, kPosition };
  Command command = Command::kVelocity;
  int status_size = 0, reliability_size = 0, valid_size = 0;  ///< 0: no such input
  bool enabled = true;          ///< false: never LOST, the command always passes (the papers' loops)
  int lost_cycles = 3;          ///< N consecutive bad samples -> LOST, >= 1
  int found_cycles = 3;         ///< M consecutive good samples -> tracking, >= 1
  double min_reliability = 0.0; ///< reliability below this is bad (0: status only)
  ReacquirePolicy policy = ReacquirePolicy::kHold;
  std::array<double, 2> home{0.0, 0.0};              ///< rad, return_home
  std::array<double, 2> search_amplitude{0.3, 0.0};  ///< rad, search: A per axis
  double search_period = 4.0;                        ///< s, search: P
  std::array<LossAxisLimits, 2> limits{};            ///< pan, tilt
  double period = 0.0;                               ///< T, s
  double offset = 0.0;                               ///< first sample instant, s

  /// @throws std::invalid_argument naming the field.
  void validate() const;
  /// Reads the policy keys of `lost_target:` {enabled, lost_cycles, found_cycles, min_reliability,
  /// policy, home_rad: [p, t], search: {amplitude_rad: [p, t], period_s}, limits: {pan: {min_rad,
  /// max_rad, max_velocity_rad_s, max_acceleration_rad_s2}, tilt: {...}}} (all optional) over
  /// `defaults` (sizes, command kind and period are the caller's; a hardware run replaces the
  /// limits with its safety supervisor's). @throws model::config::ConfigError.
  static TargetLossParams from_yaml(const model::config::ConfigNode& node, TargetLossParams defaults);
};

class TargetLossGate final : public model::Block {
 public:
  /// @throws std::invalid_argument (TargetLossParams::validate).
  explicit TargetLossGate(TargetLossParams params);

  [[nodiscard]] std::optional<model::Period> period() const override {
    return model::Period{p_.period, p_.offset};
  }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
  /// step() once for the outputs and the next state.
  void output_and_update(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y,
                         Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  [[nodiscard]] const TargetLossParams& params() const { return p_; }

  /// Discrete-state layout (for tests and logs).
  enum State : int {
    kLost = 0, kBadRun, kGoodRun, kOutPan, kOutTilt, kRatePan, kRateTilt, kLostTime, kAnchorPan, kAnchorTilt,
    kHistory, kLastTime, kStateSize
  };

 private:
  /// One sample: the next state from x and the inputs at t (output() reads the command and
  /// LOST flag from it, update() stores it), so both compute the same step.
  void step(double t, const Eigen::VectorXd& x, const model::InputPorts& u, Eigen::Ref<Eigen::VectorXd> next) const;
  [[nodiscard]] bool bad(const model::InputPorts& u) const;

  TargetLossParams p_;
  int in_command_ = 0, in_angles_ = 1, in_status_ = -1, in_reliability_ = -1, in_valid_ = -1;
};

}  // namespace saccade::controllers
