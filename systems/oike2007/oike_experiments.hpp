// The experiments of Oike et al. (2007), Sec. 6, as `saccade simulate` kinds:
//   oike2007_pendulum    6.1: Methods 1, 2, 3 on the same pendulum release; Table 1, Table 2,
//                        Fig. 10 error plot, Fig. 9 image strips with the left camera's visual
//                        line drawn in the right image, central_third_fraction per method.
//   oike2007_head        6.2: a head walking right to left; Table 3.
//   oike2007_zoom_focus  6.3: a ball moving away; left camera without, right camera with
//                        zoom-focus control; strips, target size and blur per frame.
//   oike2007_focus_calibration  the Sec. 5 pre-experiment: distance -> best focus table.
// Metrics are computed from the recorded run and the scene's ground truth (see docs/oike2007.md).
#pragma once

#include <nlohmann/json.hpp>

#include <limits>
#include <memory>

#include "estimation/kmeans/relative_reliability.hpp"
#include "model/config/yaml_config.hpp"
#include "systems/experiment.hpp"
#include "systems/oike2007/kmeans_colour_diagnosis.hpp"
#include "systems/oike2007/oike_system.hpp"
#include "view/simulation_view.hpp"

namespace saccade::systems::oike2007 {

/// Per-frame record of one run (index k = frame k at t_k = k / frame_rate).
struct OikeRun {
  std::vector<std::array<Eigen::Vector2d, 2>> centre;   ///< tracker centre per camera [px]
  std::vector<std::array<Eigen::Vector2d, 2>> angles;   ///< pan, tilt per camera [rad], the units' true angles
  /// The angles the controller read (world.imperfections.pan_tilt_readout); empty: = angles.
  std::vector<std::array<Eigen::Vector2d, 2>> readout_angles;
  std::vector<std::array<Eigen::Vector2d, 2>> s;        ///< target angle offsets per camera [rad]
  std::vector<std::array<Eigen::Vector2d, 2>> truth_px; ///< true projection of the target centre [px]
  std::vector<std::array<double, 2>> reliability, size_px, focal_length, focus_distance, true_distance;
  std::vector<double> weight, constrained;
  std::vector<std::array<double, 2>> status;            ///< tracker status per camera (0 ok)
  std::vector<double> lost;                             ///< the lost-target rule's state (1 LOST)
  std::vector<std::array<Eigen::Vector2d, 2>> rate_command;  ///< the units' commands [rad/s]
  std::vector<std::array<Eigen::Vector2d, 2>> rates;    ///< the units' measured rates [rad/s]
  std::vector<std::array<cv::Mat, 2>> frames;           ///< kept frames (only the strip frames; others empty)
  /// With config.fixed_threshold: the fixed colour-threshold observers' centres [px] and status
  /// (0 found, 1 lost) per camera; empty otherwise.
  std::vector<std::array<Eigen::Vector2d, 2>> fixed_centre;
  std::vector<std::array<double, 2>> fixed_status;
  /// With auto exposure or white balance: the sensor gains (R, G, B) each camera applied; empty otherwise.
  std::vector<std::array<Eigen::Vector3d, 2>> gains;
  /// With config.fixed_threshold (the illumination comparison): the K-means tracker's colour
  /// model against the head's true colours, per frame and camera (kmeans_colour_diagnosis.hpp).
  std::vector<std::array<KMeansColourRecord, 2>> kmeans_colours;
};

/// Runs the system for `method` and records every frame; frames listed in keep_frames are copied.
/// With `live`, the run is also published to that live view (OikeLiveView, every frame).
[[nodiscard]] OikeRun run_oike_system(const OikeSystemConfig& config, const OikeScene& scene,
                                      estimation::kmeans::CouplingMethod method, const std::vector<int>& keep_frames,
                                      view::SimulationView* live = nullptr);

/// Whose geometry Table 1 is measured with. kSystem: the paper's measure, made by the system
/// itself, through the controller's camera model at the angles it read (summary `table1`).
/// kTruth: through the world's true cameras at the units' true angles (`table1_truth`). The two
/// agree without world.imperfections (calibration error, angle readout).
enum class Table1Measure { kSystem, kTruth };
/// Table 1's error per frame: signed angle between the epipolar-plane normals of the two cameras'
/// optical axes [rad] (model::optics::epipolar_plane_normal_angle), the baseline between the
/// measure's optical centres.
[[nodiscard]] std::vector<double> optical_axis_plane_error(const OikeSystemConfig& config, const OikeRun& run,
                                                           Table1Measure measure = Table1Measure::kSystem);
/// Whether pixel p lies in the camera's image, and in its central third. Pixel centres are at
/// integers, so the image spans [-0.5, W - 0.5) and its central third [W/3 - 0.5, 2W/3 - 0.5)
/// (the same in v); NaN is outside both.
[[nodiscard]] bool in_image(const OikeSystemConfig& config, const Eigen::Vector2d& p);
[[nodiscard]] bool in_central_third(const OikeSystemConfig& config, const Eigen::Vector2d& p);
/// Fraction of frames in which the true target centre lies in the central third of both images.
[[nodiscard]] double central_third_fraction(const OikeSystemConfig& config, const OikeRun& run);
/// Oike et al. Sec. 3's comparison on one run with config.fixed_threshold: for "kmeans" (the
/// tracker that drives the loop) and "fixed_threshold" (the observer on the same frames), over
/// both cameras: error_px {mean, max} = |centre - truth_px|; on_target_fraction, the share of
/// (frame, camera) with that error at most true_radius_px[k][camera] (the head's image radius);
/// central_third_fraction, the share of frames in which the tracker's centre is on target and
/// in the central third in both images; and for the fixed tracker lost_fraction (its status).
/// Also truth_central_third_fraction, the loop's (central_third_fraction()).
/// @throws std::invalid_argument if the run has no fixed-threshold record or sizes differ.
[[nodiscard]] nlohmann::json tracker_comparison(const OikeSystemConfig& config, const OikeRun& run,
                                                const std::vector<std::array<double, 2>>& true_radius_px);
/// The Sec. 6.1 figures of one run (one method), as summary.json carries them per method:
/// {"table1": {avg_deg, dev_deg}, "table1_target_lines": {...}, "table1_truth": {...}, "table2": {"horizontal":
/// {...}, "vertical": {...}}, "central_third_fraction": x}. Uses run.angles, centre, s,
/// focal_length and truth_px. Also what `saccade run` kind oike2007 reports from its own
/// ground truth (systems/runs/oike2007_run.cpp).
[[nodiscard]] nlohmann::json pendulum_figures(const OikeSystemConfig& config, const OikeRun& run);

std::unique_ptr<Experiment> make_oike2007_pendulum_experiment(const model::config::ConfigNode& root);
std::unique_ptr<Experiment> make_oike2007_head_experiment(const model::config::ConfigNode& root);
std::unique_ptr<Experiment> make_oike2007_zoom_focus_experiment(const model::config::ConfigNode& root);

/// Fig. 12's measures for one camera at one instant: the pinhole image of the ball's diameter,
/// size = f D / (z delta) [px], and the thin lens's blur-circle diameter at the ball,
/// blur = c(z) / delta [px] (ThinLens::circle_of_confusion with f, the config's F and the
/// in-focus distance a, at least 1.01 f), for ball diameter D, focal length f [m], in-focus
/// distance a [m] and the ball's distance z [m].
struct Fig12Measures {
  double size_px = 0.0, blur_px = 0.0;
};
[[nodiscard]] Fig12Measures fig12_measures(const OikeSystemConfig& config, double ball_diameter, double focal_length,
                                           double focus_distance, double distance);
/// Fig. 12's measures in a rendered frame (docs/oike2007.md, "Zoom and focus measured in
/// images"), by the edge-spread method (estimation::measure_edge_spread) about the ball's true
/// image centre `centre`, starting from the rim radius size_px / 2 (the analytic size): the
/// rim diameter from `frame`'s edge, and the blur-disc diameter from the edge's spread beyond
/// that of `sharp`, the same frame rendered without lens blur (same pose, zoom, motion,
/// shading and noise): d = 4 sqrt(var - var_sharp - 1/12), 1/12 px^2 the renderer's disc
/// kernel's pixel area (estimation::kRendererKernelVariancePx2). Frames are CV_8UC3 BGR,
/// linearised first (DN^gamma of the config's sensor) and turned grey. NaN where the rim cannot
/// be measured (off the image, no contrast).
struct Fig12ImageMeasures {
  double size_px = std::numeric_limits<double>::quiet_NaN();
  double blur_px = std::numeric_limits<double>::quiet_NaN();
};
[[nodiscard]] Fig12ImageMeasures fig12_image_measures(const OikeSystemConfig& config, const cv::Mat& frame, const cv::Mat& sharp,
                                                      const Eigen::Vector2d& centre, double size_px);
/// oike2007_focus_calibration: writes focus_table.yaml from calibrate_focus_table.
std::unique_ptr<Experiment> make_oike2007_focus_calibration_experiment(const model::config::ConfigNode& root);

}  // namespace saccade::systems::oike2007
