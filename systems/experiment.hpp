// An experiment is what `saccade simulate CONFIG.yaml` runs: a system's diagram, its inputs and
// its analysis, configured by one YAML file whose `experiment:` key names the kind. Loading
// reads and validates the whole file first (unknown keys are errors), so nothing runs on a
// half-understood config.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/config/yaml_config.hpp"
#include "view/live_view_options.hpp"

namespace saccade::systems {

/// An experiment serves a live view when asked and its system has one (view::LiveViewRequest:
/// `saccade simulate --view`, the config's `view:` keys; docs/live-view.md).
class Experiment : public view::LiveViewRequest {
 public:
  virtual ~Experiment() = default;
  /// Runs and writes log.csv, PNG plots, summary.md and summary.json into `out_dir`
  /// (created if missing). @throws std::runtime_error on failure.
  virtual void run(const std::filesystem::path& out_dir) const = 0;
  /// Whether run() serves the live view when it is enabled (the system defines one).
  [[nodiscard]] virtual bool has_live_view() const { return false; }

  /// Sharded studies (`saccade simulate CONFIG --shard k/N`, then `--merge DIR...`): an
  /// experiment made of independent runs writes only shard k of N's results (out/shard.json),
  /// and merge_shards combines every shard's shard.json into the summary the unsharded run
  /// writes (its figures; no per-frame logs or strips). Default: not shardable.
  [[nodiscard]] virtual bool supports_shards() const { return false; }
  /// @throws std::logic_error unless supports_shards().
  virtual void run_shard(const std::filesystem::path& /*out*/, int /*index*/, int /*count*/) const {
    throw std::logic_error("this experiment cannot be sharded");
  }
  /// `shards`: the parsed shard.json of every shard. @throws std::runtime_error if they do not
  /// cover the study's runs exactly once; std::logic_error unless supports_shards().
  virtual void merge_shards(const std::vector<nlohmann::json>& /*shards*/, const std::filesystem::path& /*out*/) const {
    throw std::logic_error("this experiment cannot be sharded");
  }
};

/// Reads `config_path`, builds the experiment its `experiment:` key names and checks that
/// every key was understood. @throws model::config::ConfigError naming file and key.
std::unique_ptr<Experiment> load_experiment(const std::string& config_path);

}  // namespace saccade::systems
