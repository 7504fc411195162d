// `saccade simulate configs/zhao2011/dof_sweep.yaml` (experiment: zhao2011_dof_sweep): the
// wider depth of field of Zhao et al. (Fig. 6, eq. (3)-(7)) measured in rendered images
// (dof_sweep.hpp, dof_sweep_metrics.hpp). Writes into the output folder:
//   dof_measured.csv  per depth and camera: the measured blob diameters, blur term, centroid
//                     rms / bias / scatter, eps_meas, E_meas, and the model's blur and E_i(z)
//   dof_measured.png  E_meas and E_i(z) of the four cameras against depth, and the measured and
//                     the model's well-focused camera
//   summary.json / summary.md  (keys under `dof`; docs/zhao2011.md section 10)
#pragma once

#include <memory>

#include "model/config/yaml_config.hpp"
#include "systems/experiment.hpp"

namespace saccade::systems {

/// @throws model::config::ConfigError naming file and key.
std::unique_ptr<Experiment> make_zhao2011_dof_sweep_experiment(const model::config::ConfigNode& root);

}  // namespace saccade::systems
