// `saccade run CONFIG.yaml [--duration S] [--out DIR] [--clock wall|lockstep] [--view [HOST:PORT]]`: runs a system's
// blocks in the fixed-rate loop against its devices and writes log.csv, loop_stats.json,
// summary.md and summary.json into DIR. Ctrl-C stops the motors, flushes the log and prints the
// stats. --clock lockstep runs the loop on the simulated world's clock (simulated devices only;
// hw/run/run_clock.hpp). DIR is built aside and swapped in when the run ends
// (model/io/atomic_output.hpp): a run that fails to start leaves DIR as it was; a run that
// safe-stopped keeps what it wrote (run.log, log.csv, summary.json with its stop_reason: the
// record of what happened) and then fails (hw::LoopSafeStopped). --view serves
// the live view (docs/live-view.md; loopback only unless --view-any-address).
#include <fmt/format.h>

#include <filesystem>

#include "apps/cli_numbers.hpp"
#include "apps/commands.hpp"
#include "apps/view_options.hpp"
#include "model/config/input_limits.hpp"
#include "model/io/atomic_output.hpp"
#include "hw/run/supervised_loop.hpp"
#include "systems/runs/loop_run.hpp"

namespace saccade::apps {

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run a system at a fixed rate against its devices");
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto duration = std::make_shared<double>(0.0);
  auto clock = std::make_shared<std::string>("wall");
  cmd->add_option("config", *config, "Run config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--duration", *duration, "Seconds to run (default: the config's duration_s)")
      ->check(finite_number(0.0, model::config::kMaxDuration, /*open_min=*/true));
  cmd->add_option("--out", *out, "Output folder (default: out/<config name>)");
  cmd->add_option("--clock", *clock,
                  "wall: real time (default); lockstep: the simulated world's time (simulated devices only)")
      ->check(CLI::IsMember({"wall", "lockstep"}));
  const auto view = add_view_options(*cmd);
  cmd->callback([config, out, duration, clock, view, &exit_code] {
    const auto run = systems::load_loop_run(*config, hw::parse_run_clock(*clock));
    if (view->requested()) {
      view->apply(run->live_view_options());
      run->enable_live_view(true);
    }
    const std::filesystem::path dir =
        out->empty() ? std::filesystem::path("out") / std::filesystem::path(*config).stem() : std::filesystem::path(*out);
    model::io::StagedFolder staged(dir);
    try {
      run->run(staged.path(), *duration > 0.0 ? std::optional<double>(*duration) : std::nullopt);
    } catch (const hw::LoopSafeStopped&) {
      staged.commit();
      fmt::print("results of the safe-stopped run in {}\n", dir.string());
      throw;
    }
    staged.commit();
    fmt::print("results in {}\n", dir.string());
    exit_code = 0;
  });
}

}  // namespace saccade::apps
