// Fast mode's ray cast of an ellipsoid target along one pixel row, 8 pixels at a time in float
// with AVX2 and FMA (chosen at run time): the same rays, intersection, normal and Lambertian
// shade as SceneRenderer::composite_target's double-precision loop for a pinhole camera
// (renderer.hpp, step 3), with the albedo looked up per hit ray as there.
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

}  // namespace saccade::model::scene
