// Zhao et al. 2011's four-camera head as ONE system definition (DESIGN.md section 8): the
// controller, and the two boundaries it runs between. `saccade simulate configs/zhao2011/*.yaml`
// (run_zhao2011, zhao2011_system.hpp) and `saccade run` kind zhao2011 (systems/runs/
// zhao2011_run.cpp) build their diagrams only from these functions.
//
//   controller (Fig. 7's six steps, every discrete estimation and control block, wired)
//     vision        estimation::ZhaoVisionBlock          steps (1)-(3): hue extraction eq. (8),
//                                                        moments and centroids eq. (9)-(11),
//                                                        borderline inspection and pair eq. (12)-(13);
//                                                        one frame of processing latency
//     stereo        estimation::ZhaoStereoBlock          steps (4)-(5): triangulation eq. (14),
//                                                        well-focused camera eq. (7)
//     target_filter estimation::TargetFilterBlock        the predictor (Kalman + latency lead, or
//                                                        hold: predictor.enabled; not in the paper)
//     controller    controllers::WeightedCentroidController  step (6): eq. (15)-(20)
//     lost_target   controllers::TargetLossGate          the halt/restart rule of step (3) on the
//                                                        angle reference (docs/zhao2011.md)
//     vision.{centroids,pair,frame_angles} -> stereo; stereo.{position,valid} -> target_filter;
//     vision.{centroids,frame_angles}, target_filter.{prediction,valid,velocity} -> controller;
//     controller.reference, stereo.valid -> lost_target.
//     Left to the boundary: the four frames (vision.frame_1..4) and the measured platform
//     angles (vision.angles, controller.angles, lost_target.angles); read by the boundary: the
//     gated angle reference lost_target.command (and lost_target.state).
//
//   simulation boundary  the scene (the flower on its trajectory, the background) and four
//     renderers (camera_1..4, model::scene::CameraRenderBlock) looking from the platform; the
//     actuator: the pan-tilt unit's own position loop (velocity_observer + servo,
//     controllers::JointServo at the frame rate: what the paper's RSF-5A servo amplifier does,
//     and what a DYNAMIXEL's firmware does on hardware) and the platform (model::plants::
//     PanTiltPlatform, CVODE), started at start_angles().
//
//   hardware boundary    the devices' bindings, by name (hw/fixed_rate_loop.hpp): exported
//     inputs cam1..cam4 (states of the camera set `cameras`) -> vision.frame_1..4, `angle`
//     (state of the position-mode pan-tilt unit `pan_tilt`) -> every angle input; exported
//     outputs angle_command (that unit's command) and lost_state.
//
// Why the servo is the simulation's: on hardware the loop sends the angle reference and the
// unit's own loop closes it (position mode), so a JointServo in the run's diagram would be a
// second servo; in simulation nothing else would close it.
#pragma once

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "model/diagram.hpp"
#include "model/diagram_builder.hpp"
#include "model/scene/camera_render_block.hpp"
#include "model/scene/renderer.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems::zhao2011 {

/// The hardware boundary's device names: the camera set and its four cameras (the paper's
/// numbers 1..4, eq. (7)), and the position-mode pan-tilt unit.
inline constexpr const char* kCameraSetDevice = "cameras";
inline constexpr const char* kPanTiltDevice = "pan_tilt";
inline constexpr std::array<const char*, 4> kCameraNames = {"cam1", "cam2", "cam3", "cam4"};

/// How the controller is set up for one run.
struct ControllerOptions {
  bool use_prediction = false;                                  ///< Kalman + prediction (else hold)
  Eigen::Vector2d initial_reference = Eigen::Vector2d::Zero();  ///< held until the first frame [rad]: where the head starts
};

/// The options the config asks for: its predictor setting, the reference at start_angles(c).
[[nodiscard]] ControllerOptions controller_options(const Zhao2011Config& c);

/// Where the head starts: aimed from its pan-axis origin at the target's t = 0 position
/// (acquisition: point_at_target), or home (0, 0) [rad].
[[nodiscard]] Eigen::Vector2d start_angles(const Zhao2011Config& c);

/// What the controller leaves to its boundary ("block.port" names).
struct Zhao2011Controller {
  std::array<std::string, 4> frame_inputs;  ///< vision.frame_1..4 (camera 1..4's Bayer frame)
  std::vector<std::string> angle_inputs;    ///< the measured platform angles [rad]
  std::string reference_output;             ///< lost_target.command: the angle reference [rad]
  std::string lost_state_output;            ///< lost_target.state (1 while LOST)
  std::string reference_rate_output;        ///< controller.reference_rate [rad/s] (feed-forward; 0 when off)
};

/// Adds and wires the controller's blocks (file comment). `vision`, if given, stands in for the
/// ZhaoVisionBlock under the name "vision" (verify's geometric measurement, which has the same
/// vector outputs and takes angles, rates and target instead of the frames).
Zhao2011Controller add_zhao2011_controller(model::DiagramBuilder& b, const Zhao2011Config& c, const ControllerOptions& o,
                                           std::shared_ptr<const model::Block> vision = nullptr);

/// The scene the simulation and the run's sim: cameras render: the flower on c.trajectory
/// (unless `with_flower` is false: the background alone, for the fringe count) and the
/// background, lit by world.imperfections.illumination, with c.render.
[[nodiscard]] std::shared_ptr<const model::scene::SceneRenderer> scene_renderer(const Zhao2011Config& c,
                                                                              bool with_flower = true);
/// Camera `number`'s render settings as the world has it (the simulation's render blocks and the
/// run's sim: cameras): camera_render_settings with world.imperfections.camera_timing (frame
/// latency; exposure-start jitter drawn from imperfections.seed, stream `number`).
[[nodiscard]] model::scene::CameraRenderSettings world_camera_render_settings(const Zhao2011Config& c, int number);

/// Adds the simulation boundary (file comment) around `ctl` and closes the loop. Returns the
/// four camera blocks (owned by the diagram built from `b`).
std::array<const model::scene::CameraRenderBlock*, 4> add_zhao2011_simulation(
    model::DiagramBuilder& b, const Zhao2011Config& c, const Zhao2011Controller& ctl,
    const std::shared_ptr<const model::scene::SceneRenderer>& renderer);
/// Where the load's (the cameras') angles and rates come from: the platform's, or behind the
/// drive's play (world.imperfections.drive.backlash) the backlash block's ("block.port").
struct LoadPorts {
  std::string angles, rates;
};
[[nodiscard]] LoadPorts zhao2011_load_ports(const Zhao2011Config& c);

/// Adds the simulation boundary's actuator (velocity observer, servo, platform) around `ctl` and
/// closes the loop from the reference to the angles; what `verify` linearises with the cameras
/// left out (add_zhao2011_simulation adds it too).
void add_zhao2011_actuator(model::DiagramBuilder& b, const Zhao2011Config& c, const Zhao2011Controller& ctl);
/// Places the simulated platform at `q0` (pan, tilt) [rad] in a context of the simulation diagram.
void place_simulated_platform(const model::Diagram& d, model::DiagramContext& ctx, const Eigen::Vector2d& q0);

/// Adds the hardware boundary: the device bindings of the file comment.
void add_zhao2011_hardware(model::DiagramBuilder& b, const Zhao2011Controller& ctl);

/// The diagram `simulate` runs and the one the loop runs.
struct SimulationDiagram {
  std::shared_ptr<const model::Diagram> diagram;
  std::array<const model::scene::CameraRenderBlock*, 4> cameras{};
};
[[nodiscard]] SimulationDiagram zhao2011_simulation_diagram(const Zhao2011Config& c, const ControllerOptions& o);
[[nodiscard]] std::shared_ptr<const model::Diagram> zhao2011_hardware_diagram(const Zhao2011Config& c, const ControllerOptions& o);

}  // namespace saccade::systems::zhao2011
