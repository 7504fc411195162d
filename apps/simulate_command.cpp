// `saccade simulate CONFIG.yaml [--out DIR] [--view [HOST:PORT]]`: runs the experiment the config describes and
// writes log.csv, PNG plots, summary.md and summary.json into DIR. DIR is built aside and
// swapped in at the end (model/io/atomic_output.hpp): a failed run leaves DIR as it was.
// --view serves the live view while it runs, for systems that define one (docs/live-view.md).
// --shard k/N runs only shard k of N of a study made of independent runs (the Oike pendulum's
// runs and sweep points) into DIR/shard.json; --merge DIR... (with the same CONFIG) combines the
// shards' shard.json into DIR's summary, whose figures equal the unsharded run's.
#include <fmt/format.h>

#include <filesystem>
#include <vector>

#include "apps/commands.hpp"
#include "apps/view_options.hpp"
#include "model/io/atomic_output.hpp"
#include "systems/experiment.hpp"
#include "verification/monte_carlo.hpp"

namespace saccade::apps {

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("simulate", "Run a configured experiment in simulation");
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("config", *config, "Experiment config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", *out, "Output folder (default: out/<config name>)");
  auto shard = std::make_shared<std::string>();
  auto merge = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--shard", *shard, "Run only shard k of N of the study's runs (k/N, 0 <= k < N) into DIR/shard.json");
  cmd->add_option("--merge", *merge, "Combine these shard folders (or their shard.json) into DIR's summary")->expected(1, -1);
  const auto view = add_view_options(*cmd);
  cmd->callback([config, out, view, shard, merge, &exit_code] {
    const std::filesystem::path dir =
        out->empty() ? std::filesystem::path("out") / std::filesystem::path(*config).stem() : std::filesystem::path(*out);
    const auto experiment = systems::load_experiment(*config);
    if (!shard->empty() || !merge->empty()) {
      if (!experiment->supports_shards()) throw CLI::ValidationError("--shard/--merge: this experiment is not made of independent runs");
      if (!shard->empty() && !merge->empty()) throw CLI::ValidationError("--shard and --merge exclude each other");
      model::io::StagedFolder staged(dir);
      if (!shard->empty()) {
        const verification::Shard s = verification::parse_shard(*shard);
        experiment->run_shard(staged.path(), s.index, s.count);
      } else {
        std::vector<nlohmann::json> docs;
        for (const std::string& in : *merge) docs.push_back(verification::read_shard_document(in, "shard.json").first);
        experiment->merge_shards(docs, staged.path());
      }
      staged.commit();
      fmt::print("results in {}\n", dir.string());
      exit_code = 0;
      return;
    }
    if (view->requested()) {
      if (!experiment->has_live_view()) {
        throw CLI::ValidationError("--view: this experiment's system has no live view (the oike2007_pendulum, oike2007_head "
                                   "and oike2007_zoom_focus experiments have one; docs/live-view.md)");
      }
      view->apply(experiment->live_view_options());
      experiment->enable_live_view(true);
    }
    model::io::StagedFolder staged(dir);
    experiment->run(staged.path());
    staged.commit();
    fmt::print("results in {}\n", dir.string());
    exit_code = 0;
  });
}

}  // namespace saccade::apps
