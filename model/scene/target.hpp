// Targets the renderer draws: ellipsoids (semi-axes in the object frame O, parallel to W)
// whose albedo is a function of the surface normal, so a small closed-form shape carries a
// realistic colour distribution.
//
//   kFlower  Zhao et al. IV: the artificial red rose, 6 x 6 x 7 mm (semi-axes 3, 3.5, 3 mm;
//            7 mm tall). Petal folds give hues within about +-12 deg of red, saturation
//            0.65-0.95, value 0.45-0.95.
//   kDoll    Oike et al. 6.1: a multi-coloured doll (skin-coloured head, red top, blue
//            bottom, by height on the body).
//   kHead    Oike et al. 6.2: a human head, skin-coloured face towards -z (the cameras), dark
//            hair on the top and back.
//   kSolid   one colour everywhere (the ball of Oike et al. 6.3; point sources in tests).
//   kChecker black and white squares of side 1/4 in the unit-sphere coordinates x and y (seen
//            from the cameras, squares of a quarter semi-axis): sharp edges for sharpness,
//            motion-blur and defocus tests.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

namespace saccade::model::scene {

enum class TargetPattern { kSolid, kFlower, kDoll, kHead, kChecker };

/// @throws std::invalid_argument for an unknown name ("solid", "flower", "doll", "head",
/// "checker").
TargetPattern target_pattern_from_string(const std::string& name);

class EllipsoidTarget {
 public:
  /// @param semi_axes  ellipsoid semi-axes along W x, y, z [m], all > 0
  /// @param pattern    albedo pattern
  /// @param solid_hsv  colour of kSolid (H deg, S, V)
  /// @param emission   radiance added independently of lighting (1 = white at the reference
  ///                   exposure), for point sources
  /// @throws std::invalid_argument naming the field
  EllipsoidTarget(Eigen::Vector3d semi_axes, TargetPattern pattern, Eigen::Vector3d solid_hsv = {0, 0, 1},
                  double emission = 0.0);

  [[nodiscard]] const Eigen::Vector3d& semi_axes() const { return semi_axes_; }
  [[nodiscard]] double bounding_radius() const { return semi_axes_.maxCoeff(); }
  [[nodiscard]] double emission() const { return emission_; }
  [[nodiscard]] TargetPattern pattern() const { return pattern_; }
  /// Linear RGB albedo in [0, 1] at the surface point with unit-sphere coordinates `n_O`
  /// (the point on the unit sphere that the ellipsoid maps to it).
  [[nodiscard]] Eigen::Vector3f albedo(const Eigen::Vector3d& n_O) const;

  /// The rose of Zhao et al. IV (6 x 6 x 7 mm).
  static EllipsoidTarget zhao2011_flower();

 private:
  Eigen::Vector3d semi_axes_;
  TargetPattern pattern_;
  Eigen::Vector3f solid_rgb_;
  // The constant colours of the piecewise patterns (doll: head, top, bottom; head: face, hair),
  // converted once (albedo() is called for every ray that hits).
  std::array<Eigen::Vector3f, 3> piece_rgb_{};
  double emission_;
};

}  // namespace saccade::model::scene
