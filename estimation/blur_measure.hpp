// Measuring a lens's blur in a rendered or recorded image, two ways (docs/zhao2011.md section
// 10, docs/oike2007.md "Zoom and focus measured in images"):
//
// 1. Intensity moments (a blob on a dark, uniform background). Convolution adds variances: an
//    image I = O * K of an object O blurred by a normalised kernel K has, per image axis,
//    var(I) = var(O) + var(K), whatever the object's shape. A uniform disc of diameter d has
//    var(K) = d^2 / 16 per axis ((1/(pi R^2)) int x^2 dA = R^2 / 4). So with the same frame
//    rendered without lens blur (or any sharp image of the same object),
//        d = 4 sqrt(max(0, var_blurred - var_sharp - var_k)),     var = (var_u + var_v) / 2,
//    var_k the kernel's own share beyond the disc: 0 for an ideal disc; the renderer's disc
//    kernel integrates each pixel's area once more (docs/renderer.md, "Pixel integration
//    happens before defocus"), which adds a unit box, var_k = 1/12 px^2
//    (kRendererKernelVariancePx2).
//    The moments are taken inside a disc of radius R about a centre, after subtracting the
//    mean of the ring [R, R + 4] px (the background level, which also removes the positive
//    bias that clipping at 0 DN gives zero-mean read noise).
//
// 2. Edge spread (a disc-shaped object, e.g. a ball, on any background). Along every ray from
//    the object's centre the image crosses the object's rim; each of `sectors` angular sectors
//    is normalised by its own inside and outside levels (the medians of the pixels between
//    R - w and R - w/2 and between R + w/2 and R + w, R the rim radius guess, w the half
//    width), so a shaded object on a textured background still gives an edge running from 1
//    to 0. The normalised samples of all sectors, binned by radius in bins of `bin_px`, form
//    the edge-spread function F(r) (oversampled, as in the slanted-edge method). A sector whose
//    outside band is not uniform (its interquartile range above `max_outside_spread` of the
//    sector's contrast: a background edge next to the rim) or whose contrast is below
//    `min_contrast` is left out. The line
//    spread function is -dF/dr; its mean is the measured rim radius, its variance is
//        var = d^2 / 16 + var_0,
//    d^2/16 being the blur disc's (the LSF of a uniform disc across a straight edge is
//    (2/(pi rho^2)) sqrt(rho^2 - x^2), of variance rho^2 / 4) and var_0 that of the sharp rim
//    (the pixel aperture: 1/12 px^2 for a box pixel in any direction; the renderer's
//    anti-aliased rim and disc kernel add their own, so var_0 is a parameter). The moments are
//    taken from F directly (mean = r0 + int F dr, E[(r - r0)^2] = int 2 (r - r0) F dr over
//    [r0, r1] = [R - w, R + w]), which is less noisy than differentiating F. A rim that curves
//    (radius R) is treated as straight: the error is of order rho^2 / R.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <vector>

namespace saccade::estimation {

/// Background-subtracted intensity moments of a blob.
struct BlobIntensityMoments {
  double flux = 0.0;                                 ///< sum of the background-subtracted values
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();///< [px]
  double variance = 0.0;                             ///< (var_u + var_v) / 2 [px^2]
  double background = 0.0;                           ///< the ring's mean
};

/// Moments of `image` (one channel, CV_8U or CV_32F) inside the disc of `radius` about
/// `centre` (method 1 of the file comment). Pixels outside the image are ignored.
/// @throws std::invalid_argument if the image is empty or has several channels, radius <= 0,
///         or the flux is not positive
[[nodiscard]] BlobIntensityMoments blob_intensity_moments(const cv::Mat& image, const Eigen::Vector2d& centre, double radius);

/// The renderer's disc kernel's share of variance beyond the disc's: a unit box, 1/12 px^2.
inline constexpr double kRendererKernelVariancePx2 = 1.0 / 12.0;

/// d = 4 sqrt(max(0, var_blurred - var_sharp - var_k)) [px] (method 1).
[[nodiscard]] double blur_diameter_from_variances(double variance_blurred, double variance_sharp, double kernel_variance_px2 = 0.0);

/// The edge-spread measurement of a disc-shaped object's rim (method 2 of the file comment).
struct EdgeSpread {
  double rim_radius_px = 0.0;        ///< the LSF's mean: the measured object radius
  double lsf_variance_px2 = 0.0;     ///< var of the LSF
  double blur_diameter_px = 0.0;     ///< 4 sqrt(max(0, var - var_0))
  int sectors_used = 0;              ///< sectors with enough contrast and a uniform outside band
  std::vector<double> radius_px;     ///< bin centres
  std::vector<double> esf;           ///< F(r) per bin (NaN where empty)
};

struct EdgeSpreadParams {
  double half_width_px = 8.0;     ///< w
  int sectors = 16;
  double bin_px = 0.25;
  double min_contrast = 10.0;     ///< smallest |inside - outside| of a sector (image units)
  double max_outside_spread = 0.1;  ///< largest interquartile range of a sector's outside band / its contrast
  /// var_0: the renderer's blurred rim beyond the disc: the pixel coverage (1/12) and the disc
  /// kernel's pixel area (kRendererKernelVariancePx2); a camera's sharp rim: its own value.
  double sharp_variance_px2 = 1.0 / 12.0 + kRendererKernelVariancePx2;
};

/// Measures the rim of the disc-shaped object centred at `centre` with rim radius about
/// `radius` in `image` (one channel, CV_8U or CV_32F; convert colour to grey first).
/// @throws std::invalid_argument if the image is empty or has several channels, radius or the
///         parameters are out of range, or fewer than a quarter of the sectors can be used
[[nodiscard]] EdgeSpread measure_edge_spread(const cv::Mat& image, const Eigen::Vector2d& centre, double radius,
                                             const EdgeSpreadParams& params = {});

}  // namespace saccade::estimation
