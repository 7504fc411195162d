// The `world:` section of a `saccade run` config: which simulated world `sim:` cameras render,
// built from a paper's existing simulation config (configs/zhao2011/*.yaml or
// configs/oike2007/*.yaml), so a hardware run against simulated devices sees exactly the scene,
// camera head(s), lenses, sensors and frame rates `saccade simulate` uses.
//
//   world:
//     scene: ../zhao2011/rotation.yaml     # a paper config, relative to this file; its
//                                          # `experiment:` key says which paper's reader runs
//     cameras:                             # the world's cameras: name (the sim: URI's),
//       - {name: cam1, camera: 1, platform: pan_tilt}   # the paper's camera, and the
//       - {name: cam2, camera: 2, platform: pan_tilt}   # pan-tilt device it is mounted on
//
//   Zhao et al. (experiment: zhao2011): camera 1..4 of the camera_head: of that config
//     (model/optics/camera_head_config.hpp), the flower on its trajectory: and the scene:
//     background; camera: frame rate, exposure, sensor; render settings as simulated.
//   Oike et al. (experiment: oike2007_*): camera left | right, each its own one-camera FV-PTZ
//     head on the baseline (systems/oike2007/oike_system.hpp fv_ptz_head), the scene: target,
//     trajectory and background. A camera with `lens: <zoom-focus device>` renders at that
//     simulated lens's focal length and focus (through the config's zoom: / focus: lens);
//     without, the lens stays at the config's initial zoom and focus.
//
// world.imperfections of the paper config (model/imperfections/world_imperfections.hpp, read by
// the paper's own reader) act on the run's simulated devices where they apply on the device
// side, as in simulate: the calibration error (the true head the sim: cameras render through),
// the camera timing (exposure-start jitter, frame latency), the illumination, the lens PSF and
// OLPF and the cameras' auto exposure / white balance (Oike et al.; hw/sim/sim_frame_source.hpp),
// and for Oike et al. on devsim+ptu: units the drive's play (the run sets it on each simulated
// PTU: the camera turns with the load behind it). The partner link is the controller's (its
// tracker block, from the `system:` config). The rest is refused by check_run_imperfections
// (see there).
//
// The world's keys are read by this document's strict reader (unknown keys are errors). The
// paper config is read by that paper's own strict parser, which names its file and key for a
// missing or mistyped key; keys only the paper's experiment reports use are not flagged here.
// `platform` names a pan-tilt device of the run; the run supplies that device's true angles
// (devsim+ URIs: the simulator's motion model, hw/devsim/devsim_pan_tilt.hpp).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hw/clock.hpp"
#include "hw/sim/simulated_world.hpp"
#include "model/config/yaml_config.hpp"
#include "model/imperfections/world_imperfections.hpp"

namespace saccade::systems {

/// One world camera as configured.
struct WorldCameraConfig {
  std::string name;      ///< the camera's name (sim:NAME, the camera set's state name)
  std::string camera;    ///< the paper's camera: "1".."4" (Zhao) or "left" / "right" (Oike)
  std::string platform;  ///< the pan-tilt device it is mounted on
  std::string lens;      ///< optional: the zoom-focus device of its lens (Oike only; empty: fixed lens)
};

/// The parsed `world:` section.
struct WorldConfig {
  std::string scene_file;  ///< resolved path of the paper config
  std::vector<WorldCameraConfig> cameras;

  /// @throws model::config::ConfigError naming file and key.
  static WorldConfig from_yaml(const model::config::ConfigNode& node);
};

/// Platform name -> the true angles of that pan-tilt unit.
using PlatformAngleMap = std::map<std::string, std::shared_ptr<const hw::sim::PanTiltAngleProvider>>;

/// Zoom-focus device name -> the true positions of that simulated lens.
using LensPositionMap = std::map<std::string, std::shared_ptr<const hw::sim::LensPositionProvider>>;

/// Whether a run's simulated units model world.imperfections.drive.backlash (the world's play
/// between each unit's motor and the camera: hw/devsim's PtuSimulator::set_backlash), and if
/// not, why (the refusal's reason).
struct RunDrive {
  bool backlash = false;
  std::string why_not = "the device simulators' motion models (hw/devsim) of this run have no play";
};

/// Refuses what of `w` (read from paper config `root` by its paper's reader) a `saccade run`
/// cannot model, naming the key and why (`FILE: world.imperfections.KEY: ...`):
///   pan_tilt_readout, command_link   the controller reads and commands the unit through its
///                                    real driver: the readout's resolution and delay and the
///                                    command latency are the protocol's and the link's;
///   drive.dead_band                  likewise the protocol's (whole positions per second, the
///                                    unit's base speed; DYNAMIXEL position goals);
///   drive.backlash                   unless `drive.backlash` (Oike et al. on devsim+ptu: units:
///                                    the simulated PTU's play, stepped by simulate's operator).
/// Both papers' worlds render the camera side (timing, illumination, optics; auto exposure where
/// the paper's reader accepts it) through the simulation's own functions.
/// A section whose values are all off passes: it is today's run.
/// @throws model::config::ConfigError.
void check_run_imperfections(const model::config::ConfigNode& root, const model::imperfections::WorldImperfections& w,
                             const RunDrive& drive = {});

/// Loads the paper config and builds the world. `duration` [s] bounds tabulated trajectories
/// (Oike et al.'s pendulum); `epoch` is the clock time at which scene time starts from 0
/// (SimulatedWorld::kNotStarted: not yet, the run sets it when its loop starts).
/// @throws model::config::ConfigError naming the paper config's file and key;
/// std::invalid_argument naming the world camera for an unknown paper camera or platform.
/// A camera with a `lens` renders with that simulated lens's positions through the world's
/// true lens (the Oike config's zoom: and focus:, model::optics::LensMap::geometric_parfocal).
std::shared_ptr<hw::sim::SimulatedWorld> build_simulated_world(const WorldConfig& config, const PlatformAngleMap& platforms,
                                                               double duration, hw::Nanoseconds epoch,
                                                               const LensPositionMap& lenses = {});

}  // namespace saccade::systems
