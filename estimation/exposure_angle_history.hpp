// A pan-tilt unit's angles at a past instant from a short history of its reads: the controller's
// side of a camera whose frames arrive a known time after their exposure (a frame grabber's
// latency, Oike et al.'s 30 Hz video cameras). A frame delivered at t_k was exposed at
// t_k - L; the angles it was seen from are interpolated between the reads the controller made
// at its earlier cycles, not extrapolated from the current read (ExposureAngles,
// exposure_state.hpp, does that for an age below one cycle).
//
// Sampled at the controller's cycle h (the frame period); each cycle stores the read (angle,
// rate) at its instant t_j. Output k is the angles at tau = t - ages[k]:
//   * tau at or after the current read (age <= 0): the current angle;
//   * t_{j+1} <= tau <= t_j between two reads (the current one included): the cubic Hermite
//     interpolant of the two reads' angles and rates,
//       q(tau) = h00 q_{j+1} + h10 d r_{j+1} + h01 q_j + h11 d r_j,   d = t_j - t_{j+1},
//       sigma = (tau - t_{j+1}) / d, h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s,
//       h01 = -2s^3 + 3s^2, h11 = s^3 - s^2
//     (exact for a unit turning at a constant rate or a constant acceleration);
//   * before the oldest stored read (the first cycles of a run): the oldest read's angle (the
//     unit stood still before it was first read, as the simulation's frame latency line holds
//     the first pose).
#pragma once

#include <optional>
#include <vector>

#include "model/block.hpp"

namespace saccade::estimation {

struct ExposureAngleHistoryParams {
  double period = 1.0 / 30.0;  ///< the controller's cycle h [s], > 0
  double offset = 0.0;         ///< its first instant [s], >= 0
  std::vector<double> ages;    ///< one output per age [s], each finite and in [0, 1]; at least one

  /// @throws std::invalid_argument naming the field.
  void validate() const;
  /// Reads stored: enough for the largest age, ceil(max age / h) + 1.
  [[nodiscard]] int capacity() const;
};

/// | port       | dir | size | unit  |                                        |
/// |------------|-----|------|-------|----------------------------------------|
/// | angle      | in  | 2    | rad   | the unit's (pan, tilt) read this cycle |
/// | rate       | in  | 2    | rad/s | the unit's rates read this cycle       |
/// | angles_<k> | out | 2    | rad   | the angles at t - ages[k]              |
/// Outputs feed through from both inputs. State x_d = [stored count, then per read, newest
/// first: t_j, pan, tilt, pan rate, tilt rate].
class ExposureAngleHistory final : public model::Block {
 public:
  /// @throws std::invalid_argument naming the field.
  explicit ExposureAngleHistory(const ExposureAngleHistoryParams& params);
  [[nodiscard]] std::optional<model::Period> period() const override {
    return model::Period{params_.period, params_.offset};
  }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;

  /// The angles at `tau` from the current read (t, angle, rate) and the stored history `xd`.
  [[nodiscard]] Eigen::Vector2d angles_at(double tau, double t, const Eigen::Vector2d& angle, const Eigen::Vector2d& rate,
                                          const Eigen::VectorXd& xd) const;

 private:
  static constexpr int kRead = 5;
  ExposureAngleHistoryParams params_;
};

}  // namespace saccade::estimation
