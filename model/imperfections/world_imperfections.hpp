// The `world.imperfections:` section: the error sources of a real rig that the simulation boundary
// adds to a perfect world (DESIGN.md section 8, issue 13). The same keys for every system, every
// one off by default; with all off a system's diagram is exactly the perfect-world one. The
// controller keeps the model it would have on hardware (nominal or identified); the world renders
// and moves with the truth these sections describe. Values, realistic defaults and their sources:
// docs/imperfections.md.
//
//   world:
//     imperfections:
//       seed: 1                      # every draw below is a pure function of this seed
//       calibration:                 # truth = the controller's camera model + an error drawn once
//         focal_length: 0.003        # relative sd of fx, fy (one draw scales both) [1]
//         principal_point: 1.5       # sd of cx, cy each [px]
//         distortion: 0.01           # sd of k1 and k2 each (radial distortion, OpenCV's model) [1]
//         rotation: 1.0e-3           # sd of each component of the camera's rotation error [rad]
//         centre: 1.0e-3             # sd of each component of the optical centre's offset [m]
//         scale: 1.0                 # multiplies every sd above (a sweep's 0..3x); default 1
//         model: nominal             # the controller's camera model: nominal (the config's) or
//                                    # chessboards (what calibrating rendered chessboard views of
//                                    # the true head finds; Zhao et al. only), or report (the
//                                    # calibration of `report`, the truth drawn from its covariance)
//         report: calibration_report.json  # with model: report only: an `identify cameras` report
//       pan_tilt_readout:            # the angles the controller reads from the pan-tilt unit
//         resolution: 8.98e-4        # position resolution (quantisation step) [rad]
//         delay: 0.0                 # readout delay [s], a whole number of the delay step
//       command_link:                # the command path to the pan-tilt unit
//         jitter: 0.0                # extra latency per command, uniform in [0, jitter] [s]
//       partner_link:                # Oike et al. Sec. 2: the two computers' link
//         delay: 0.0                 # age of the partner camera's observation [s]
//       drive:                       # between the drive's command and the load (model/imperfections/backlash.hpp)
//         backlash: 0.0              # play between motor and load, the lost motion of a reversal [rad]
//         dead_band: 0.0             # half-width of the dead band on the drive's command, in the
//                                    # command's unit (rad/s for Oike's PTU, V for Zhao's drive)
//       camera_timing:               # model/imperfections/exposure_jitter.hpp, frame_latency_line.hpp
//         exposure_jitter: 0.0       # each exposure starts at its nominal instant + U[-j, j] [s]
//         frame_latency: 0.0         # the image reaches the tracker this long after its exposure
//                                    # ends [s], a whole number of frame periods
//       illumination, auto_exposure, white_balance, optics:   # lighting_and_optics.hpp
#pragma once

#include <cstdint>
#include <string>

#include "model/config/yaml_config.hpp"
#include "model/imperfections/lighting_and_optics.hpp"

namespace saccade::model::imperfections {

/// Calibration error: standard deviations of the true camera about the model the controller
/// holds (per camera, independent draws). All zero: the world is the model.
struct CalibrationErrorSpec {
  double focal_length = 0.0;     ///< relative sd of the focal length (fx and fy scale together) [1]
  double principal_point = 0.0;  ///< sd of cx and cy, each [px]
  double distortion = 0.0;       ///< sd of the radial coefficients k1 and k2, each [1]
  double rotation = 0.0;         ///< sd of each rotation-vector component of the camera's mount [rad]
  double centre = 0.0;           ///< sd of each component of the optical centre's position [m]
  double scale = 1.0;            ///< multiplies every sd (>= 0)
  /// The controller's camera model: the config's (kNominal), or the calibration that
  /// chessboard views rendered through the true cameras give (kChessboards, the lab's way), or
  /// the calibration of an `identify cameras` report, the truth drawn from the report's
  /// parameter covariance times scale^2 instead of from the sds above (kReport).
  enum class Model { kNominal, kChessboards, kReport };
  Model model = Model::kNominal;
  std::string report;  ///< kReport: the report file (resolved against the config's folder)
  [[nodiscard]] bool enabled() const {
    if (model == Model::kReport) return scale > 0.0;
    return scale > 0.0 &&
           (focal_length > 0.0 || principal_point > 0.0 || distortion > 0.0 || rotation > 0.0 || centre > 0.0);
  }
};

/// What the controller reads of the pan-tilt unit's angles: quantised to `resolution` and
/// `delay` old. Zero: the exact angle at once.
struct PanTiltReadoutSpec {
  double resolution = 0.0;  ///< [rad], >= 0
  double delay = 0.0;       ///< [s], >= 0
  [[nodiscard]] bool enabled() const { return resolution > 0.0 || delay > 0.0; }
};

/// The command path to the pan-tilt unit: each command's latency is the unit's nominal latency
/// plus a draw uniform in [0, jitter] (on the unit's delay-line grid), first in, first out.
struct CommandLinkSpec {
  double jitter = 0.0;  ///< [s], >= 0
  [[nodiscard]] bool enabled() const { return jitter > 0.0; }
};

/// The link between per-camera computers (Oike et al. Sec. 2): the partner's observation
/// (its target centre, reliability, angles and zoom) is `delay` old when this camera uses it.
struct PartnerLinkSpec {
  double delay = 0.0;  ///< [s], >= 0
  [[nodiscard]] bool enabled() const { return delay > 0.0; }
};

/// The drive between command and load: a play (backlash) of total width `backlash` between the
/// motor and the load it turns, and a dead band of half-width `dead_band` on the command.
struct DriveSpec {
  double backlash = 0.0;   ///< b, the lost motion of a reversal [rad], >= 0
  double dead_band = 0.0;  ///< d, in the command's unit, >= 0
  [[nodiscard]] bool enabled() const { return backlash > 0.0 || dead_band > 0.0; }
};

/// A camera's timing: frame k's exposure ends at t_k + j_k (j_k uniform in [-exposure_jitter,
/// exposure_jitter], stamped t_k), and the image reaches the tracker frame_latency later.
struct CameraTimingSpec {
  double exposure_jitter = 0.0;  ///< J [s], >= 0
  double frame_latency = 0.0;    ///< L [s], >= 0, a whole number of frame periods
  [[nodiscard]] bool enabled() const { return exposure_jitter > 0.0 || frame_latency > 0.0; }
};

struct WorldImperfections {
  std::uint64_t seed = 1;
  CalibrationErrorSpec calibration;
  PanTiltReadoutSpec pan_tilt_readout;
  CommandLinkSpec command_link;
  PartnerLinkSpec partner_link;
  DriveSpec drive;
  CameraTimingSpec camera_timing;
  LightingAndOptics lighting;  ///< illumination, auto exposure, white balance, lens PSF and OLPF

  [[nodiscard]] bool any() const {
    return calibration.enabled() || pan_tilt_readout.enabled() || command_link.enabled() || partner_link.enabled() ||
           drive.enabled() || camera_timing.enabled() || lighting.enabled();
  }
  /// Reads an `imperfections:` mapping (every key optional, defaults above: all off).
  /// @throws config::ConfigError naming file and key (negative or non-finite values).
  static WorldImperfections from_yaml(const config::ConfigNode& node);
  /// `world.imperfections` of a system config's root, if present; otherwise all off. Reads no
  /// other key of `world:` (the caller reads those, or refuses them by check_all_used).
  static WorldImperfections from_root(const config::ConfigNode& root);
};

}  // namespace saccade::model::imperfections
