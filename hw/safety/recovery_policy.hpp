// What a run does after a safe stop caused by a lost device link (`safety.recovery:` of a run
// config; docs/safety.md, "Recovery after a lost link"). Off by default: a safe stop ends the
// run, its fault latched, as everywhere else. With max_restarts > 0 the run harness
// (hw/run/supervised_loop.hpp) logs the safe stop, then makes the explicit reset the
// latched fault needs (the supervisor's reset_fault(), each faulted device's reset()),
// configures and activates the devices again (the PTU's start-up sequence, ending halted), and
// resumes the loop on its time base. Only a stop whose device reported "link lost" is
// recovered: a guard or supervisor trip (NaN, a limit, a stalled axis), a loop watchdog or any
// other device fault (a tripped servo watchdog) still ends the run.
//
//   safety:
//     recovery:
//       max_restarts: 100       # restarts in one run (0: off, the default)
//       retry_period_s: 0.25    # wall time between start-up attempts while the link is down
//       max_wait_s: 10.0        # give up (the safe stop stands) after this long without a start
#pragma once

#include <string_view>

#include "model/config/yaml_config.hpp"

namespace saccade::hw::safety {

struct RecoveryPolicy {
  static constexpr long kMaxRestarts = 1'000'000;
  static constexpr double kMaxSeconds = 3600.0;

  long max_restarts = 0;
  double retry_period_s = 0.25;
  double max_wait_s = 10.0;

  [[nodiscard]] bool enabled() const { return max_restarts > 0; }
  /// Whether a device's safe-stop message is a lost link (the drivers' "<driver>: link lost ...").
  [[nodiscard]] static bool is_link_loss(std::string_view message) { return message.find("link lost") != std::string_view::npos; }

  /// Reads the `recovery` mapping. @throws model::config::ConfigError naming file and key.
  static RecoveryPolicy from_yaml(const model::config::ConfigNode& node);
};

}  // namespace saccade::hw::safety
