// Signal sources for experiments: a constant, a sampled step and a sampled clock.
//
// The step is a *sampled* block on purpose: its output changes only at its sample instants,
// so the Simulator sees the jump at a known instant and re-initialises CVODE there instead of
// integrating across a discontinuity.
#pragma once

#include <Eigen/Core>

#include <string>

#include "model/block.hpp"

namespace saccade::model {

/// y = value.
///
/// | port   | dir | size | unit |
/// |--------|-----|------|------|
/// | y      | out | n    | unit |
class ConstantSource final : public Block {
 public:
  ConstantSource(Eigen::VectorXd value, std::string unit);
  void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const override;

 private:
  Eigen::VectorXd value_;
};

/// y(t_k) = initial for t_k < step_time, final otherwise; sampled every `period`.
///
/// | port   | dir | size | unit |
/// |--------|-----|------|------|
/// | y      | out | n    | unit |
class StepSource final : public Block {
 public:
  /// @throws std::invalid_argument if sizes differ or period <= 0.
  StepSource(Eigen::VectorXd initial, Eigen::VectorXd final_value, double step_time, Period period, std::string unit);
  [[nodiscard]] std::optional<Period> period() const override { return period_; }
  void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const override;

 private:
  Eigen::VectorXd initial_, final_;
  double step_time_;
  Period period_;
};

/// y(t_k) = t_k + offset, sampled every `period`: the time of an instant as a signal (a frame's
/// stamp in a simulated boundary, where the stamp is the simulated clock).
///
/// | port   | dir | size | unit |
/// |--------|-----|------|------|
/// | y      | out | 1    | s    |
class ClockSource final : public Block {
 public:
  /// @throws std::invalid_argument unless offset is finite and period > 0.
  ClockSource(double offset, Period period);
  [[nodiscard]] std::optional<Period> period() const override { return period_; }
  void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const override;

 private:
  double offset_;
  Period period_;
};

}  // namespace saccade::model
