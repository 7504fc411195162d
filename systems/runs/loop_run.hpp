// What `saccade run CONFIG.yaml` runs: a system's discrete blocks in the fixed-rate loop
// (hw/fixed_rate_loop.hpp) against devices, real or simulated, configured by one YAML file
// whose `run:` key names the kind. Like experiments, the whole file is read and checked
// before anything moves. (A LoopRun, not a "hardware run": with `sim:` devices and the
// lockstep clock nothing in it is hardware, but it is always the fixed-rate loop.)
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "model/diagram.hpp"
#include "hw/run/run_clock.hpp"
#include "view/live_view_options.hpp"

namespace saccade::systems {

/// A run serves a live view when asked (view::LiveViewRequest: `saccade run --view`, the
/// config's `view:` keys; docs/live-view.md).
class LoopRun : public view::LiveViewRequest {
 public:
  virtual ~LoopRun() = default;
  /// Runs for `duration` seconds (the config's when empty), logging every cycle to run.log
  /// (crash-safe, hw/runlog/), then writes log.csv,
  /// loop_stats.json, summary.md and summary.json into `out_dir`. SIGINT/SIGTERM stop the
  /// loop at the next cycle; the devices are stopped and the log and stats still written.
  /// @throws std::runtime_error naming the device or file on failure.
  virtual void run(const std::filesystem::path& out_dir, std::optional<double> duration) const = 0;
  /// The discrete diagram the loop runs (what `saccade replay` feeds the logged inputs to).
  [[nodiscard]] virtual std::shared_ptr<const model::Diagram> diagram() const = 0;
};

/// Reads the config for a loop on `clock` (run_clock.hpp: with kLockstep a config that names a
/// real device is refused here). @throws model::config::ConfigError naming file and key.
std::unique_ptr<LoopRun> load_loop_run(const std::string& config_path, hw::RunClock clock = hw::RunClock::kWall);

}  // namespace saccade::systems
