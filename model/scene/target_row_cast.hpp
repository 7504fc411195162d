// Fast mode's ray cast of an ellipsoid target along one pixel row, 8 pixels at a time in float
// with AVX2 and FMA (chosen at run time): the same rays, intersection, normal and Lambertian
// shade as SceneRenderer::composite_target's double-precision loop for a pinhole camera
// (renderer.hpp, step 3), with the albedo looked up per hit ray as there; the flower's albedo
// (EllipsoidTarget::albedo, the one definition) is evaluated 8 rays at a time in float.
#pragma once

#include <Eigen/Core>

#include "model/scene/target.hpp"

namespace saccade::model::scene {

/// One sub-exposure instant of one target, in the target's unit-sphere coordinates.
struct TargetInstant {
  Eigen::Matrix3d M;         ///< scaled world ray of pixel (u, v): M (u, v, 1)
  Eigen::Vector3d o;         ///< camera centre, (c - p) / a
  Eigen::Vector3d inv_axes;  ///< 1 / a
  Eigen::Vector3d light;     ///< unit vector towards the light (W)
  Eigen::Vector2d centre;    ///< bounding disc centre [px]
  double cull2;              ///< squared bounding disc radius [px^2]
  double illumination, ambient, emission;
};

/// Whether target_row_cast can run on this CPU (AVX2 and FMA).
bool target_row_cast_available();

/// Adds the target's ss x ss rays a pixel of image row `row`, columns [col0, col0 + width), to
/// `layer` (premultiplied RGB, 3 floats a pixel) and `alpha`, each hit ray weighing `weight`.
void target_row_cast(const EllipsoidTarget& shape, const TargetInstant& instant, int row, int col0, int width, int ss,
                     float weight, float* layer, float* alpha);

namespace internal {
/// EllipsoidTarget::albedo of the flower pattern at 8 unit-sphere points (x, y, z) in float
/// (AVX2 and FMA), written to r, g, b: the azimuth's cosine and sine as x / rho and z / rho and
/// the petal's cos(5 azimuth + 4 y) from them and sin y, cos y (no atan2 or cos call a ray).
/// @throws std::logic_error where target_row_cast_available() is false.
void flower_albedo8(const float* x, const float* y, const float* z, float* r, float* g, float* b);
}  // namespace internal

}  // namespace saccade::model::scene
