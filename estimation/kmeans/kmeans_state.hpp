// The K-means tracker's state (Oike et al. 2007, Sec. 3.1) as an explicit, fixed-size value type:
// target cluster centres f_T(i), the non-target centres f_N(j) used in the last frame, the
// search ellipse (c, Sigma) and the last frame's pixel counts and reliability. A const block keeps
// it in its discrete state through pack()/unpack() (a fixed-length Eigen::VectorXd).
#pragma once

#include <array>
#include <cstddef>

#include <Eigen/Core>

namespace saccade::estimation::kmeans {

/// Most target cluster centres n a state can hold (eq. 1).
inline constexpr int kMaxTargetCentres = 8;
/// Most non-target cluster centres m on the contour a state can hold (eq. 2).
inline constexpr int kMaxNonTargetCentres = 64;
/// Most interior non-target centres a state can hold (an extension beyond the paper, see
/// KMeansTrackerParams::interior_sectors).
inline constexpr int kMaxInteriorCentres = 16;

/// A 5-D feature f = [Y U V x y]^T (Oike et al., Sec. 3.1.1): colour k = [Y U V] in 8-bit levels
/// (OpenCV's COLOR_BGR2YUV coefficients, see yuv.hpp) and position p = [x y] in pixels, x to the
/// right along a row, y down along a column, pixel centres at integer coordinates.
using Feature = Eigen::Matrix<double, 5, 1>;

/// N zero features. Eigen leaves a default-constructed matrix uninitialised, and `std::array{}`
/// does not zero it, so the unused entries of a state would carry indeterminate bits into its
/// packed discrete state (and make two runs of the same config differ).
template <std::size_t N>
[[nodiscard]] std::array<Feature, N> zero_features() {
  std::array<Feature, N> features;
  features.fill(Feature::Zero());
  return features;
}

/// The variable search ellipse (eq. 5): {y : (y - c)^T Sigma^-1 (y - c) <= J}.
struct SearchEllipse {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();           ///< c, px (eq. 8)
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();   ///< Sigma, px^2 (eq. 7)
};

/// Everything the tracker carries from one frame to the next, plus the last frame's outputs.
struct KMeansTrackerState {
  int n_target = 0;      ///< n, number of valid entries of target (1..kMaxTargetCentres)
  int m_non_target = 0;  ///< m, number of valid entries of non_target (0 before the first step)
  /// f_T(i), eq. (1)
  std::array<Feature, kMaxTargetCentres> target = zero_features<kMaxTargetCentres>();
  /// f_N(j) of the last frame, eq. (2)
  std::array<Feature, kMaxNonTargetCentres> non_target = zero_features<kMaxNonTargetCentres>();
  /// Number of valid entries of interior (0 when KMeansTrackerParams::interior_sectors = 0).
  int m_interior = 0;
  /// Interior non-target centres for the next frame: the mean feature of the last frame's
  /// non-target pixels in each angular sector of the search ellipse (not in the paper).
  std::array<Feature, kMaxInteriorCentres> interior = zero_features<kMaxInteriorCentres>();
  SearchEllipse ellipse;        ///< search area for the next frame (and c, the target centre)
  int target_pixels = 0;        ///< e of the last frame: target pixels inside the ellipse
  int ellipse_pixels = 0;       ///< C of the last frame: pixels inside the ellipse
  double reliability = 0.0;     ///< R of the last frame, eq. (10); 0 when no target pixel

  /// Length of the packed vector: [n, m, c(2), Sigma_xx, Sigma_xy, Sigma_yy, e, C, R,
  /// 5 * kMaxTargetCentres target features, 5 * kMaxNonTargetCentres non-target features,
  /// m_interior, 5 * kMaxInteriorCentres interior features].
  static constexpr int kPackedSize =
      10 + 5 * kMaxTargetCentres + 5 * kMaxNonTargetCentres + 1 + 5 * kMaxInteriorCentres;

  /// Writes the state into out (no allocation). @throws std::invalid_argument if
  /// out.size() != kPackedSize.
  void pack(Eigen::Ref<Eigen::VectorXd> out) const;
  /// Convenience: a freshly allocated packed vector.
  [[nodiscard]] Eigen::VectorXd pack() const;
  /// Inverse of pack(). @throws std::invalid_argument if v.size() != kPackedSize or the counts
  /// n, m, m_interior are out of range.
  [[nodiscard]] static KMeansTrackerState unpack(const Eigen::Ref<const Eigen::VectorXd>& v);
};

/// Moves the search ellipse's centre by shift (px), leaving its shape, the target cluster centres,
/// the interior non-target centres (they describe background pixels, which the shift does not
/// move) and the last frame's outputs unchanged: this is how the relaxed epipolar constraint
/// y = w * y_d (Oike et al., eq. 12) acts on the lower-reliability camera's tracker.
[[nodiscard]] KMeansTrackerState shift_ellipse_centre(const KMeansTrackerState& state,
                                                      const Eigen::Vector2d& shift);

}  // namespace saccade::estimation::kmeans
