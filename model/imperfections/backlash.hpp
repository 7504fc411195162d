// Backlash (play) between a drive's motor and the load it turns (world.imperfections.drive.
// backlash): a gear train with a gap of total width b. While the motor is inside the gap the load
// stands still; once the motor reaches one flank it drags the load along, b/2 behind its own
// angle. A block of the simulation boundary between the plant's (motor-side) angles and what
// turns with the load (the cameras; for an output-side encoder, the encoder).
//
// How the hybrid model meets the ODE solver. The play is the classical play (hysteresis)
// operator on the position (Krasnosel'skii-Pokrovskii; Tao and Kokotovic's backlash model),
//   y(t) = P[x](t):  y = x - b/2 while x rises against the lower flank (engaged forward),
//                    y = x + b/2 while x falls against the upper flank (engaged backward),
//                    y constant while x - b/2 < y < x + b/2 (disengaged: in the gap),
// with the load taken as friction-held, i.e. it never coasts through the gap, and the load's
// inertia left reflected on the motor in both modes (the plant integrates the rigid drive). So
// the play adds no term to the ODE's right-hand side: CVODE integrates the plant as before, with
// no discontinuity and no root finding, and the engaged/disengaged mode is the discrete state y.
// The block is sampled every h (model/block.hpp's sample-and-hold): at t_k = offset + k h
//   y_k = clamp(y_{k-1}, x(t_k) - b/2, x(t_k) + b/2)
// (direct feedthrough), which is the play of the continuous input at every sample instant
// whenever x is monotone between consecutive instants (the play's semigroup property). At a
// reversal inside a step it misses the input's excursion past its extremum within that step, at
// most |x''| h^2 / 8 (h = 1/1200 s, 40 rad/s^2: 3.5e-6 rad). Its consumers (render blocks, a
// servo) sample on its grid: the frame period is a whole number of h.
// What it leaves out: the motor's faster acceleration while unloaded in the gap, the impact at
// engagement and the compliance of the teeth (a stiff-contact model would add them at the cost
// of a stiff ODE and a second inertia state per axis; docs/imperfections.md, "Backlash").
#pragma once

#include <Eigen/Core>

#include <optional>

#include "model/block.hpp"

namespace saccade::model::imperfections {

/// The play operator's one step, per axis: the load angle for the last load angle `held`, the
/// motor angle `motor` and the play's total width `width` (clamp(held, motor - b/2, motor + b/2)).
/// The one definition of the play: the simulation's Backlash block and the device simulators of
/// `saccade run` (hw/devsim) both step it.
[[nodiscard]] double play_load_angle(double held, double motor, double width);
/// The load's rate under the play: the motor's while a flank pushes the load, else 0.
[[nodiscard]] double play_load_rate(double held, double motor, double motor_rate, double width);

struct BacklashParams {
  double width = 0.0;         ///< b, the play's total width: the lost motion of a reversal [rad], >= 0
  double step = 1.0 / 1200.0; ///< h, the update step [s], > 0
  double offset = 0.0;        ///< first update instant [s], >= 0
  Eigen::Vector2d initial_load_angles = Eigen::Vector2d::Zero();  ///< y at t = 0 [rad] (the motor centred in the gap)
};

/// The play operator per axis (file comment) on two axes.
///
/// | port   | dir | size | unit  |                                               |
/// |--------|-----|------|-------|-----------------------------------------------|
/// | angles | in  | 2    | rad   | x, the motor-side angles                      |
/// | rates  | in  | 2    | rad/s | x', the motor-side rates                      |
/// | angles | out | 2    | rad   | y, the load angles                            |
/// | rates  | out | 2    | rad/s | y' = x' while engaged and pushing, else 0     |
class Backlash final : public Block {
 public:
  /// @throws std::invalid_argument naming the field.
  explicit Backlash(const BacklashParams& params);
  [[nodiscard]] std::optional<Period> period() const override { return Period{params_.step, params_.offset}; }
  [[nodiscard]] BlockState initial_state() const override;
  void update(double t, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const override;
  [[nodiscard]] bool direct_feedthrough(int, int) const override { return true; }

  /// One axis: the load angle for the last load angle `held` and the motor angle `motor`.
  [[nodiscard]] double load_angle(double held, double motor) const;
  /// One axis: the load's rate (the motor's while a flank pushes the load, else 0).
  [[nodiscard]] double load_rate(double held, double motor, double motor_rate) const;

 private:
  BacklashParams params_;
};

}  // namespace saccade::model::imperfections
