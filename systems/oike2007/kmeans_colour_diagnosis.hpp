// What the K-means tracker's colour model holds against the true colours of the walking head in
// a frame (Oike et al. Sec. 3's adaptation claim, the illumination comparison of
// docs/oike2007.md): a per-frame record for the analysis of why the tracker leaves the head under
// the bright window (head_illumination.yaml, kmeans_colours.csv). It measures, it decides nothing.
//
// The head's true image is the ellipse of half-widths (a, b) px about its true projected centre
// (the pinhole image of its x and y semi-axes). Its face and hair pixels are those within 0.8 of
// that ellipse (off the shaded limb) below and above the hairline of the head pattern
// (model/scene/target.cpp: the face is the surface with n_y > -0.55), with a margin: face
// dv > -0.45, hair dv < -0.65, dv = (v - v_c) / b. Colour distances are the colour part of the
// tracker's feature distance of eq. (3)-(4), sqrt(w_Y dY^2 + w_U dU^2 + w_V dV^2) in 8-bit levels
// (docs/kmeans-tracker.md), between the mean YUV of a region and the nearest centre.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>

#include "estimation/kmeans/kmeans_state.hpp"

namespace saccade::systems::oike2007 {

struct KMeansColourRecord {
  Eigen::Vector3d face_yuv = Eigen::Vector3d::Constant(0.0);  ///< mean YUV of the true face pixels
  Eigen::Vector3d hair_yuv = Eigen::Vector3d::Constant(0.0);  ///< mean YUV of the true hair pixels
  int face_pixels = 0, hair_pixels = 0;
  int n_target = 0;
  /// The target centres after the frame: colour (Y, U, V) and position in head half-widths about
  /// the true centre ((x - u_c) / a, (y - v_c) / b).
  std::array<Eigen::Vector3d, estimation::kmeans::kMaxTargetCentres> target_yuv{};
  std::array<Eigen::Vector2d, estimation::kmeans::kMaxTargetCentres> target_position{};
  /// Colour distance of the face's (hair's) mean to the nearest target centre, to the nearest of
  /// the frame's contour samples and to the nearest interior centre (for the next frame; infinite
  /// if none) [levels].
  double face_to_target = 0.0, face_to_contour = 0.0, face_to_interior = 0.0;
  double hair_to_target = 0.0, hair_to_contour = 0.0, hair_to_interior = 0.0;
  int contour_samples = 0;    ///< m of the frame
  int interior_centres = 0;   ///< interior centres for the next frame
  int saturated_samples = 0;  ///< contour samples with Y >= 250 (a clipped window)
  int target_pixels = 0;      ///< e of the frame
  double head_area_px = 0.0;  ///< pi a b
};

/// The record of one frame from the tracker's state after it (`state`), the frame (BGR) and the
/// head's true centre and half-widths [px]. A head outside the image gives zero pixel counts and
/// zero means.
[[nodiscard]] KMeansColourRecord diagnose_kmeans_colours(const cv::Mat& frame,
                                                         const estimation::kmeans::KMeansTrackerState& state,
                                                         const Eigen::Vector2d& head_centre_px, double half_width_px,
                                                         double half_height_px, const Eigen::Vector3d& colour_weights);

}  // namespace saccade::systems::oike2007
