// The paper's own parsers build the scene and the heads, so the world and `saccade simulate`
// cannot drift apart; only the choice of cameras and platforms is new here.
#include "systems/runs/simulated_world_config.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "model/scene/background.hpp"
#include "model/scene/target.hpp"
#include "systems/oike2007/oike_system.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"

namespace saccade::systems {

namespace {

using hw::sim::SimCamera;

std::shared_ptr<const hw::sim::PanTiltAngleProvider> platform_of(const WorldCameraConfig& c, const PlatformAngleMap& platforms) {
  const auto it = platforms.find(c.platform);
  if (it == platforms.end() || !it->second) {
    std::string known;
    for (const auto& [name, p] : platforms) known += (known.empty() ? "" : ", ") + name;
    throw std::invalid_argument(fmt::format("world camera '{}': platform '{}' is not a pan-tilt device of this run (has: {})",
                                            c.name, c.platform, known.empty() ? "none" : known));
  }
  return it->second;
}

std::shared_ptr<hw::sim::SimulatedWorld> zhao_world(const model::config::ConfigNode& root, const WorldConfig& w,
                                                    const PlatformAngleMap& platforms, hw::Nanoseconds epoch) {
  const zhao2011::Zhao2011Config c = zhao2011::parse_zhao2011_config(root);
  const auto renderer = zhao2011::scene_renderer(c);  // the simulation boundary's scene
  const auto head = c.world_head;  // the true head (world.imperfections.calibration), else the config's
  std::vector<SimCamera> cameras;
  for (const WorldCameraConfig& wc : w.cameras) {
    int number = 0;
    for (int i = 1; i <= head->camera_count(); ++i) {
      if (wc.camera == std::to_string(i)) number = i;
    }
    if (number == 0) {
      throw std::invalid_argument(fmt::format("world camera '{}': camera '{}' is not one of 1..{} of {}", wc.name, wc.camera,
                                              head->camera_count(), w.scene_file));
    }
    cameras.push_back({wc.name, head, zhao2011::world_camera_render_settings(c, number), platform_of(wc, platforms), nullptr});
  }
  return std::make_shared<hw::sim::SimulatedWorld>(renderer, std::move(cameras), epoch);
}

std::shared_ptr<hw::sim::SimulatedWorld> oike_world(const model::config::ConfigNode& root, const WorldConfig& w,
                                                    const PlatformAngleMap& platforms, double duration,
                                                    hw::Nanoseconds epoch, const LensPositionMap& lenses) {
  const oike2007::OikeSystemConfig c = oike2007::OikeSystemConfig::from_yaml(root);
  const auto truth = model::optics::LensMap::geometric_parfocal(c.zoom.min_focal_length, c.zoom.max_focal_length,
                                                                c.focus.near_distance, c.focus.far_distance);
  const oike2007::OikeScene scene = oike2007::OikeScene::from_yaml(root.child("scene"), duration);
  // The world as simulate's boundary has it: lit by world.imperfections.illumination, and each
  // camera with its optics, response and timing (oike_system.hpp).
  const auto renderer = std::make_shared<const model::scene::SceneRenderer>(oike2007::oike_world_scene(c, scene.scene), c.render);
  std::vector<SimCamera> cameras;
  for (const WorldCameraConfig& wc : w.cameras) {
    int i = -1;
    if (wc.camera == "left") i = 0;
    if (wc.camera == "right") i = 1;
    if (i < 0) {
      throw std::invalid_argument(
          fmt::format("world camera '{}': camera '{}' is not left or right of {}", wc.name, wc.camera, w.scene_file));
    }
    model::scene::CameraRenderSettings p = oike2007::fv_ptz_world_render_settings(c, i);
    std::shared_ptr<const hw::sim::LensStateProvider> lens;
    if (!wc.lens.empty()) {
      const auto it = lenses.find(wc.lens);
      if (it == lenses.end() || !it->second) {
        throw std::invalid_argument(fmt::format("world camera '{}': lens '{}' is not a simulated zoom-focus device of this run",
                                                wc.name, wc.lens));
      }
      lens = std::make_shared<hw::sim::MappedLens>(it->second, truth);
    }
    p.zoom_focus_inputs = lens != nullptr;  // without a lens: fixed zoom and focus (see the header)
    // The world renders through the true unit (world.imperfections.calibration of the paper config).
    cameras.push_back({wc.name, oike2007::fv_ptz_world_head(c, i), p, platform_of(wc, platforms), lens,
                       oike2007::fv_ptz_camera_response(c)});
  }
  return std::make_shared<hw::sim::SimulatedWorld>(renderer, std::move(cameras), epoch);
}

}  // namespace

void check_run_imperfections(const model::config::ConfigNode& root, const model::imperfections::WorldImperfections& w,
                             const RunDrive& drive) {
  const auto world = root.optional_child("world");
  const auto imp = world ? world->optional_child("imperfections") : std::nullopt;
  if (!imp) return;
  constexpr const char* kDriver =
      "is not modelled by `saccade run`: the controller reads and commands the unit through its real driver, so the "
      "readout's resolution and delay and the command latency are those of the protocol and the link (devsim+ptu: "
      "positions of 185.1428 arc-seconds, devsim+dynamixel: 4096 counts per revolution, devsim+visca: the camera's "
      "position units; the simulated link's reply time), and the device simulators add none (saccade simulate models it)";
  if (w.pan_tilt_readout.resolution > 0.0) imp->fail("pan_tilt_readout.resolution", kDriver);
  if (w.pan_tilt_readout.delay > 0.0) imp->fail("pan_tilt_readout.delay", kDriver);
  if (w.command_link.jitter > 0.0) imp->fail("command_link.jitter", kDriver);
  if (w.drive.backlash > 0.0 && !drive.backlash) {
    imp->fail("drive.backlash", fmt::format("is not modelled by `saccade run` here: {} (saccade simulate models it)", drive.why_not));
  }
  constexpr const char* kDeadBand =
      "is not modelled by `saccade run`: the command reaches the unit through its real driver, whose protocol sets the "
      "dead band (devsim+ptu: speeds go out in whole positions per second, and 0 below the unit's base speed; "
      "devsim+dynamixel: position goals, the simulator's position loop has no PWM stage), and the device simulators "
      "add none (saccade simulate models it)";
  if (w.drive.dead_band > 0.0) imp->fail("drive.dead_band", kDeadBand);
}

WorldConfig WorldConfig::from_yaml(const model::config::ConfigNode& node) {
  WorldConfig w;
  w.scene_file = node.resolve_path(node.get<std::string>("scene"));
  for (const model::config::ConfigNode& c : node.children("cameras")) {
    w.cameras.push_back({c.get<std::string>("name"), c.get<std::string>("camera"), c.get<std::string>("platform"),
                         c.get_or<std::string>("lens", "")});
  }
  if (w.cameras.empty()) node.fail("cameras", "must list at least one camera");
  return w;
}

std::shared_ptr<hw::sim::SimulatedWorld> build_simulated_world(const WorldConfig& config, const PlatformAngleMap& platforms,
                                                               double duration, hw::Nanoseconds epoch,
                                                               const LensPositionMap& lenses) {
  const auto doc = model::config::ConfigDocument::load_file(config.scene_file);
  const model::config::ConfigNode root = doc.root();
  const auto experiment = root.get<std::string>("experiment");
  if (experiment == "zhao2011") {
    for (const auto& wc : config.cameras) {
      if (!wc.lens.empty()) throw std::invalid_argument(fmt::format("world camera '{}': Zhao et al.'s lenses are fixed (no `lens:`)", wc.name));
    }
    return zhao_world(root, config, platforms, epoch);
  }
  if (experiment.rfind("oike2007", 0) == 0) return oike_world(root, config, platforms, duration, epoch, lenses);
  root.fail("experiment", fmt::format("'{}' has no simulated world (zhao2011, oike2007_*)", experiment));
}

}  // namespace saccade::systems
