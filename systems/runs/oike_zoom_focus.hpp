// The zoom-focus part of `saccade run` kind oike2007 (systems/runs/oike2007_run.cpp): Oike et
// al.'s zoom and focus control (Sec. 5, 6.3; the controller's zf_<side> blocks) bound to one
// zoom-focus unit per camera (hw/zoom_focus_uri.hpp), with the measured focal length fed back
// to the tracker and the pixel -> angle conversion, as the lens plants do in simulation.
//
//   zoom_focus:                                  optional; without it the focal length is held
//     left: "devsim+visca:left"                  a zoom-focus URI per camera (a VISCA camera
//     right: "devsim+visca:right"                may be its own pan-tilt unit: the same URI)
//     lens_map: ../oike2007/lens_map.yaml        optional: the lens calibration of the units
//                                                (`saccade identify focus`); default: the
//                                                system config's zoom: / focus: lens
//
// Boundary (per side s): lens device "lens_s" state focal_length -> exported input
// focal_length_s (tracker.focal_length_s and angle_s.focal_length); exported outputs
// focal_length_command_s (zf_s.focal_length_command) and focus_command_s (zf_s.focus_command)
// -> the device's commands. Against a simulated world each devsim+visca camera starts at the
// config's initial zoom and focus, and the world's camera renders with its lens.
// Fig. 12's measures per camera (oike2007::fig12_measures on the world's truth: the ball's
// distance from the optical centre, the true lens) are logged per cycle and summarised.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hw/fixed_rate_loop.hpp"
#include "hw/loop_config.hpp"
#include "hw/sim/simulated_world.hpp"
#include "hw/zoom_focus_loop_device.hpp"
#include "model/config/yaml_config.hpp"
#include "model/diagram_builder.hpp"
#include "model/optics/lens_map.hpp"
#include "systems/oike2007/oike_system.hpp"
#include "hw/run/run_clock.hpp"
#include "systems/runs/simulated_world_config.hpp"

namespace saccade::systems {

class OikeZoomFocus {
 public:
  /// Reads `zoom_focus:` of `root` if present (nullopt otherwise); checks both URIs now (in
  /// lockstep: that they name simulated lenses, run_clock.hpp).
  /// @throws model::config::ConfigError naming the file and key.
  static std::optional<OikeZoomFocus> from_yaml(const model::config::ConfigNode& root, const oike2007::OikeSystemConfig& system,
                                                hw::RunClock clock);

  /// The loop bindings of lens_left / lens_right.
  void add_bindings(hw::LoopConfig& loop) const;
  /// Exports the controller's focal-length inputs and zoom/focus outputs (see the file comment).
  void wire(model::DiagramBuilder& b, const oike2007::OikeControllerPorts& ctl) const;
  /// The two lens devices (unconfigured), and for devsim cameras their true positions for the
  /// world (and each simulated lens set to the system config's initial zoom and focus).
  std::array<std::unique_ptr<hw::ZoomFocusLoopDevice>, 2> make_devices(LensPositionMap& simulated) const;
  [[nodiscard]] const std::array<std::string, 2>& uris() const { return uris_; }

 private:
  std::array<std::string, 2> uris_;
  model::optics::LensMap map_ = model::optics::LensMap({0.0, 1.0}, {0.0}, {0.0});
  double initial_zoom_ = 0.0, initial_focus_ = 0.0;
  hw::DriverDefaults defaults_;  ///< the run clock's (hw::driver_defaults)
};

/// Per-cycle Fig. 12 measures against a simulated world, and their summary.
class Fig12Log final : public hw::CycleObserver {
 public:
  Fig12Log(size_t capacity, const oike2007::OikeSystemConfig& system, std::shared_ptr<const hw::sim::SimulatedWorld> world);
  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx, const std::vector<hw::LoopDevice*>& devices) noexcept override;
  /// Fig. 12's measures under the keys `saccade simulate` writes them for oike2007_zoom_focus:
  /// size_px and blur_px per camera, each first, last, min, max.
  [[nodiscard]] nlohmann::json figures() const;
  /// The world's truth behind them (summary.json's lens_truth): focal_length_m,
  /// focus_distance_m and distance_m (the ball's, from the optical centre) per camera, each
  /// first, last, min, max.
  [[nodiscard]] nlohmann::json lens_figures() const;
  /// log_fig12.csv's text.
  [[nodiscard]] std::string csv() const;

 private:
  struct Row {
    double scene_t;
    std::array<double, 2> distance, focal_length, focus_distance, size, blur;
  };
  using Series = std::array<double, 2> Row::*;
  /// first, last, min, max of each series per camera, keyed by name and side.
  [[nodiscard]] nlohmann::json stats(const std::vector<std::pair<const char*, Series>>& series) const;
  const oike2007::OikeSystemConfig& system_;
  std::shared_ptr<const hw::sim::SimulatedWorld> world_;
  std::array<const hw::sim::SimCamera*, 2> cameras_{nullptr, nullptr};
  std::array<Eigen::Vector3d, 2> centres_;
  double ball_diameter_ = 0.0;
  std::vector<Row> rows_;
};

/// Hands every cycle to two observers.
class TeeObserver final : public hw::CycleObserver {
 public:
  TeeObserver(hw::CycleObserver& a, hw::CycleObserver* b) : a_(a), b_(b) {}
  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx, const std::vector<hw::LoopDevice*>& d) noexcept override {
    a_.on_cycle(r, ctx, d);
    if (b_) b_->on_cycle(r, ctx, d);
  }

 private:
  hw::CycleObserver& a_;
  hw::CycleObserver* b_;
};

}  // namespace saccade::systems
