// The pendulum experiment (Sec. 6.1) as a study with uncertainty (issue 13): `runs: N` releases
// of the doll, each varied by `release_variation:` (the release angle, the frame clock's phase
// against the release, the sensor noise), the figures averaged over the runs with a Student-t
// interval, and a `sweep:` that repeats the study with one config key set to each of a list of
// values (an imperfection's size, a delay, a PTU time constant).
//
//   runs: 3                       # default 1 (the paper released the doll three times)
//   release_variation:            # optional; without it the runs differ in sensor noise only
//     seed: 1                     # run r's draws depend on (seed, r) alone
//     theta0: 0.01                # sd of the release angle about scene.trajectory.theta0 [rad]
//     phase: 0.0333               # the release precedes frame 0 by a time uniform in [0, phase) [s]
//   sweep:                        # optional: the study at each value of one key
//     name: calibration           # -> sweep_calibration.csv / .png
//     key: world.imperfections.calibration.scale   # a dotted key this config already has
//     values: [0, 0.5, 1, 2, 3]
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "model/config/yaml_config.hpp"

namespace saccade::systems::oike2007 {

struct ReleaseVariation {
  bool enabled = false;
  std::uint64_t seed = 1;
  double theta0 = 0.0;  ///< sd of the release angle [rad]
  double phase = 0.0;   ///< the release's lead before frame 0 is uniform in [0, phase) [s]
  /// @throws model::config::ConfigError naming file and key.
  static ReleaseVariation from_yaml(const model::config::ConfigNode& node);
};

/// Run r's release: the angle offset [rad] and the lead [s] (both 0 without a variation).
struct Release {
  double theta0_offset = 0.0;
  double lead = 0.0;
};
[[nodiscard]] Release draw_release(const ReleaseVariation& variation, int run);

/// The figures of N runs (each a pendulum_figures-shaped object, numbers at the leaves) as one:
/// every number the mean over the runs; next to every `avg_deg`, for N >= 2, `avg_deg_ci95`:
/// [lo, hi], the 95 % Student-t interval of the mean (systems/run_statistics.hpp). N = 1 gives
/// the run's figures unchanged. @throws std::invalid_argument for no runs or differing shapes.
[[nodiscard]] nlohmann::json aggregate_runs(const std::vector<nlohmann::json>& runs);

struct SweepSpec {
  std::string name;  ///< file stem: sweep_<name>.csv / .png
  std::string key;   ///< dotted key of the config
  std::vector<double> values;
  /// Reads `sweep:`; `root` is the config's root, which must already hold `key` (so a misspelt
  /// key fails here instead of being added and ignored). @throws model::config::ConfigError
  static SweepSpec from_yaml(const model::config::ConfigNode& node, const model::config::ConfigNode& root);
};

/// The config file `file` with `key` set to `value` and its `sweep:` removed, as a document
/// named after `file` (relative paths resolve as in the file). @throws model::config::ConfigError
[[nodiscard]] model::config::ConfigDocument sweep_point_document(const std::string& file, const SweepSpec& sweep, double value);

/// The first sweep value from which Method 2's Table 1 average exceeds both Method 1's and
/// Method 3's at every later value too (NaN if never); averages per method, in sweep order.
[[nodiscard]] double method2_worst_from(const std::vector<double>& values, const std::vector<double>& m1,
                                        const std::vector<double>& m2, const std::vector<double>& m3);

}  // namespace saccade::systems::oike2007
