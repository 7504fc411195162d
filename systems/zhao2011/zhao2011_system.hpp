// Zhao et al. 2011's four-camera heterogeneous-lens tracking head: its config
// (parse_zhao2011_config) and one simulated run (run_zhao2011: the Simulator on the diagram of
// zhao2011_definition.hpp, the system's one definition of controller and boundaries):
//
//   camera_1..4 (render, 500 fps) --frame--> vision (eq. 8-13, one frame latency)
//   vision --centroids, pair, frame_angles--> stereo (eq. 14, eq. 7)
//   stereo --position, valid--> target_filter (Kalman + latency prediction, or hold)
//   vision, target_filter, platform.angles --> controller (eq. 15-16) --> lost_target --reference--> servo
//   platform.angles --> velocity_observer --velocity--> servo (when velocity_gain > 0)
//   servo --voltage--> platform (PanTiltPlatform, CVODE) --angles--> cameras, vision, controller
//
// Both are separate from the experiment's reporting (zhao2011_experiment.hpp) so tests can run
// short closed loops.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "controllers/joint_servo.hpp"
#include "controllers/target_loss_gate.hpp"
#include "controllers/weighted_centroid.hpp"
#include "estimation/target_kalman_filter.hpp"
#include "estimation/zhao_vision_block.hpp"
#include "model/config/yaml_config.hpp"
#include "model/diagram_builder.hpp"
#include "model/imperfections/world_imperfections.hpp"
#include "model/optics/camera_head_config.hpp"
#include "model/plants/pan_tilt_platform.hpp"
#include "model/scene/background.hpp"
#include "model/scene/camera_render_block.hpp"
#include "model/scene/renderer.hpp"
#include "model/scene/sensor.hpp"
#include "model/scene/trajectory.hpp"
#include "model/simulator_config.hpp"

namespace saccade::view {
class SimulationView;
}
namespace saccade::identification::calibration {
struct CalibrationResult;
struct CalibrationCovariance;
}

namespace saccade::systems::zhao2011 {

/// Everything one run needs, read from the experiment's YAML (schema in zhao2011_experiment.hpp).
struct Zhao2011Config {
  std::string name;                                   ///< config file stem, for titles
  double duration = 2.0;                              ///< [s]
  double acquisition = 0.05;                          ///< [s] excluded from the metrics
  std::shared_ptr<const model::optics::CameraHeadConfig> head;  ///< the controller's head (nominal or identified)
  /// The head the world renders with and the metrics' truth uses: `head` unless
  /// world.imperfections.calibration draws an error (zhao2011_imperfections.hpp).
  std::shared_ptr<const model::optics::CameraHead> world_head;
  /// With world.imperfections.calibration.model: chessboards, the calibration that gave `head`.
  std::shared_ptr<const identification::calibration::CalibrationResult> chessboard_calibration;
  /// With world.imperfections.calibration.model: report, the report whose calibration gave
  /// `head` and whose covariance drew `world_head`.
  std::shared_ptr<const identification::calibration::CalibrationCovariance> calibration_report;
  std::vector<double> switching_points;               ///< in force [m]
  std::vector<double> breakpoints;                    ///< D_1..D_4 [m], eq. (17)-(20)
  std::shared_ptr<const model::scene::Trajectory> trajectory;
  std::string trajectory_description;
  bool background = true;
  model::scene::BackgroundSettings background_settings;
  double frame_period = 0.002;                        ///< T [s] (500 fps)
  double exposure = 0.001;                            ///< e [s]
  model::scene::SensorSettings sensor;
  model::scene::RenderSettings render;
  estimation::ZhaoVisionParams vision;
  controllers::WeightedCentroidParams controller;     ///< breakpoints and period filled in
  estimation::TargetFilterParams filter;              ///< mode = Kalman if the predictor is on
  bool velocity_observer = true;
  double velocity_observer_bandwidth = 40.0;          ///< [Hz]
  controllers::JointServoAxis servo_pan, servo_tilt;
  model::plants::PanTiltParams platform;
  bool point_at_target = true;                        ///< acquisition: start aimed at p(0)
  model::SimulatorConfig simulator;
  double strip_start = 1.59, strip_period = 0.03;     ///< image strips (Fig. 10(b)) [s]
  int strip_count = 6;
  bool compare_predictor = true;                      ///< also run with the predictor toggled

  /// Camera number (eq. (7)) for a depth with the switching points in force.
  [[nodiscard]] int camera_for_depth(double z) const;
  /// The lost-target rule (`lost_target:`, optional; controllers/target_loss_gate.hpp) on the
  /// angle reference: LOST after lost_cycles frames without valid stereo. Simulation limits
  /// default to +-pi rad, 5 rad/s, 50 rad/s^2; a run replaces them with its safety limits.
  controllers::TargetLossParams lost_target;
  /// world.imperfections (docs/imperfections.md): the calibration error, the drive (backlash,
  /// dead band), the DYNAMIXEL readout (encoder counts, Sync Read delay) and the camera timing of
  /// the simulation boundary (read by zhao2011_imperfections.hpp).
  model::imperfections::WorldImperfections imperfections;
  /// The step of the readout's delay line and of the backlash [s]: a quarter frame (0.5 ms at 500 Hz).
  [[nodiscard]] double imperfection_step() const { return 0.25 * frame_period; }
};

/// Reads the experiment config. @throws model::config::ConfigError naming file and key.
Zhao2011Config parse_zhao2011_config(const model::config::ConfigNode& root);
/// Reads the imaging part of a config into `c`: name, camera_head (switching points and
/// breakpoints), scene.background, camera (frame rate, exposure, sensor), render and vision;
/// what every experiment that renders the head's cameras shares (parse_zhao2011_config, the
/// depth-of-field sweep). @throws model::config::ConfigError naming file and key.
void read_zhao2011_imaging(const model::config::ConfigNode& root, Zhao2011Config& c);

/// The four frames of one strip instant and what the tracker made of them.
struct StripFrame {
  double t = 0.0;
  std::array<cv::Mat, 4> frames;   ///< raw Bayer frames of cameras 1..4 at t (copies)
};

/// One simulated run.
struct Zhao2011Run {
  bool use_prediction = false;
  std::vector<double> t;                          ///< recorder instants (every frame)
  std::map<std::string, std::vector<double>> log; ///< "block.port[i]" columns
  std::vector<std::string> columns;               ///< column order of the CSV
  std::vector<StripFrame> strips;
  double wall_seconds = 0.0;
  long long background_hits = 0;                  ///< renderer background-cache hits, all cameras

  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;
};

/// The render settings of camera `number` (1..4) of the head: frame period, exposure, pixel
/// pitch, sensor and world.imperfections.optics (lens PSF, OLPF) of `config` (one definition for
/// the simulation, the sim: cameras and tests).
[[nodiscard]] model::scene::CameraRenderSettings camera_render_settings(const Zhao2011Config& config, int number);

/// Builds the diagram and simulates config.duration seconds. `use_prediction` selects the
/// target filter (Kalman + prediction) and the controller's prediction mode. With `live`
/// (`saccade simulate --view`), the run publishes to that live view at the frame rate.
/// @throws std::runtime_error on a failed integration.
Zhao2011Run run_zhao2011(const Zhao2011Config& config, bool use_prediction, bool keep_strips,
                         const std::string& progress_label = "simulate zhao2011", view::SimulationView* live = nullptr);

}  // namespace saccade::systems::zhao2011
