// A command link whose latency varies from command to command (world.imperfections.command_link):
// a pan-tilt unit's serial link and controller cycle do not take the same time for every command.
// It stands in for the unit's fixed delay line (model/plants/ptu_velocity_unit.hpp,
// PtuCommandDelay) on the simulation boundary, with the same ports.
#pragma once

#include <cstdint>
#include <optional>

#include "model/block.hpp"

namespace saccade::model::imperfections {

struct JitteredCommandDelayParams {
  double latency = 0.0;          ///< L = N h, the nominal latency [s], a whole number of `step`
  double jitter = 0.0;           ///< J, the largest extra latency [s] (M = floor(J / h) slots)
  double step = 1.0 / 300.0;     ///< h [s], > 0
  double offset = 0.0;           ///< first instant of the line [s], >= 0
  double command_period = 1.0 / 30.0;  ///< T, the commands' period [s]: one draw per command
  double command_offset = 0.0;   ///< first command instant [s]
  std::uint64_t seed = 1;
};

/// The command issued at t_c (c = its index, t_c = command_offset + c T, on the line's grid)
/// takes N + j_c slots, j_c uniform on {0, ..., M} (splitmix64 of seed and c: deterministic),
/// first in, first out: a command is delivered once it and every older command have arrived,
/// and the output is the newest delivered command (0 before the first). The input is sampled
/// every h and must hold each command until the next (a 30 Hz controller's output does). Sampled every h, state b_0 .. b_{N+M-1} (the
/// last N + M inputs, b_0 the newest). With M = 0 it is PtuCommandDelay exactly.
///
/// | port | dir | size | unit  |
/// |------|-----|------|-------|
/// | u    | in  | 2    | rad/s |
/// | y    | out | 2    | rad/s |
class JitteredCommandDelay final : public Block {
 public:
  /// @throws std::invalid_argument naming the field.
  explicit JitteredCommandDelay(const JitteredCommandDelayParams& params);
  [[nodiscard]] std::optional<Period> period() const override { return Period{params_.step, params_.offset}; }
  void update(double t, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const override;
  [[nodiscard]] bool direct_feedthrough(int, int) const override { return base_slots_ == 0; }
  /// N + j_c: the slots command c takes.
  [[nodiscard]] int command_slots(long long c) const;
  [[nodiscard]] int max_extra_slots() const { return extra_slots_; }

 private:
  JitteredCommandDelayParams params_;
  int base_slots_, extra_slots_;
};

}  // namespace saccade::model::imperfections
