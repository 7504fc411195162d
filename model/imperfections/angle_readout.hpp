// The angles a controller reads from a pan-tilt unit (world.imperfections.pan_tilt_readout): the
// true angles, `delay` old and quantised to the unit's position resolution. A block of the
// simulation boundary, between the plant's true angles and the controller's angle inputs.
#pragma once

#include <Eigen/Core>

#include <optional>

#include "model/block.hpp"

namespace saccade::model::imperfections {

struct AngleReadoutParams {
  double resolution = 0.0;  ///< q, position resolution [rad], >= 0 (0: no quantisation)
  double delay = 0.0;       ///< D = N h, readout delay [s], >= 0, a whole number of `step`
  double step = 1.0 / 300.0;  ///< h, the delay line's step [s], > 0
  double offset = 0.0;      ///< first instant [s], >= 0
  Eigen::Vector2d initial_angles = Eigen::Vector2d::Zero();  ///< the angles before t = 0 [rad]
};

/// y = Q(a(t - N h)),  Q(x) = q round(x / q) per component (x itself for q = 0).
/// Sampled every h with state b = [b_0 .. b_{N-1}] (b_0 the newest, all initial_angles at t = 0):
///   update: b_0' = a(t_k), b_i' = b_{i-1};   output: Q(b_{N-1}) (N = 0: Q(a(t_k)), feedthrough).
/// Exact at the grid's instants (offset + k h); a 30 Hz reader with h = 1/300 s reads on it.
///
/// | port   | dir | size | unit |                         |
/// |--------|-----|------|------|-------------------------|
/// | angles | in  | 2    | rad  | the unit's true angles  |
/// | angles | out | 2    | rad  | what the controller reads |
class AngleReadout final : public Block {
 public:
  /// @throws std::invalid_argument naming the field (resolution < 0, step <= 0, offset < 0,
  ///         a delay that is negative or not a whole number of steps, non-finite initial angles).
  explicit AngleReadout(const AngleReadoutParams& params);
  [[nodiscard]] std::optional<Period> period() const override { return Period{params_.step, params_.offset}; }
  [[nodiscard]] BlockState initial_state() const override;
  void update(double t, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const override;
  [[nodiscard]] bool direct_feedthrough(int, int) const override { return slots_ == 0; }
  [[nodiscard]] int slots() const { return slots_; }
  /// Q(x) of one angle.
  [[nodiscard]] double quantise(double angle) const;

 private:
  AngleReadoutParams params_;
  int slots_;
};

}  // namespace saccade::model::imperfections
