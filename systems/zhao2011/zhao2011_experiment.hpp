// `saccade simulate configs/zhao2011/*.yaml`: Zhao et al.'s four-camera head end to end with
// rendered images in the loop (zhao2011_system.hpp), reproducing Fig. 9 (rotation at fixed
// depth) and Fig. 10 (back and forth in depth). Writes into the output folder:
//   log.csv          every frame: vision, stereo, filter, controller, platform, and the truth
//   position.png     (a) 3-D position in the head frame and the well-focused camera number
//   strips.png       (b) the four cameras every strip period, selected view in red, size-normalised crops
//   centroids.png    (c) image centroids of each camera, the selected camera's thick
//   angles.png       (d) pan and tilt angles and their references
//   predictor.png    selected-camera centroid error with and without the target predictor
//   summary.json / summary.md  (with world.imperfections.calibration: `calibration`, the
//                    controller's head against the true one; with a background,
//                    `background_fringe_pixels`, zhao2011_fringes.hpp)
//   calibration.yaml, calibration_report.json, coverage_<camera>.png
//                    with calibration.model: chessboards, the calibration the controller holds
//
// Config (SI units; docs/zhao2011.md explains every value the paper does not state):
//   experiment: zhao2011
//   duration_s, acquisition_s (excluded from the metrics)
//   camera_head: {file: camera_head.yaml} or the model/optics/camera_head_config.hpp keys
//   trajectory: {kind: circle, centre_m, radius_m, rev_per_s, phase_rad}
//             | {kind: back_and_forth, xy_m, z_near_m, z_far_m, frequency_hz}
//             | {kind: csv, file}                      (t,x,y,z in s and m, world frame)
//   scene: {background: {enabled, and model/scene/background_config.hpp's keys}}
//   camera: {frame_rate, exposure, white_level_dn, noise, max_subsamples, subsample_pixels}
//   vision: {min_mass}
//   controller: {image_target: principal_point | [u, v], max_correction_rad, fallback_depth_m}
//   predictor: {enabled, sigma_a_mps2, sigma_r_m (number or [x, y, z]), lead_s, max_coast, gate_sigma,
//               initial_velocity_sigma_mps}
//   compare_predictor: true       # also run with the predictor toggled, report both
//   velocity_observer: {enabled, bandwidth_hz}
//   servo: {pan: JointServoAxis keys, tilt: JointServoAxis keys}
//   platform: PanTiltParams keys (optional)
//   acquisition: point_at_target | home
//   simulator: {...}
//   strips: {start_s, period_s, count}
//   world: {imperfections: {seed, calibration, pan_tilt_readout, drive, camera_timing,
//                           illumination, optics}}  (zhao2011_imperfections.hpp)
#pragma once

#include <memory>

#include "model/config/yaml_config.hpp"
#include "systems/experiment.hpp"

namespace saccade::systems {

/// @throws model::config::ConfigError naming file and key.
std::unique_ptr<Experiment> make_zhao2011_experiment(const model::config::ConfigNode& root);

}  // namespace saccade::systems
