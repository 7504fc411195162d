// Reading of the camera keys shared by the zhao2011 and oike2007 run kinds.
#include "hw/run/camera_set_config.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "hw/camera/camera_uri.hpp"
#include "hw/clock.hpp"
#include "hw/sim/sim_frame_source.hpp"

namespace saccade::hw {

bool CameraSetConfig::any_simulated() const {
  for (const auto& c : cameras) {
    if (c.uri.rfind("sim:", 0) == 0) return true;
  }
  return false;
}

CameraSetConfig read_camera_set_config(const model::config::ConfigNode& root, const std::vector<std::string>& names,
                                       const std::string& why, double loop_period) {
  CameraSetConfig out;
  for (const model::config::ConfigNode& c : root.children("cameras")) {
    const auto uri = c.get<std::string>("uri");
    // A malformed URI is a config error now, not a device error after other devices opened.
    c.build("uri", [&] { (void)camera::parse_camera_uri(uri); });
    out.cameras.push_back({c.get<std::string>("name"), uri});
  }
  std::string listed;
  for (size_t i = 0; i < names.size(); ++i) listed += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  for (const std::string& name : names) {
    int found = 0;
    for (const auto& c : out.cameras) found += c.name == name ? 1 : 0;
    if (found != 1 || out.cameras.size() != names.size()) {
      root.fail("cameras", fmt::format("must name exactly {} ({})", listed, why));
    }
  }
  if (const auto s = root.optional_child("camera_set")) {
    const std::string policy = s->get_or<std::string>("policy", "reuse_last");
    if (policy == "reuse_last") {
      out.options.policy = camera::MissingFramePolicy::kReuseLast;
    } else if (policy == "fail") {
      out.options.policy = camera::MissingFramePolicy::kFail;
    } else {
      s->fail("policy", "must be reuse_last or fail");
    }
    out.options.max_stale_cycles = s->get_or<int>("max_stale_cycles", 0);
    if (out.options.max_stale_cycles < 0) s->fail("max_stale_cycles", "must be >= 0");
    const double timeout = s->get_or<double>("first_frame_timeout_s", 2.0);
    if (!(timeout >= 0.0)) s->fail("first_frame_timeout_s", "must be >= 0");
    out.options.first_frame_timeout = std::chrono::milliseconds(std::llround(timeout * 1e3));
    // Below one period: the reads sit that long after the frames (a whole period more is the
    // same phase, one frame older).
    if (s->has("align_s")) out.align_s = s->get_in<double>("align_s", 0.0, loop_period);
    // Compared in whole nanoseconds, as the loop holds both: an align_s a fraction of a
    // nanosecond below the period would otherwise pass here and fail at the loop's start.
    if (out.align_s && from_seconds(*out.align_s) >= from_seconds(loop_period)) {
      s->fail("align_s", fmt::format("must be below the loop period {:.6g} s, got {:.6g}", loop_period, *out.align_s));
    }
  }
  return out;
}

nlohmann::json camera_uri_figures(const CameraSetConfig& config) {
  nlohmann::json uris = nlohmann::json::object();
  for (const auto& c : config.cameras) uris[c.name] = c.uri;
  return uris;
}

nlohmann::json camera_set_figures(const camera::FrameSet& set, std::optional<double> align_s, bool aligned) {
  return {{"reads", set.cycles()},
          {"reads_with_stale_frames", set.stale_cycles()},
          {"worst_skew_s", to_seconds(set.worst_skew())},
          {"align_s", align_s ? nlohmann::json(*align_s) : nlohmann::json(nullptr)},
          {"aligned", aligned}};
}

nlohmann::json sim_render_figures(const camera::CameraSetDevice& cameras) {
  std::uint64_t frames = 0;
  double cpu_s = 0.0, due_per_s = 0.0;
  for (int i = 0; i < cameras.size(); ++i) {
    const auto* sim = dynamic_cast<const sim::SimFrameSource*>(&cameras.source(i));
    if (!sim) return nullptr;
    frames += sim->frames_rendered();
    cpu_s += sim->render_cpu_seconds();
    due_per_s += 1.0 / to_seconds(sim->due_time(1) - sim->due_time(0));
  }
  const double per_frame = frames > 0 ? cpu_s / static_cast<double>(frames) : 0.0;
  return {{"frames", frames},
          {"cpu_s", cpu_s},
          {"cpu_s_per_frame", per_frame},
          {"frames_due_per_s", due_per_s},
          {"cores_for_every_frame", per_frame * due_per_s}};
}

}  // namespace saccade::hw
