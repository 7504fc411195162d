// `saccade replay LOG --config RUN.yaml [--out replay.csv] [--salvage]`: runs the inputs logged
// by a `saccade run` (its run.log) back through the same run config's blocks offline, at the
// logged instants, and writes their outputs as CSV, to compare with what ran on the loop or
// to try a changed estimator on recorded data. Every record's CRC-32 is checked: a corrupt
// record stops the replay (naming its index and byte offset) unless --salvage skips it; a log
// whose columns are not the config's diagram's (another run kind or config) is refused.
#include <fmt/format.h>

#include "apps/commands.hpp"
#include "hw/runlog/replay.hpp"
#include "model/io/atomic_output.hpp"
#include "systems/runs/loop_run.hpp"

namespace saccade::apps {

void add_replay_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("replay", "Run a run log's inputs back through a run config's blocks offline");
  auto log = std::make_shared<std::string>();
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("replay.csv");
  auto salvage = std::make_shared<bool>(false);
  cmd->add_option("log", *log, "run.log written by `saccade run`")->required()->check(CLI::ExistingFile);
  cmd->add_option("--config", *config, "The run config whose blocks to replay through")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", *out, "CSV of the replayed outputs")->capture_default_str();
  cmd->add_flag("--salvage", *salvage, "Skip corrupt records (reported) instead of stopping at the first");
  cmd->callback([log, config, out, salvage, &exit_code] {
    model::io::check_output_file(*out);
    const auto run = systems::load_loop_run(*config);
    const auto corrupt = *salvage ? hw::runlog::CorruptRecords::kSkip : hw::runlog::CorruptRecords::kStop;
    const auto result =
        hw::runlog::replay_run_log_file(*log, *run->diagram(), *out, hw::runlog::ReplayTiming::kLoggedCycles, corrupt);
    fmt::print("replayed {} records ({} sample instants) into {}\n", result.records, result.instants, *out);
    if (result.skipped_records > 0) {
      fmt::print(stderr, "saccade replay: --salvage skipped {} corrupt record(s) of {}\n", result.skipped_records, *log);
    }
    exit_code = 0;
  });
}

}  // namespace saccade::apps
