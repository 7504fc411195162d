// The measured counterpart of Zhao et al.'s measurement error (eq. (1)-(3)) for the depth-of-
// field sweep (dof_sweep.hpp): from the vision front end's blob of each rendered frame, per
// camera and depth, the image-plane error and the error referred to the object, the measured
// well-focused camera (eq. (6) on measured errors) and where it changes.
//
// Eq. (1) is the sum of two lengths on the sensor: the blur-circle diameter and the
// quantisation error 2 delta / sqrt(pi) (the diameter of the disc of a pixel's area). The
// measured image-plane error of camera i at depth z, over K frames (noise seeds) k, is the
// same sum of two lengths measured in the frames [px]:
//
//   blur term      d_blur = 4 sqrt(max(0, var_blurred - var_sharp - 1/12))   (estimation/blur_measure.hpp;
//                  1/12 px^2: the renderer's disc kernel's pixel area, docs/renderer.md)
//                  from the flower's intensity second moments in the raw frame (mean over k)
//                  against those of the same frame rendered without lens blur (the ground truth
//                  of the image the lens did not blur): the blur disc's diameter;
//   centroid term  2 s_c,  s_c = sqrt(mean_k |r_k - mean r|^2),  r_k = c_k - c*_k
//                  the diameter of the scatter circle of eq. (11)'s centroid c_k about the
//                  true projection c*_k of the flower's centre (ground truth), over frames
//                  that place the flower at different sub-pixel positions: the quantisation
//                  and the noise; the bias |mean r| (the shading's: the lit side passes eq. (8)
//                  more) is reported apart, eq. (1) has no term for it;
//
//   eps_meas(z) = d_blur + 2 s_c,          E_meas(z) = eps_meas(z) delta Z(z)          (eq. (2)-(3))
//
// with Z(z) = z (1/f - 1/a) of eq. (2). Reported beside it: the centroid term alone referred
// to the object, E_c = 2 s_c delta Z (what the blur leaves of the tracker's scatter), and the
// blob's size against the truth, |d_blob - d_sharp| with d = 2 sqrt(mean_k M0_k / pi) (eq. (9)'s
// M0, with and without lens blur): how far the blur moves the thresholded blob's outline.
// A camera is not measured at a depth where the object protrudes from the image in any of the
// K frames (the blob touches the border, n_b > 0 of eq. (12): eq. (5)'s measured counterpart)
// or is not seen in all of them (M0 < min_mass); eq. (6)'s arg min runs over the measured
// cameras only.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <vector>

#include "model/optics/thin_lens.hpp"

namespace saccade::systems::zhao2011 {

/// What the front end measured in one frame of one camera.
struct DofFrame {
  double mass = 0.0;        ///< M0 with the lens blur (eq. (9))
  double sharp_mass = 0.0;  ///< M0 of the same frame rendered without lens blur
  Eigen::Vector2d centroid = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());  ///< eq. (11) [px]
  Eigen::Vector2d truth = Eigen::Vector2d::Zero();  ///< c*: the true projection of the flower's centre [px]
  double border = 0.0;      ///< n_b (eq. (12)) of the blurred frame
  double variance = std::numeric_limits<double>::quiet_NaN();        ///< intensity variance with the lens blur [px^2]
  double sharp_variance = std::numeric_limits<double>::quiet_NaN();  ///< the same without it [px^2]
};

/// One camera at one depth: the measurement and the model next to it.
struct DofCell {
  int camera = 0;                       ///< 1..4
  double depth = 0.0;                   ///< z [m] on the head's axis
  int frames = 0;                       ///< K
  bool measured = false;                ///< seen in every frame, no protrusion
  bool protrudes = false;               ///< n_b > 0 in some frame
  double blob_diameter_px = 0.0;        ///< d_blob
  double sharp_diameter_px = 0.0;       ///< d_sharp
  double blob_growth_px = 0.0;          ///< |d_blob - d_sharp|
  double blur_px = 0.0;                 ///< d_blur
  double centroid_rms_px = 0.0;         ///< sqrt(mean_k |r_k|^2)
  double centroid_bias_px = 0.0;        ///< |mean r|
  double centroid_scatter_px = 0.0;     ///< s_c
  double image_error_px = 0.0;          ///< eps_meas
  double error_m = 0.0;                 ///< E_meas [m]
  double centroid_error_m = 0.0;        ///< E_c = 2 s_c delta Z [m]
  double model_blur_px = 0.0;           ///< eq. (1)'s first term / delta
  double model_error_m = 0.0;           ///< E_i(z), eq. (3)
};

/// Measures one camera at one depth (the file comment); `min_mass` is the M0 that counts as
/// seen, `model_error_m` E_i(z) of eq. (3) for the same camera.
/// @throws std::invalid_argument if frames is empty or pixel_pitch <= 0
[[nodiscard]] DofCell measure_dof_cell(int camera, double depth, const std::vector<DofFrame>& frames,
                                       const model::optics::ThinLens& lens,
                                       double pixel_pitch, double min_mass, double model_error_m);

/// Eq. (6) on measured errors: the measured camera with the smallest `error` (E_meas, or E_c)
/// at one depth (ties: the lowest number); empty if no camera was measured.
[[nodiscard]] std::optional<int> measured_well_focused_camera(const std::vector<DofCell>& cells_at_depth,
                                                              double DofCell::*error = &DofCell::error_m);

/// A change of the measured well-focused camera between two sweep depths.
struct DofTransition {
  double z = 0.0;  ///< [m]: where E_from = E_to, linearly interpolated between the two depths
                   ///< when both cameras were measured at both; else their midpoint
  int from = 0, to = 0;
  bool interpolated = false;
};

/// Every change of the measured well-focused camera along the sweep. `cells[j]` are the
/// cells of depth j (ascending depths); a depth without a measured camera is skipped.
[[nodiscard]] std::vector<DofTransition> measured_transitions(const std::vector<std::vector<DofCell>>& cells,
                                                            double DofCell::*error = &DofCell::error_m);

}  // namespace saccade::systems::zhao2011
