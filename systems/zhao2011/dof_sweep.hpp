// The depth-of-field sweep of Zhao et al.'s head (issue 13 item 4): the flower held still on the
// head's axis at a list of depths (150-1300 mm in configs/zhao2011/dof_sweep.yaml), K frames
// at each (K noise seeds: the camera blocks seed each frame's noise by its index), rendered by
// the system's own camera blocks (scene_renderer, camera_render_settings of
// zhao2011_definition.hpp) and measured by its own vision front end (estimation::
// ZhaoVisionBlock), once with the lens blur and once from the same frame rendered without it
// (RenderSettings::defocus off, the same noise). The diagram:
//
//   head_angles (0, 0), head_rates (0, 0) --> camera_1..4, camera_sharp_1..4, vision, vision_sharp
//   camera_i --frame--> vision.frame_i          camera_sharp_i --frame--> vision_sharp.frame_i
//
// Within a depth the K frames move the flower across the axis by sub-pixel offsets
// (frame_position in dof_sweep.cpp), so they sample the pixel grid's quantisation.
// The platform does not move (the head at home, the flower on its axis): no servo, no
// controller. Frame k is exposed over [kT - e, kT] with the flower at depth k / K (integer
// division), so every exposure sees one depth; the vision block's output at t_(k+1) is frame
// k's (its one frame of latency).
//
// Config (experiment: zhao2011_dof_sweep; SI units):
//   camera_head, scene.background, camera, render, vision   as for experiment zhao2011
//   sweep: {near_m, far_m, step_m, frames_per_depth}
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

#include "model/config/yaml_config.hpp"
#include "systems/zhao2011/dof_sweep_metrics.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems::zhao2011 {

struct DofSweepConfig {
  Zhao2011Config system;      ///< the imaging part (read_zhao2011_imaging); trajectory set by the sweep
  std::vector<double> depths; ///< z_j [m] on the head's axis, ascending
  int frames_per_depth = 8;   ///< K
};

/// @throws model::config::ConfigError naming file and key.
[[nodiscard]] DofSweepConfig parse_dof_sweep_config(const model::config::ConfigNode& root);

/// The sweep's raw measurements and the truth they are compared with.
struct DofSweepRun {
  std::vector<double> depths;                                    ///< z_j [m]
  std::array<std::vector<std::vector<DofFrame>>, 4> frames;      ///< [camera - 1][j][k], with the truth c*
};

/// Renders and measures the sweep. @throws std::runtime_error on a failed simulation.
[[nodiscard]] DofSweepRun run_dof_sweep(const DofSweepConfig& config);

/// Every camera's cell at every depth: [j][camera - 1].
[[nodiscard]] std::vector<std::vector<DofCell>> dof_cells(const DofSweepConfig& config, const DofSweepRun& run);

}  // namespace saccade::systems::zhao2011
