// The K-means tracker of Oike et al. (2007), Sec. 3.1 and 4.1: per-pixel classification in the 5-D
// feature space [Y U V x y] against n target and m non-target cluster centres inside a variable
// search ellipse, the ellipse re-fitted to the target pixels every frame, and the tracking
// reliability R. The tracker object holds only parameters; its state is a value passed in and
// returned, so a const block can keep it in its discrete state (see KMeansTrackerState::pack).
#pragma once

#include <span>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "estimation/kmeans/kmeans_state.hpp"

namespace saccade::estimation::kmeans {

/// Parameters of the K-means tracker.
///
/// Distance (Oike et al., eq. 3-4, with the colour/position scaling made explicit):
///   ||f_a - f_b||^2 = w_Y dY^2 + w_U dU^2 + w_V dV^2 + (s_p / rho)^2 (dx^2 + dy^2)
/// with colour differences in 8-bit levels, position differences in px, and rho = sqrt(a b) the
/// geometric-mean semi-axis of the current search ellipse (px). s_p = position_scale is the colour
/// difference (levels) that one ellipse radius of displacement is worth: position only localises
/// (a pixel is compared with the nearest contour samples), so it is deliberately weaker than
/// colour, and measuring it in ellipse radii keeps the trade-off the same at every target size.
///
/// Non-target centres. The paper (Sec. 3.1) takes "the pixels on the variable ellipse contour" as
/// the non-target samples. With contour_sample_spacing_px = 0 the step takes exactly
/// non_target_centres of them at equal parameter angles; with a spacing s > 0 it takes one per s px
/// of contour length, m = clamp(ceil(L / s), non_target_centres, max_non_target_centres), L the
/// ellipse's perimeter (Ramanujan's approximation); s = 1 is the paper's "every contour pixel"
/// bounded by the capacity. interior_sectors > 0 adds an extension beyond the paper for background
/// that lies inside the search ellipse but off its contour: the next frame also uses, as
/// non-target centres, the mean feature of this frame's clear non-target pixels (see
/// interior_min_reliability) in each of K angular sectors around the ellipse centre (sectors with
/// fewer than interior_min_pixels such pixels give none). interior_sectors = 0 is the paper's
/// contour-only sampling.
struct KMeansTrackerParams {
  int non_target_centres = 16;        ///< m, contour samples (the minimum if spacing > 0; 1..kMax...)
  double contour_sample_spacing_px = 0.0;  ///< s, px of contour per sample; 0: fixed m (>= 0)
  int max_non_target_centres = kMaxNonTargetCentres;  ///< cap on m when s > 0 (m..kMax...)
  int interior_sectors = 0;           ///< K, interior non-target sectors (0..kMaxInteriorCentres)
  int interior_min_pixels = 10;       ///< non-target pixels a sector needs for a centre (>= 1)
  /// c: only clear non-target pixels feed the interior centres, those whose complement of eq.
  /// (9)'s ratio, d_T / (d_N + d_T), is at least c (d_N <= (1 - c) / c d_T); 0.5 (the default):
  /// every non-target pixel, the rule as first built; the head configs use 0.6
  /// (docs/oike2007.md, "Illumination: the fix"). ([0.5, 1))
  double interior_min_reliability = 0.5;
  double mass_percent = 99.0;         ///< P of eq. (6), percent in (0, 100)
  Eigen::Vector3d colour_weights{1.0, 1.0, 1.0};  ///< w_Y, w_U, w_V (>= 0, not all 0)
  double position_scale = 16.0;       ///< s_p, 8-bit levels per ellipse radius (>= 0)
  int min_target_pixels = 8;          ///< fewer target pixels than this: TrackStatus::kLost
  double min_semi_axis_px = 3.0;      ///< lower bound on the ellipse's semi-axes (px, > 0)
  int box_kmeans_iterations = 10;     ///< Lloyd iterations of initialise_from_box (>= 1)
};

/// Outcome of one tracking step (real-time path: no exceptions).
enum class TrackStatus {
  kOk,        ///< ellipse and centres updated from this frame
  kLost,      ///< fewer than min_target_pixels target pixels: ellipse and centres kept, R = 0
  kBadFrame,  ///< frame empty or not CV_8UC3, or the state is invalid: state returned unchanged
};

/// Result of KMeansTracker::step.
struct KMeansStepResult {
  KMeansTrackerState state;
  TrackStatus status = TrackStatus::kOk;
};

/// K-means tracker (Oike et al., Sec. 3.1 and eq. 9-10). One step on frame I with input state
/// (f_T, c, Sigma):
///  1. m non-target centres f_N(j): positions c + L [cos, sin](2 pi j / m), L L^T = J Sigma, on the
///     contour of the search ellipse (m fixed, or from the contour length, see
///     KMeansTrackerParams); colours read from I at the nearest pixel (clamped into the image).
///     The state's interior centres (if any) are further non-target centres.
///  2. For every pixel u with (u - c)^T Sigma^-1 (u - c) <= J (C pixels):
///     d_T = min_i ||f_T(i) - f_u||^2 (eq. 3), d_N = min_j ||f_N(j) - f_u||^2 (eq. 4);
///     u is a target pixel iff d_T < d_N; r(u) = d_N / (d_N + d_T) then, else 0 (eq. 9).
///  3. With S the e target pixels: c' = (1/e) sum y (eq. 8), Sigma' = (1/e) sum (y-c')(y-c')^T
///     (eq. 7), eigenvalues raised to at least min_semi_axis_px^2 / J; R = (1/e) sum_u r(u) (eq. 10).
///  4. K-means step: each target centre becomes the mean feature of the target pixels nearest to
///     it (a centre that wins no pixel is kept).
///  5. interior_sectors = K > 0 only: sector k of the ellipse (centre c, equal steps of the
///     atan2-free "diamond angle" of (x - c_x, y - c_y)) with at least interior_min_pixels
///     clear non-target pixels (d_T / (d_N + d_T) >= interior_min_reliability) gives an interior
///     centre, the mean feature of those pixels.
/// The next frame searches the ellipse (c', Sigma', J) and resamples the non-target centres on its
/// contour. Work is restricted to the ellipse's pixels; the step never allocates.
class KMeansTracker {
 public:
  /// @throws std::invalid_argument naming the offending field.
  explicit KMeansTracker(const KMeansTrackerParams& params);

  [[nodiscard]] const KMeansTrackerParams& params() const noexcept { return params_; }
  /// J = -2 ln(1 - P/100) for the configured P.
  [[nodiscard]] double radius_sq() const noexcept { return j_; }
  /// Number of contour samples m the step takes on the search ellipse (c, Sigma) (step 1).
  [[nodiscard]] int contour_samples(const SearchEllipse& ellipse) const noexcept;
  /// Perimeter of the search contour {(y-c)^T Sigma^-1 (y-c) = J} [px], Ramanujan's
  /// approximation pi (3(a+b) - sqrt((3a+b)(a+3b))) with a, b the semi-axes.
  [[nodiscard]] double contour_length(const SearchEllipse& ellipse) const noexcept;

  /// The paper's initialisation (Sec. 3.1): target centres at the given pixels (colours read from
  /// frame), and a circle centred on their centroid c whose contour passes through the background
  /// point b (radius ||c - b||, i.e. Sigma = ||c - b||^2 / J * I).
  /// @throws std::invalid_argument if the frame is not a non-empty CV_8UC3 image, there are no or
  /// more than kMaxTargetCentres target points, a point lies outside the frame, or b == c.
  [[nodiscard]] KMeansTrackerState initialise(const cv::Mat& frame,
                                              std::span<const Eigen::Vector2d> target_points,
                                              const Eigen::Vector2d& background_point) const;

  /// Convenience initialisation from a bounding box: n_target centres found by K-means (farthest-
  /// point seeding, box_kmeans_iterations Lloyd iterations) on the pixels of the ellipse inscribed
  /// in the box, and a search ellipse centred on the box whose contour passes through the box
  /// corners (semi-axes sqrt(2) w/2 and sqrt(2) h/2). Allocates nothing on valid input (it runs
  /// in a fixed-rate loop's first frame); throws only on the input errors below.
  /// @throws std::invalid_argument for a bad frame, a box not inside the frame or smaller than
  /// 2 x 2, or n_target outside 1..kMaxTargetCentres.
  [[nodiscard]] KMeansTrackerState initialise_from_box(const cv::Mat& frame, const cv::Rect& box,
                                                       int n_target) const;

  /// One tracking step (see the class comment). Never throws, never allocates.
  [[nodiscard]] KMeansStepResult step(const cv::Mat& frame,
                                      const KMeansTrackerState& state) const noexcept;

 private:
  KMeansTrackerParams params_;
  double j_ = 0.0;
};

}  // namespace saccade::estimation::kmeans
