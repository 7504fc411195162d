// The hue-extraction errors of the background alone (docs/zhao2011.md section 5, "Demosaic
// fringes"): how many pixels eq. (8) selects in each camera's frame when the flower is taken
// out of the scene. At a hard edge between two background patches the bilinear demosaic takes
// a pixel's R from one patch and its G and B from the other, and some such pixels pass eq. (8)
// as red; a lens PSF and an optical low-pass filter (world.imperfections.optics) soften the
// edges and should lower the count. summary.json's `background_fringe_pixels`.
#pragma once

#include <array>

#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems::zhao2011 {

/// Per camera (index = number - 1) the mean of M0 (eq. (9)) over the whole frame, over a 3 x 3
/// grid of head poses, the run's start angles (start_angles) + {-spread, 0, spread} in pan and
/// in tilt (which patch edges a camera sees depends on where it looks: one pose is one sample of
/// the background), `frames` frames each (each its own sensor noise). Rendered by the system's
/// camera blocks through the world's head, with the config's background, light, optics and noise
/// and without the flower.
/// @throws std::invalid_argument if frames < 1 or spread < 0.
[[nodiscard]] std::array<double, 4> background_fringe_pixels(const Zhao2011Config& c, int frames = 4, double spread = 0.1);

}  // namespace saccade::systems::zhao2011
