// The measured measurement error of the depth-of-field sweep; see dof_sweep_metrics.hpp.
#include "systems/zhao2011/dof_sweep_metrics.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "estimation/blur_measure.hpp"

namespace saccade::systems::zhao2011 {

namespace {
double equivalent_diameter(double mass) { return 2.0 * std::sqrt(mass / std::numbers::pi); }
}  // namespace

DofCell measure_dof_cell(int camera, double depth, const std::vector<DofFrame>& frames, const model::optics::ThinLens& lens, double pixel_pitch, double min_mass, double model_error_m) {
  if (frames.empty()) throw std::invalid_argument("measure_dof_cell: no frames");
  if (!(pixel_pitch > 0.0)) throw std::invalid_argument("measure_dof_cell: pixel_pitch must be > 0");
  DofCell cell;
  cell.camera = camera;
  cell.depth = depth;
  cell.frames = static_cast<int>(frames.size());
  cell.model_blur_px = lens.circle_of_confusion_eq1(depth) / pixel_pitch;
  cell.model_error_m = model_error_m;
  bool seen = true;
  double mass = 0.0, sharp = 0.0, var = 0.0, sharp_var = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const DofFrame& f : frames) {
    if (f.border > 0.0) cell.protrudes = true;
    if (!(f.mass >= min_mass) || !f.centroid.allFinite()) seen = false;
    if (!std::isfinite(f.variance) || !std::isfinite(f.sharp_variance)) seen = false;
    mass += f.mass;
    sharp += f.sharp_mass;
    var += f.variance;
    sharp_var += f.sharp_variance;
    mean += f.centroid - f.truth;
  }
  const double k = static_cast<double>(frames.size());
  cell.blob_diameter_px = equivalent_diameter(mass / k);
  cell.sharp_diameter_px = equivalent_diameter(sharp / k);
  cell.blob_growth_px = std::abs(cell.blob_diameter_px - cell.sharp_diameter_px);
  cell.measured = seen && !cell.protrudes;
  if (!seen) return cell;
  mean /= k;
  double sq = 0.0, scatter = 0.0;
  for (const DofFrame& f : frames) {
    const Eigen::Vector2d r = f.centroid - f.truth;
    sq += r.squaredNorm();
    scatter += (r - mean).squaredNorm();
  }
  cell.centroid_rms_px = std::sqrt(sq / k);
  cell.centroid_scatter_px = std::sqrt(scatter / k);
  cell.centroid_bias_px = mean.norm();
  cell.blur_px = estimation::blur_diameter_from_variances(var / k, sharp_var / k, estimation::kRendererKernelVariancePx2);
  cell.image_error_px = cell.blur_px + 2.0 * cell.centroid_scatter_px;
  // eq. (2)-(3): the sensor length eps_meas delta referred to the object by Z(z) = z / b.
  const double to_object = pixel_pitch * lens.magnification_ratio(depth);
  cell.error_m = cell.image_error_px * to_object;
  cell.centroid_error_m = 2.0 * cell.centroid_scatter_px * to_object;
  return cell;
}

std::optional<int> measured_well_focused_camera(const std::vector<DofCell>& cells, double DofCell::*error) {
  const DofCell* best = nullptr;
  for (const DofCell& c : cells) {
    if (!c.measured) continue;
    if (!best || c.*error < best->*error || (c.*error == best->*error && c.camera < best->camera)) best = &c;
  }
  if (!best) return std::nullopt;
  return best->camera;
}

std::vector<DofTransition> measured_transitions(const std::vector<std::vector<DofCell>>& cells, double DofCell::*error) {
  std::vector<DofTransition> out;
  const std::vector<DofCell>* previous = nullptr;
  int previous_camera = 0;
  auto find = [](const std::vector<DofCell>& at, int camera) -> const DofCell* {
    for (const DofCell& c : at) {
      if (c.camera == camera) return c.measured ? &c : nullptr;
    }
    return nullptr;
  };
  for (const std::vector<DofCell>& at : cells) {
    const auto camera = measured_well_focused_camera(at, error);
    if (!camera) continue;
    if (previous && *camera != previous_camera) {
      DofTransition t;
      t.from = previous_camera;
      t.to = *camera;
      const double z0 = previous->front().depth, z1 = at.front().depth;
      const DofCell *a0 = find(*previous, t.from), *b0 = find(*previous, t.to), *a1 = find(at, t.from), *b1 = find(at, t.to);
      t.z = 0.5 * (z0 + z1);
      if (a0 && b0 && a1 && b1) {
        // D(z) = E_from - E_to is < = 0 at z0 (from was best) and > = 0 at z1: its linear root.
        const double d0 = a0->*error - b0->*error, d1 = a1->*error - b1->*error;
        if (d1 - d0 > 0.0) {
          t.z = z0 + (z1 - z0) * (-d0) / (d1 - d0);
          t.interpolated = true;
        }
      }
      out.push_back(t);
    }
    previous = &at;
    previous_camera = *camera;
  }
  return out;
}

}  // namespace saccade::systems::zhao2011
