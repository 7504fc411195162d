// The run kinds `saccade run` knows, dispatched on the config's `run:` key.
#include <fmt/format.h>

#include <functional>
#include <map>

#include "systems/runs/run_kinds.hpp"

namespace saccade::systems {

std::unique_ptr<LoopRun> load_loop_run(const std::string& config_path, hw::RunClock clock) {
  using Factory = std::function<std::unique_ptr<LoopRun>(const model::config::ConfigNode&, hw::RunClock)>;
  static const std::map<std::string, Factory> kinds = {
      {"servo_step", make_servo_step_run},
      {"pan_tilt_velocity", make_pan_tilt_velocity_run},
      {"zhao2011", make_zhao2011_run},
      {"oike2007", make_oike2007_run},
  };
  auto doc = model::config::ConfigDocument::load_file(config_path);
  const auto root = doc.root();
  const auto kind = root.get<std::string>("run");
  const auto it = kinds.find(kind);
  if (it == kinds.end()) {
    std::string known;
    for (const auto& [name, factory] : kinds) known += (known.empty() ? "" : ", ") + name;
    root.fail("run", fmt::format("names an unknown run '{}' (known: {})", kind, known));
  }
  auto run = it->second(root, clock);
  if (const auto view = root.optional_child("view")) run->live_view_options().read_yaml(*view);
  doc.check_all_used();
  return run;
}

}  // namespace saccade::systems
