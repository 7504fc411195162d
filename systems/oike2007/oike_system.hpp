// The binocular active-camera system of Oike et al. (2007) as a diagram (wiring only): two FV-PTZ
// cameras (render blocks), the stereo K-means tracker with the relaxed epipolar constraint, per
// camera the pixel -> angle conversion and two PID axis blocks (pan, tilt), a velocity-commanded
// pan-tilt unit, a zoom lens, a focus mechanism and the zoom/focus controller fed by the stereo
// distance. Also the scene description shared by the three experiments (Sec. 6.1-6.3).
//
// Block names (used by the experiments and tests): cam_left/right, tracker, angle_left/right,
// pid_left_pan, pid_left_tilt, pid_right_pan, pid_right_tilt, mux_left/right, ptu_left/right
// (+ ptu_left_delay/ptu_right_delay), zoom_left/right, focus_left/right, zf_left/right.
// Cameras: index 0 = left, 1 = right (the paper's names); the base frame is the world frame W
// (x from the left towards the right camera, y down, z forward), origin midway between them.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "controllers/oike_pid.hpp"
#include "controllers/target_loss_gate.hpp"
#include "controllers/zoom_focus.hpp"
#include "estimation/fixed_threshold_tracker.hpp"
#include "estimation/kmeans/stereo_tracker_block.hpp"
#include "model/config/yaml_config.hpp"
#include "model/diagram.hpp"
#include "model/diagram_builder.hpp"
#include "model/imperfections/calibration_error.hpp"
#include "model/imperfections/camera_auto_exposure.hpp"
#include "model/imperfections/world_imperfections.hpp"
#include "model/plants/focus_mechanism.hpp"
#include "model/plants/ptu_velocity_unit.hpp"
#include "model/plants/zoom_lens.hpp"
#include "model/optics/camera_head.hpp"
#include "model/optics/head_calibration.hpp"
#include "model/scene/camera_render_block.hpp"
#include "model/scene/renderer.hpp"
#include "model/simulator_config.hpp"

namespace saccade::systems::oike2007 {

/// y = [a, b]: two 1-vectors into one 2-vector (the PTU command from the pan and tilt PIDs).
class Mux2 final : public model::Block {
 public:
  explicit Mux2(std::string unit);
  void output(double t, const model::BlockState& x, const model::InputPorts& u, model::OutputPorts& y) const override;
};

struct OikeCameraConfig {
  int width = 640;
  int height = 480;
  double pixel_pitch = 7.4e-6;  ///< [m]
  double f_number = 2.0;
  double exposure = 1.0 / 60.0; ///< [s]
  double baseline = 0.3;        ///< [m], distance between the optical centres
  model::scene::SensorSettings sensor;
  /// `camera.calibration: calib.yaml` (model/optics/camera_calibration_file.hpp, cameras named
  /// left and right, intrinsics at the zoom's initial focal length): replaces both cameras'
  /// intrinsics; the right unit's pan axis is placed at the calibrated right optical centre
  /// (left centre + the calibrated left-to-right pose at pan = tilt = 0) and its camera turned
  /// by the calibrated relative rotation. A hand_eye section is rejected (two separate units).
  std::optional<model::optics::HeadCalibration> calibration;
};

struct OikeSystemConfig {
  double frame_rate = 30.0;  ///< [Hz]
  int frames = 120;
  OikeCameraConfig camera;
  model::scene::RenderSettings render;
  model::plants::PtuVelocityUnitParams ptu;
  model::plants::ZoomLensParams zoom;
  model::plants::FocusMechanismParams focus;
  controllers::OikePidParams pan_pid, tilt_pid;
  estimation::kmeans::KMeansTrackerParams tracker;
  double box_scale = 1.0;   ///< initialisation box = box_scale x the target's projected extent
  int box_target_centres = 3;
  std::array<bool, 2> zoom_control{false, false};
  std::array<bool, 2> focus_control{false, false};
  std::shared_ptr<const controllers::FocusTable> focus_table;  ///< required if any focus_control
  /// The lost-target rule of both units (`lost_target:`, optional; controllers/target_loss_gate.hpp):
  /// inputs the tracker's status and reliability of both cameras, period and offset the PIDs',
  /// limits the PTU plant's max_speed / max_acceleration (a run replaces them with its safety
  /// limits).
  controllers::TargetLossParams lost_target;
  model::SimulatorConfig simulator;
  /// `world.imperfections:` (model/imperfections/world_imperfections.hpp; all off by default):
  /// what the simulation boundary adds to the perfect world. The controller's blocks above keep
  /// the model (nominal or `camera.calibration`); fv_ptz_world_head is the truth.
  model::imperfections::WorldImperfections imperfections;
  /// `fixed_threshold_tracker:` (optional; estimation/fixed_threshold_tracker.hpp): a fixed
  /// colour-threshold tracker per camera, "fixed_<side>", watching the same frames as the
  /// K-means tracker and driving nothing (the comparison of Oike et al. Sec. 3). Keys
  /// inner_fraction, percentile, margin, search_scale, min_pixels.
  std::optional<estimation::FixedThresholdParams> fixed_threshold;
  /// `controller:` what the controller knows of its cameras' timing, as a lab configures it on
  /// hardware (the world's truth is world.imperfections.camera_timing.frame_latency).
  /// docs/oike2007.md, "A frame of camera latency".
  struct CameraLatencyModel {
    /// `frame_latency` [s], in [0, 1]: the frame grabber's known latency L, the time from an
    /// exposure's end to the frame's arrival. 0 (default): each frame is taken as exposed at
    /// its arrival, the diagram of before this key. > 0: the tracker's epipolar line and
    /// triangulation use the unit's angles at t - L, eq. (16)'s s the target's direction at the
    /// exposure (t - L - e/2) about the unit's angles v_cam refers to (ExposureAngleHistory,
    /// LateFrameOffset).
    double frame_latency = 0.0;
    /// `latency_predictor` (default false): extrapolate the target's direction over L by its
    /// mean rate over the last frame (LateFrameOffset's predictor). Needs frame_latency > 0.
    bool predictor = false;
  } camera_latency;

  /// The sensor noise of run r of an experiment (`runs:`): camera i's noise stream is 2 r + i
  /// (CameraRenderSettings::noise_stream). Not a config key; 0 for a single run.
  int noise_run = 0;

  /// Optical centre of camera i (0 left, 1 right): (-b/2, 0, 0), (b/2, 0, 0); with a
  /// calibration the right one is (-b/2, 0, 0) + the calibrated left-to-right offset.
  [[nodiscard]] Eigen::Vector3d centre(int i) const;
  /// Reads the keys frame_rate, frames, camera, render, ptu, zoom, focus, pid, tracker,
  /// initialisation, zoom_focus, simulator of `root`. @throws model::config::ConfigError
  static OikeSystemConfig from_yaml(const model::config::ConfigNode& root);
};

/// A pendulum release as configured (scene.trajectory kind pendulum).
struct PendulumRelease {
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  double length = 1.0, theta0 = 0.0;
  Eigen::Vector3d swing_direction = Eigen::Vector3d::UnitX();
  double duration = 1.0;  ///< the tabulated span [s]
};

/// The scene: one target on a trajectory in front of a textured background.
struct OikeScene {
  std::shared_ptr<const model::scene::Scene> scene;
  std::shared_ptr<const model::scene::Trajectory> trajectory;
  model::scene::EllipsoidTarget target;
  std::optional<PendulumRelease> pendulum;  ///< set for kind pendulum

  /// Another release of the pendulum (the same background and target): released at theta0 +
  /// `theta0_offset` [rad], `release_lead` [s] (>= 0) before frame 0, i.e. the frame clock's
  /// phase against the release: the target at time t is the pendulum's state at t +
  /// release_lead. @throws std::logic_error if the trajectory is not a pendulum.
  [[nodiscard]] OikeScene released(double theta0_offset, double release_lead) const;
  /// Reads `scene:` (target: pattern, semi_axes [3], hsv [3]; trajectory: type pendulum with
  /// pivot [3], length, theta0, swing_direction [3] | type linear with start [3], velocity [3],
  /// bob_amplitude, bob_frequency; background: distance, width, height, texel, patches, seed).
  /// @throws model::config::ConfigError
  static OikeScene from_yaml(const model::config::ConfigNode& node, double duration);
};

/// Camera i's FV-PTZ unit (0 left, 1 right) as a one-camera CameraHead: pan axis through
/// centre(i) (PanTiltMount::base_offset), zero tilt-axis and head offsets, lens and intrinsics at
/// the zoom's initial focal length and the focus's initial in-focus distance.
[[nodiscard]] std::shared_ptr<const model::optics::CameraHead> fv_ptz_head(const OikeSystemConfig& config, int i);
/// Camera i's unit as the tracker, the pixel -> angle conversion and the ground truth see it:
/// fv_ptz_head(config, i), its intrinsics holding at the zoom's initial focal length.
[[nodiscard]] estimation::kmeans::StereoCameraGeometry fv_ptz_geometry(const OikeSystemConfig& config, int i);
/// Camera i's unit as it really is (the world renders through it, the ground truth measures
/// with it): fv_ptz_head(config, i) with world.imperfections.calibration's error of camera i
/// (model/imperfections/calibration_error.hpp: optical centre offset, mount rotation, focal
/// length and principal point), drawn from imperfections.seed. Without a calibration error it
/// is fv_ptz_head(config, i) itself.
[[nodiscard]] std::shared_ptr<const model::optics::CameraHead> fv_ptz_world_head(const OikeSystemConfig& config, int i);
/// fv_ptz_head(config, i) with a given calibration error: the pan axis at centre(i) +
/// error.centre, the camera's intrinsics error.true_intrinsics and mount error.true_rotation.
[[nodiscard]] std::shared_ptr<const model::optics::CameraHead> fv_ptz_true_head(
    const OikeSystemConfig& config, int i, const model::imperfections::CameraCalibrationError& error);
/// fv_ptz_world_head as a PanTiltZoomCamera (the truth's fv_ptz_geometry).
[[nodiscard]] estimation::kmeans::StereoCameraGeometry fv_ptz_world_geometry(const OikeSystemConfig& config, int i);
/// The partner link's delay in frames: the freshest partner observation of frame j has arrived
/// at frame k when t_j + delay <= t_k, so D = ceil(delay * frame_rate) (to 1e-9).
[[nodiscard]] int partner_delay_frames(const OikeSystemConfig& config);
/// Camera i's render settings (zoom/focus inputs, noise stream i).
[[nodiscard]] model::scene::CameraRenderSettings fv_ptz_render_settings(const OikeSystemConfig& config, int i);
/// The world's camera i (the simulation boundary's render block, and `saccade run`'s sim:
/// camera): fv_ptz_render_settings with world.imperfections' camera side, the lens PSF and
/// OLPF (optics), the gains input of the camera response, the frame latency and the
/// exposure-start jitter (camera_timing, drawn from imperfections.seed per noise stream).
[[nodiscard]] model::scene::CameraRenderSettings fv_ptz_world_render_settings(const OikeSystemConfig& config, int i);
/// The world's cameras' auto exposure and white balance (world.imperfections.auto_exposure,
/// .white_balance), or nullopt when both are off.
[[nodiscard]] std::optional<model::imperfections::CameraAutoExposureParams> fv_ptz_camera_response(const OikeSystemConfig& config);
/// The scene as the world lights it: `scene` with world.imperfections.illumination's light.
[[nodiscard]] std::shared_ptr<const model::scene::Scene> oike_world_scene(const OikeSystemConfig& config,
                                                                        const std::shared_ptr<const model::scene::Scene>& scene);

/// The inputs Oike et al.'s discrete controller needs and the outputs it drives, per camera
/// (index 0 left, 1 right): "block.port" names a boundary connects (simulation: render blocks
/// and PTU plants; hardware: exported inputs and outputs bound to devices).
struct OikeControllerPorts {
  struct Camera {
    std::string frame;                      ///< BGR frame, HxW (tracker.frame_<side>)
    std::vector<std::string> angles;        ///< PTU (pan, tilt) [rad] at the exposure
    std::vector<std::string> rates;         ///< PTU (pan, tilt) rates [rad/s], v_cam of eq. (14)
    std::vector<std::string> focal_length;  ///< current focal length [m] (1)
    /// With controller.frame_latency > 0 only (else empty): the unit's measured (pan, tilt)
    /// rates [rad/s] (the angle history's interpolation), and the angles [rad] v_cam of
    /// eq. (14) is the mean rate of (the exposure angles of ExposureRate), about which s is taken.
    std::vector<std::string> unit_rates;
    std::vector<std::string> reference_angles;
    std::string rate_command;               ///< (pan, tilt) PTU rate command [rad/s], eq. (18)
    std::string focal_length_command;       ///< zoom command [m] (Sec. 5, zf_<side>)
    std::string focus_command;              ///< focus position command [1] (Sec. 5, zf_<side>)
  };
  std::array<Camera, 2> cameras;
  std::string distance;  ///< stereo distance (left, right) [m] for the zoom/focus control
  std::string lost_state;  ///< 0 tracking, 1 LOST (both units' rules decide alike; the left one's)
};

/// The stereo tracker's parameters for `config`: both cameras' geometry (fv_ptz_geometry: the
/// nominal or calibrated camera model and unit kinematics), the frame period and `method`. The initialisation (box per camera) is
/// the caller's: it is what differs between simulation and hardware.
[[nodiscard]] estimation::kmeans::StereoTrackerParams oike_tracker_params(const OikeSystemConfig& config,
                                                                          estimation::kmeans::CouplingMethod method);

/// Camera i's initialisation box when its unit is aimed at the target centre p0_W
/// (model::optics::aim_at, the lens at the zoom's initial focal length): the target's projected
/// extent, box_scale * (fx, fy) * semi_axis / |p0_W - centre(i)| either side of the pixel where
/// p0_W projects (the principal point (cx, cy), or, for a calibrated camera turned in its unit,
/// the projection through that camera), rounded to pixels.
[[nodiscard]] cv::Rect oike_initial_box(const OikeSystemConfig& config, const OikeScene& scene,
                                        const Eigen::Vector3d& p0_W, int i);
/// The same box in the image of `unit` (e.g. the world's true camera, where an operator draws
/// it) when the unit is aimed by the controller's model at p0_W: about the pixel where p0_W
/// projects through `unit` at those angles.
[[nodiscard]] cv::Rect oike_initial_box(const OikeSystemConfig& config, const OikeScene& scene,
                                        const Eigen::Vector3d& p0_W, int i, const model::optics::CameraHead& unit);

/// Adds Oike et al.'s discrete controller to `b` and wires it: "tracker" (StereoTrackerBlock
/// with `tracker`, Sec. 3-4), per camera s = left/right "angle_s" (pixel -> angle,
/// TargetAngleOffset), "pid_s_pan" / "pid_s_tilt" (eq. 14-18), "mux_s", "lost_target_s" (the
/// lost-target rule, config.lost_target, between the PIDs and the PTU command) and "zf_s"
/// (ZoomFocusController, Sec. 5: zoom and focus commands from the stereo distance).
/// The ONE wiring build_oike_diagram, the hardware run and `saccade verify` use; the boundary
/// connects the returned ports. `tracker_block`, if given, is added as "tracker" instead of the
/// StereoTrackerBlock: `verify` stands a geometric measurement with the same vector ports in for
/// the renderer and the K-means tracker (oike_verification.hpp), and connects its frame-free
/// inputs itself. @throws std::invalid_argument from the blocks' parameter checks.
[[nodiscard]] OikeControllerPorts add_oike_controller(model::DiagramBuilder& b, const OikeSystemConfig& config,
                                                      const estimation::kmeans::StereoTrackerParams& tracker,
                                                      std::shared_ptr<const model::Block> tracker_block = nullptr);

/// The simulation boundary's plants of camera i (0 left, 1 right) without its renderer: the PTU
/// unit "ptu_<side>" (+ "ptu_<side>_delay", starting at `initial_angles` [rad]; with
/// world.imperfections.command_link a JitteredCommandDelay in its place), with
/// world.imperfections.pan_tilt_readout "readout_<side>" (the angles the controller reads,
/// model/imperfections/angle_readout.hpp), with world.imperfections.drive "ptu_<side>_dead_band"
/// (between the delay and the servo) and "backlash_<side>" (the load the camera turns with),
/// "zoom_<side>" and "focus_<side>", and the unit's mean rate between exposures, eq. (14)'s v_cam
/// ("exposure_rate_<side>" fed by "exposure_angles_<side>", "clock_<side>" and
/// "exposure_time_<side>" = t_k - exposure / 2, as the hardware boundary measures it,
/// estimation/exposure_state.hpp). build_oike_diagram adds the render blocks around them; `saccade verify`
/// a geometric measurement (oike_verification.hpp).
void add_oike_plants(model::DiagramBuilder& b, const OikeSystemConfig& config, int i,
                     const Eigen::Vector2d& initial_angles);
/// The port the controller reads camera i's angles from: "readout_<side>.angles" with a
/// pan_tilt_readout imperfection, else "ptu_<side>.angles".
[[nodiscard]] std::string oike_angle_readout_port(const OikeSystemConfig& config, int i);
/// "block.port" of the angles camera i turns with: the unit's, or behind the drive's play
/// (world.imperfections.drive.backlash) the load's. The renderer and the ground truth use them.
[[nodiscard]] std::string oike_camera_angle_port(const OikeSystemConfig& config, int i);
/// Wires camera i's plants (add_oike_plants) to the controller's ports `ctl`: PTU angles (as read) and
/// the mean rate between exposures to the controller, its rate, zoom and focus commands to the plants.
void connect_oike_plants(model::DiagramBuilder& b, const OikeSystemConfig& config, const OikeControllerPorts& ctl, int i);

/// The assembled diagram for one run.
struct OikeDiagram {
  std::shared_ptr<const model::Diagram> diagram;
  std::array<std::array<double, 2>, 2> initial_angles;  ///< [camera][pan, tilt]
};

/// Wires the system for coupling `method`, cameras aimed at the target's position at t = 0 and
/// trackers initialised from the box of its projected extent in the first frame. With
/// world.imperfections' lighting: the scene's light (illumination), the cameras' optical filter
/// (optics) and per camera "camera_response_<side>" (model/imperfections/camera_auto_exposure.hpp)
/// between "cam_<side>.frame" and "cam_<side>.gains"; with fixed_threshold the observers
/// "fixed_<side>" on the same frames and initial boxes.
/// @throws std::invalid_argument on inconsistent parameters.
[[nodiscard]] OikeDiagram build_oike_diagram(const OikeSystemConfig& config, const OikeScene& scene,
                                             estimation::kmeans::CouplingMethod method);

}  // namespace saccade::systems::oike2007
