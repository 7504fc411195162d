// A pan-tilt unit's state at the exposure of the frame a cycle processes, for a loop whose
// frames arrive late: a frame handed to a cycle was stamped `age = now - stamp` before the unit
// was read (a camera delivers late, a camera set reuses a frame), so the unit's angles and rate
// at the read are not the ones the frame saw. Two blocks, used by the Oike et al. hardware run
// (systems/runs/oike2007_run.cpp, docs/oike-hardware-run.md) and by its simulation
// (systems/oike2007/oike_system.cpp, where the stamp is the exposure's middle), so both take
// eq. (14)'s v_cam over the same interval as eq. (15)'s v_Robj.
//
// ExposureAngles, first order in the measured rate:
//   angles = angle - rate * max(now - stamp, 0)
// ExposureRate, the unit's mean rate between the exposures of the last two distinct frames k-1, k:
//   v_cam = (angles_k - angles_{k-1}) / (stamp_k - stamp_{k-1})
// It is what Oike et al.'s eq. (14) needs on hardware: v_obj = v_Robj + v_cam adds the camera's
// rate to the image velocity v_Robj of eq. (15), measured between the same two frames (the
// paper's Delta t, "the time between continuous two frames"). With the rate at the read
// instead, an accelerating unit shows the PID a target velocity a * age that is not there.
#pragma once

#include <optional>

#include "model/block.hpp"

namespace saccade::estimation {

/// | port   | dir | size | unit  |                                     |
/// |--------|-----|------|-------|-------------------------------------|
/// | angle  | in  | 2    | rad   | unit angles at this cycle's read    |
/// | rate   | in  | 2    | rad/s | unit rates                          |
/// | now    | in  | 1    | s     | clock at the read                   |
/// | stamp  | in  | 1    | s     | the frame's stamp (same clock)      |
/// | angles | out | 2    | rad   | angles at the exposure              |
/// Stateless; a negative age (a stamp after the read) counts as 0.
class ExposureAngles final : public model::Block {
 public:
  ExposureAngles();
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
};

/// Sampled at the frame period. A frame whose stamp is not later than the previous one's by
/// more than 1 us (a reused frame) holds the previous value and leaves the state alone, so
/// the next distinct frame is measured against the last distinct one; before two frames
/// exist the output is the measured rate. State x_d = [primed, pan_prev, tilt_prev, stamp_prev, v_pan, v_tilt].
///
/// | port   | dir | size | unit  |                                     |
/// |--------|-----|------|-------|-------------------------------------|
/// | angles | in  | 2    | rad   | angles at this frame's exposure     |
/// | stamp  | in  | 1    | s     | this frame's stamp                  |
/// | rate   | in  | 2    | rad/s | the unit's measured rate (fallback) |
/// | v_cam  | out | 2    | rad/s | mean rate between the exposures     |
class ExposureRate final : public model::Block {
 public:
  /// @throws std::invalid_argument unless frame_period is finite and > 0.
  explicit ExposureRate(double frame_period);
  [[nodiscard]] std::optional<model::Period> period() const override { return model::Period{period_, 0.0}; }
  void update(double t, const model::BlockState& x, const model::InputPorts& u,
              Eigen::Ref<Eigen::VectorXd> xd_next) const override;
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;

 private:
  double period_;
};

}  // namespace saccade::estimation
