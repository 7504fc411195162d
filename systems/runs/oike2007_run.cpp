// `saccade run` kind oike2007: Oike et al.'s discrete blocks (the stereo K-means tracker with the
// relaxed epipolar constraint, Methods 1/2/3; the pixel -> angle conversion; the per-axis PID
// velocity law, eq. 14-18) in the fixed-rate loop at the frame rate, against a left/right
// camera set (one CameraSetDevice) and two velocity-commanded pan-tilt units (one per camera),
// through the safety supervisor.
//
//   run: oike2007
//   duration_s: 10.0
//   system: ../oike2007/pendulum.yaml        the Oike config (oike_system.hpp): camera geometry,
//                                            tracker, PID gains, frame rate, initial focal length
//   method: 3                                coupling Method 1 | 2 | 3 (Sec. 4)
//   cameras:                                 exactly left and right, any URIs
//     - {name: left, uri: "sim:left"}        (hw/camera/camera_uri.hpp)
//   camera_set: {policy: reuse_last | fail, max_stale_cycles: 0, first_frame_timeout_s: 2}  optional
//   pan_tilt: {left: "ptu:/dev/ttyUSB0", right: "ptu:/dev/ttyUSB1"}   velocity mode
//   zoom_focus: {left: URI, right: URI, lens_map: FILE}   optional (systems/runs/oike_zoom_focus.hpp):
//                                            zoom and focus driven by the zf blocks
//   initial_boxes: {left: [x, y, w, h], right: [x, y, w, h]}   px, the trackers' first-frame
//                                            boxes; required without `world:`, derived from
//                                            the world (the target at t = 0) with it
//   world: {...}                             only for sim: cameras (simulated_world_config.hpp);
//                                            platforms ptu_left / ptu_right, both devsim+ptu:;
//                                            the paper config's world.imperfections act on the
//                                            simulated devices where they apply (drive.backlash:
//                                            the simulated PTUs' play), the rest is refused
//                                            naming the key (check_run_imperfections)
//   status_line: true
//   loop: {...}                              hw/loop_config.hpp (period = 1 / frame_rate)
//   safety: {limit_action, stale_timeout_s, reaction_time_s, stall_time_s, stall_min_rate_rad_s,
//            pan: {...}, tilt: {...}}        velocity-mode supervisor, the same limits for
//                                            both units; also the limits the lost-target rule
//                                            (the system's lost_target:) brakes and moves within
//
// The controller is wired by oike2007::add_oike_controller, the function build_oike_diagram
// uses for the simulation; only the boundary differs. Here the render blocks become the camera
// set (exported frame inputs left / right, stamps left_time / right_time), each PTU plant
// becomes a unit (its state angle -> exported input angle_<side>, rate -> rate_<side>;
// exported output rate_command_<side> -> its rate_command), the tracker gets the unit's angles
// at the frame's exposure (exposure_angles_<side>, with the loop clock's `now` from the
// loop_clock device), the PIDs get v_cam between the frames' exposures (exposure_rate_<side>),
// and the lenses are zoom-focus units driven by the zf blocks (`zoom_focus:`,
// oike_zoom_focus.hpp) or, without it, held at the config's zoom.initial_focal_length
// (docs/oike-hardware-run.md).
//
// Against a simulated world the run points each simulated unit at the target's position at
// t = 0 before anything starts (the simulation's initial angles, aim_at), derives each
// tracker's box from the target's projection there (oike_initial_box), and sets the scene's
// epoch when the loop starts. Writes run.log (crash-safe, every cycle's exported
// inputs and outputs), log.csv, loop_stats.json, summary.md/json; against a world, summary.json
// also carries the simulation's Sec. 6.1 figures (table1, table1_target_lines, table2,
// central_third_fraction, keyed method<N> as `saccade simulate` writes them) computed by
// oike2007::pendulum_figures from the run's ground truth: the units' true angles and the
// target's true pixel per cycle. --clock lockstep (run_clock.hpp) runs all of it on the world's
// clock; the config must then name only sim: cameras and simulated units (devsim+ptu:,
// devsim+visca:, devsim+visca-ip:), and with zoom_focus: the VISCA cameras' lenses move on it too.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "estimation/exposure_state.hpp"
#include "hw/camera/camera_set_device.hpp"
#include "hw/camera/camera_uri.hpp"
#include "hw/clock.hpp"
#include "hw/devsim/devsim_pan_tilt.hpp"
#include "hw/devsim/ptu_simulator.hpp"
#include "hw/devsim/visca_devsim.hpp"
#include "hw/visca/visca_uri.hpp"
#include "hw/pan_tilt_loop_device.hpp"
#include "hw/pan_tilt_uri.hpp"
#include "hw/safety/halt_guard.hpp"
#include "hw/safety/safety_supervisor.hpp"
#include "model/diagram_builder.hpp"
#include "model/primitives/sources.hpp"
#include "systems/oike2007/oike_experiments.hpp"
#include "systems/oike2007/oike_live_view.hpp"
#include "systems/oike2007/oike_system.hpp"
#include "hw/run/camera_set_config.hpp"
#include "hw/run/frame_alignment.hpp"
#include "systems/runs/loop_run.hpp"
#include "hw/run/link_figures.hpp"
#include "hw/run/live_loop_progress.hpp"
#include "systems/runs/oike_zoom_focus.hpp"
#include "systems/runs/run_kinds.hpp"
#include "hw/run/run_status_line.hpp"
#include "systems/runs/simulated_world_config.hpp"
#include "view/serve_loop_view.hpp"
#include "hw/run/supervised_loop.hpp"
#include "systems/summary.hpp"

namespace saccade::systems {

namespace {

using model::config::ConfigNode;
namespace safety = hw::safety;
namespace oike = oike2007;

constexpr const char* kCameras = "cameras";
constexpr std::array<const char*, 2> kSide = {"left", "right"};
constexpr std::array<const char*, 2> kUnit = {"ptu_left", "ptu_right"};

/// Preallocated per-cycle rows, and the atomics the status line reads.
class OikeCycleLog final : public hw::CycleObserver {
 public:
  struct Row {
    double t, scene_t;
    std::array<double, 2> angle_l, angle_r, command_l, command_r, centre_l, centre_r, reliability, status, distance;
    std::array<double, 2> frame_age;
    std::array<Eigen::Vector2d, 2> truth;        ///< the target's true pixel per camera (NaN: no world / behind)
    std::array<Eigen::Vector2d, 2> true_angles;  ///< each unit's true pan, tilt (NaN: no world)
    std::array<Eigen::Vector2d, 2> s;            ///< the target's angle offsets per camera (angle_<side>.s)
    double weight, constrained, max_skew, stale, wake, exec;
    double lost;  ///< the lost-target rule's state: 0 tracking, 1 LOST
  };
  OikeCycleLog(size_t capacity, const model::Diagram& d, const hw::LoopDevice& cams, const hw::LoopDevice& unit,
              hw::Nanoseconds period, std::shared_ptr<const hw::sim::SimulatedWorld> world)
      : centre_{d.output_locator("tracker.centre_left"), d.output_locator("tracker.centre_right")},
        reliability_(d.output_locator("tracker.reliability")),
        weight_(d.output_locator("tracker.weight")),
        constrained_(d.output_locator("tracker.constrained")),
        status_(d.output_locator("tracker.status")),
        lost_state_(d.output_locator("lost_target_left.state")),
        distance_(d.output_locator("tracker.distance")),
        s_{d.output_locator("angle_left.s"), d.output_locator("angle_right.s")},
        angle_(unit.state_index("angle")),
        command_(unit.command_index("rate_command")),
        skew_(cams.state_index("max_skew")),
        stamp_{cams.state_index("left_time"), cams.state_index("right_time")},
        stale_(cams.state_index("stale_count")),
        progress_(period),
        world_(std::move(world)) {
    if (world_) {
      for (size_t i = 0; i < 2; ++i) truth_camera_[i] = world_->find(kSide[i]);
    }
    // Touched now (value-initialised, then cleared: the capacity stays), so resident memory
    // does not grow with the run (bench/soak.sh checks that it stays flat).
    rows_.resize(capacity);
    rows_.clear();
  }

  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx,
                const std::vector<hw::LoopDevice*>& devices) noexcept override {
    const hw::LoopDevice& cams = *devices[0];
    progress_.record(r);
    const Eigen::VectorXd& rel = ctx.output(reliability_).vector;
    const double w = ctx.output(weight_).vector[0];
    const Eigen::VectorXd& status = ctx.output(status_).vector;
    reliability_l_.store(rel[0]);
    reliability_r_.store(rel[1]);
    weight_now_.store(w);
    const bool lost = ctx.output(lost_state_).vector[0] != 0.0;
    lost_.store(lost);
    if (rows_.size() == rows_.capacity()) return;
    auto pair = [](const Eigen::VectorXd& v) { return std::array<double, 2>{v[0], v[1]}; };
    Row row{};
    row.t = r.t;
    row.scene_t = world_ ? world_->scene_time(r.deadline) : std::nan("");
    row.angle_l = pair(devices[1]->state_value(angle_));
    row.angle_r = pair(devices[2]->state_value(angle_));
    row.command_l = pair(devices[1]->command_value(command_));
    row.command_r = pair(devices[2]->command_value(command_));
    row.centre_l = pair(ctx.output(centre_[0]).vector);
    row.centre_r = pair(ctx.output(centre_[1]).vector);
    row.reliability = pair(rel);
    row.status = pair(status);
    row.lost = lost ? 1.0 : 0.0;
    row.distance = pair(ctx.output(distance_).vector);
    row.weight = w;
    row.constrained = ctx.output(constrained_).vector[0];
    // Age of the frame each camera handed this cycle: deadline minus the frame's stamp (the
    // instant it depicts), both on the loop clock.
    for (size_t i = 0; i < 2; ++i) row.frame_age[i] = hw::to_seconds(r.deadline) - cams.state_value(stamp_[i])[0];
    for (size_t i = 0; i < 2; ++i) {
      row.truth[i] = Eigen::Vector2d::Constant(std::nan(""));
      row.true_angles[i] = Eigen::Vector2d::Constant(std::nan(""));
      row.s[i] = ctx.output(s_[i]).vector;
      if (truth_camera_[i]) {
        if (const auto px = world_->true_target_pixel(*truth_camera_[i], row.scene_t)) row.truth[i] = *px;
        const hw::sim::PlatformAngles q = truth_camera_[i]->platform->angles();
        row.true_angles[i] = Eigen::Vector2d(q.pan, q.tilt);
      }
    }
    row.max_skew = cams.state_value(skew_)[0];
    row.stale = cams.state_value(stale_)[0];
    row.wake = 1e-9 * static_cast<double>((r.wake - r.deadline).count());
    row.exec = 1e-9 * static_cast<double>((r.end - r.wake).count());
    rows_.push_back(row);
  }

  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }
  hw::LiveLoopProgress& progress() { return progress_; }
  [[nodiscard]] double reliability(int i) const { return i == 0 ? reliability_l_.load() : reliability_r_.load(); }
  [[nodiscard]] double weight() const { return weight_now_.load(); }
  [[nodiscard]] bool lost() const { return lost_.load(); }

 private:
  std::array<model::PortLocator, 2> centre_;
  model::PortLocator reliability_, weight_, constrained_, status_, lost_state_, distance_;
  std::array<model::PortLocator, 2> s_;
  int angle_, command_, skew_;
  std::array<int, 2> stamp_;
  int stale_;
  hw::LiveLoopProgress progress_;
  std::shared_ptr<const hw::sim::SimulatedWorld> world_;
  std::array<const hw::sim::SimCamera*, 2> truth_camera_{nullptr, nullptr};
  std::vector<Row> rows_;
  std::atomic<double> reliability_l_{0.0}, reliability_r_{0.0}, weight_now_{0.0};
  std::atomic<bool> lost_{false};
};

/// summary.json's camera_set.frame_age_s: per camera the mean and largest age of the frame each
/// cycle read (its deadline minus the frame's stamp), the figure frame alignment sets.
nlohmann::json frame_age_figures(const std::vector<OikeCycleLog::Row>& rows) {
  nlohmann::json out = nlohmann::json::object();
  for (size_t i = 0; i < 2; ++i) {
    // The largest starts at -inf, not 0, so a negative age (a stamp after the read: clocks
    // out of step) shows as the maximum instead of being hidden.
    double sum = 0.0, worst = -std::numeric_limits<double>::infinity();
    for (const auto& r : rows) {
      sum += r.frame_age[i];
      worst = std::max(worst, r.frame_age[i]);
    }
    out[i == 0 ? "left" : "right"] = {{"mean", rows.empty() ? 0.0 : sum / static_cast<double>(rows.size())}, {"max", rows.empty() ? 0.0 : worst}};
  }
  return out;
}

/// The loop clock's time at the cycle's read [s] (state "now"), on the time base of the
/// cameras' frame stamps, so a block can tell how old this cycle's frames are.
class LoopClockDevice final : public hw::LoopDevice {
 public:
  LoopClockDevice(std::string name, const hw::TimeSource& clock) : LoopDevice(std::move(name)), clock_(clock) {
    now_ = declare_state(model::PortSpec::vector("now", 1, "s"));
  }
  hw::Status read(double, double) noexcept override {
    mutable_state_value(now_)[0] = hw::to_seconds(clock_.now());
    return hw::Status::success();
  }
  hw::Status write(double, double) noexcept override { return hw::Status::success(); }

 private:
  const hw::TimeSource& clock_;
  int now_ = 0;
};

class Oike2007Run final : public LoopRun {
 public:
  Oike2007Run(const ConfigNode& root, hw::RunClock clock)
      : clock_(clock),
        duration_(root.get<double>("duration_s")),
        status_line_(root.get_or<bool>("status_line", true)),
        loop_(hw::LoopConfig::from_yaml(root.child("loop"))) {
    loop_.check_duration(root, "duration_s", duration_);
    {
      const std::string file = root.resolve_path(root.get<std::string>("system"));
      const auto doc = model::config::ConfigDocument::load_file(file);
      system_ = oike::OikeSystemConfig::from_yaml(doc.root());
      // The drive's play is the world's (applied from the `world.scene` config to the
      // simulated units, read_initial_boxes); without a world, a real unit's play is its own.
      check_run_imperfections(doc.root(), system_.imperfections,
                              {root.optional_child("world").has_value(), "there is no `world:` section (a real unit's play is its own)"});
      // On hardware a frame's age comes from its stamp (exposure_angles_<side>); the
      // simulation's model of a known grabber latency is not wired into this boundary.
      if (system_.camera_latency.frame_latency > 0.0) {
        doc.root().child("controller").fail("frame_latency", "is not supported by `saccade run` (the frames' stamps give their age)");
      }
    }
    const int method = root.get_or<int>("method", 3);
    if (method < 1 || method > 3) root.fail("method", "must be 1, 2 or 3 (Oike et al. Sec. 4)");
    method_ = static_cast<estimation::kmeans::CouplingMethod>(method);
    const double frame_period = 1.0 / system_.frame_rate;
    if (std::abs(loop_.period - frame_period) > 1e-9) {
      root.child("loop").fail("period", fmt::format("must be the frame period 1 / frame_rate = {:.17g} s (got {:.17g} s)",
                                                    frame_period, loop_.period));
    }
    camera_set_ = hw::read_camera_set_config(root, {"left", "right"}, "Oike et al.'s two FV-PTZ cameras", loop_.period);
    {
      std::vector<std::string> names, uris;
      for (const auto& c : camera_set_.cameras) {
        names.push_back(c.name);
        uris.push_back(c.uri);
      }
      hw::require_simulated_cameras(clock_, root, names, uris);
      const ConfigNode p = root.child("pan_tilt");
      for (int i = 0; i < 2; ++i) {
        pan_tilt_[static_cast<size_t>(i)] = p.get<std::string>(kSide[static_cast<size_t>(i)]);
        hw::require_simulated_pan_tilt(clock_, p, kSide[static_cast<size_t>(i)], pan_tilt_[static_cast<size_t>(i)]);
      }
    }
    if (const auto w = root.optional_child("world")) world_ = WorldConfig::from_yaml(*w);
    if (camera_set_.any_simulated() && !world_) root.fail("cameras", "sim: cameras need a `world:` section");

    const ConfigNode s = root.child("safety");
    const auto pan = safety::AxisLimits::from_yaml(s.child("pan"));
    const auto tilt = safety::AxisLimits::from_yaml(s.child("tilt"));
    for (int i = 0; i < 2; ++i) {
      const auto one = safety::SafetyConfig::for_pan_tilt(kUnit[static_cast<size_t>(i)], safety::CommandKind::kVelocity, pan, tilt);
      for (safety::SupervisedAxis a : one.axes) {
        a.name = fmt::format("{} {}", kUnit[static_cast<size_t>(i)], a.name);
        safety_.axes.push_back(std::move(a));
      }
    }
    safety_.command_kind = safety::CommandKind::kVelocity;
    safety_.read_policy(s);
    for (auto& rule : safety::SafetySupervisor::guard_rules(safety_)) loop_.guard.push_back(std::move(rule));
    // The lost-target rule brakes and moves within the supervisor's limits.
    for (size_t i = 0; i < 2; ++i) {
      const safety::AxisLimits& l = i == 0 ? pan : tilt;
      system_.lost_target.limits[i] = {l.position_min, l.position_max, l.velocity_max, l.acceleration_max};
    }
    for (int i = 0; i < 2; ++i) {
      // Both units state "angle" and "rate" and take "rate_command": bind them by side.
      const std::string side = kSide[static_cast<size_t>(i)];
      loop_.bindings.push_back({kUnit[static_cast<size_t>(i)],
                                {{"angle", "angle_" + side}, {"rate", "rate_" + side}},
                                {{"rate_command", "rate_command_" + side}}});
    }
    // The URIs are checked now (scheme, keys, velocity mode) so a typo fails before anything opens.
    const ConfigNode p = root.child("pan_tilt");
    for (int i = 0; i < 2; ++i) {
      const char* side = kSide[static_cast<size_t>(i)];
      try {
        auto probe = hw::make_pan_tilt(pan_tilt_[static_cast<size_t>(i)], kUnit[static_cast<size_t>(i)], std::nullopt,
                                    hw::driver_defaults(clock_));
        if (probe->mode() != hw::PanTiltMode::kVelocity) p.fail(side, "oike2007 needs a velocity-mode unit (Oike et al. Sec. 5)");
        if (world_ && dynamic_cast<hw::devsim::DevsimPanTilt*>(probe.get()) == nullptr) {
          p.fail(side, "sim: cameras need a simulated unit (devsim+ptu:, devsim+visca:) to know where they look");
        }
      } catch (const std::invalid_argument& e) {
        p.fail(side, e.what());
      }
    }
    zoom_focus_ = OikeZoomFocus::from_yaml(root, system_, clock_);
    if (zoom_focus_) zoom_focus_->add_bindings(loop_);
    read_initial_boxes(root);
  }

  std::shared_ptr<const model::Diagram> diagram() const override {
    estimation::kmeans::StereoTrackerParams tp = oike::oike_tracker_params(system_, method_);
    for (size_t i = 0; i < 2; ++i) {
      auto& init = tp.initialisation[i];
      init.mode = estimation::kmeans::TrackerInitialisation::Mode::kBox;
      init.box_target_centres = system_.box_target_centres;
      init.box = boxes_[i];
    }
    model::DiagramBuilder b;
    // The hardware boundary around the shared controller: frames, angles and rates are device
    // states, the focal length is held (no zoom driver), the rate commands go to the units.
    for (size_t i = 0; i < 2 && !zoom_focus_; ++i) {
      b.add<model::ConstantSource>(fmt::format("focal_length_{}", kSide[i]),
                                   Eigen::VectorXd::Constant(1, system_.zoom.initial_focal_length), "m");
    }
    const oike::OikeControllerPorts ctl = oike::add_oike_controller(b, system_, tp);
    for (size_t i = 0; i < 2; ++i) {
      const std::string side = kSide[i];
      const auto& p = ctl.cameras[i];
      b.export_input(side, p.frame);
      const std::string exposure = "exposure_angles_" + side;
      b.add<estimation::ExposureAngles>(exposure);
      b.export_input("angle_" + side, exposure + ".angle");
      b.export_input("rate_" + side, exposure + ".rate");
      b.export_input("now", exposure + ".now");
      b.export_input(side + "_time", exposure + ".stamp");
      for (const auto& to : p.angles) b.connect(exposure + ".angles", to);
      const std::string exposure_rate = "exposure_rate_" + side;
      b.add<estimation::ExposureRate>(exposure_rate, 1.0 / system_.frame_rate);
      b.connect(exposure + ".angles", exposure_rate + ".angles");
      b.export_input(side + "_time", exposure_rate + ".stamp");
      b.export_input("rate_" + side, exposure_rate + ".rate");
      for (const auto& to : p.rates) b.connect(exposure_rate + ".v_cam", to);
      if (!zoom_focus_) {
        for (const auto& to : p.focal_length) b.connect("focal_length_" + side + ".y", to);
      }
      b.export_output("rate_command_" + side, p.rate_command);
      b.export_output("centre_" + side, "tracker.centre_" + side);
    }
    // The tracking state, so run.log records it.
    for (const char* out : {"reliability", "weight", "constrained", "status", "target"}) {
      b.export_output(out, fmt::format("tracker.{}", out));
    }
    b.export_output("lost_state", ctl.lost_state);
    b.export_output("distance", ctl.distance);
    if (zoom_focus_) zoom_focus_->wire(b, ctl);
    return b.build();
  }

  void run(const std::filesystem::path& out, std::optional<double> duration) const override {
    const double seconds = duration.value_or(duration_);
    const auto diagram = this->diagram();
    std::array<std::unique_ptr<hw::PanTiltLoopDevice>, 2> units;
    for (size_t i = 0; i < 2; ++i) units[i] = hw::PanTiltLoopDevice::from_uri(pan_tilt_[i], kUnit[i], hw::host_limits(safety_), hw::driver_defaults(clock_));
    safety::HaltGuard halt_guard({units[0].get(), units[1].get()});
    const auto clock_owner = hw::make_run_clock(clock_, loop_.spin_margin);
    hw::Clock& clock = *clock_owner;
    const hw::SerialOpenCvScope opencv_threads(world_.has_value());
    // The lens units after the pan-tilt units: a VISCA camera's two devices share its link.
    LensPositionMap lenses;
    std::array<std::unique_ptr<hw::ZoomFocusLoopDevice>, 2> lens_units;
    if (zoom_focus_) lens_units = zoom_focus_->make_devices(lenses);
    std::shared_ptr<const hw::sim::SimulatedWorld> world;
    if (world_) {
      PlatformAngleMap platforms;
      for (size_t i = 0; i < 2; ++i) {
        auto* sim_unit = dynamic_cast<hw::devsim::DevsimPanTilt*>(&units[i]->unit());
        if (!sim_unit) throw std::runtime_error("oike2007: sim: cameras need devsim+ptu: units");
        place_simulated_unit(*sim_unit, static_cast<int>(i));
        platforms[kUnit[i]] = sim_unit->true_angles();
      }
      world = build_simulated_world(*world_, platforms, seconds + 1.0, hw::sim::SimulatedWorld::kNotStarted, lenses);
    }
    hw::camera::CameraSetOptions camera_options = camera_set_.options;
    // Lockstep: the clock's settle at the first instant waits for every first frame.
    if (clock_ == hw::RunClock::kLockstep) camera_options.first_frame_timeout = std::chrono::milliseconds(0);
    auto cams = hw::camera::CameraSetDevice::from_uris(kCameras, camera_set_.cameras, clock, camera_options, world);
    std::vector<hw::ZoomFocusLoopDevice*> lens_devices;
    for (auto& l : lens_units) {
      if (l) lens_devices.push_back(l.get());
    }
    hw::join_lockstep(clock, {units[0].get(), units[1].get()}, cams.get(), lens_devices);

    LoopClockDevice loop_clock("loop_clock", clock);  // read after the cameras and the units
    std::vector<hw::LoopDevice*> devices{cams.get(), units[0].get(), units[1].get(), &loop_clock};
    devices.insert(devices.end(), lens_devices.begin(), lens_devices.end());
    hw::SupervisedLoop supervised(diagram, devices, clock, loop_, safety_);
    const safety::SafetySupervisor& supervisor = supervised.supervisor();
    OikeCycleLog log(loop_.cycles_for(seconds), *diagram, *cams, *units[0],
                    supervised.loop().period(), world);
    view::serve_loop_view(supervised, live_view(), "Oike et al. 2007: binocular K-means tracking (saccade run)",
                          std::make_unique<oike::OikeLiveView>(*diagram, oike::oike_tracker_params(system_, method_)));
    supervised.start("oike2007: cannot start", out);
    hw::RunStatusLine status(status_line_, [&log, &supervisor, seconds] {
      return log.progress().status_text(seconds) +
             fmt::format(" | {} R_l {:.2f} R_r {:.2f} w {:.2f} | {}", log.lost() ? "LOST    " : "tracking",
                         log.reliability(0), log.reliability(1), log.weight(), safety::to_string(supervisor.state()));
    });
    // The scene starts with the loop (the world was built not started: hw/sim/simulated_world.hpp).
    // Until then it stands at scene time 0: Oike et al.'s pendulum at its release pose, where
    // the units were pointed and the boxes derived, however long the drivers and the cameras'
    // first renders took to start. With camera_set.align_s the loop starts on the cameras'
    // frames (hw/run/frame_alignment.hpp).
    const hw::LoopStart start = hw::start_on_frames(supervised.loop(), *cams, camera_set_.align_s, clock_, clock);
    if (world) world->set_epoch(start.t0);
    std::optional<Fig12Log> fig12;
    if (world && zoom_focus_) fig12.emplace(log.rows().capacity(), system_, world);
    TeeObserver observers(log, fig12 ? &*fig12 : nullptr);
    const hw::LoopResult result = supervised.run_for(seconds, observers);
    status.stop();

    write_log_csv(out, log);
    supervised.write_loop_stats(out);
    long long tracked = 0, lost_cycles = 0, lost_events = 0;
    double previous_lost = 0.0;
    for (const auto& r : log.rows()) {
      tracked += (r.status[0] == 0.0 && r.status[1] == 0.0) ? 1 : 0;
      lost_cycles += r.lost != 0.0;
      lost_events += r.lost != 0.0 && previous_lost == 0.0;
      previous_lost = r.lost;
    }

    Summary summary;
    summary.title = "Oike et al. 2007 binocular K-means tracking in the fixed-rate loop";
    summary.figures["clock"] = std::string(to_string(clock_));
    summary.figures["method"] = static_cast<int>(method_);
    summary.figures["pan_tilt"] = {{"left", pan_tilt_[0]}, {"right", pan_tilt_[1]}};
    summary.figures["cameras"] = hw::camera_uri_figures(camera_set_);
    summary.figures["initial_boxes"] = {{"left", {boxes_[0].x, boxes_[0].y, boxes_[0].width, boxes_[0].height}},
                                        {"right", {boxes_[1].x, boxes_[1].y, boxes_[1].width, boxes_[1].height}}};
    if (zoom_focus_) {
      summary.figures["zoom_focus"] = {{"left", zoom_focus_->uris()[0]}, {"right", zoom_focus_->uris()[1]}};
    } else {
      summary.figures["focal_length_m"] = system_.zoom.initial_focal_length;
    }
    if (fig12) {
      const nlohmann::json measures = fig12->figures();
      for (auto it = measures.begin(); it != measures.end(); ++it) summary.figures[it.key()] = it.value();
      summary.figures["lens_truth"] = fig12->lens_figures();
      write_file_atomically(out / "log_fig12.csv", fig12->csv());
    }
    summary.figures["stop_reason"] = std::string(hw::to_string(result.reason));
    summary.figures["stop_message"] = result.message;
    summary.figures["cycles"] = static_cast<long long>(log.rows().size());
    summary.figures["cycles_both_tracking"] = tracked;
    summary.figures["lost_target"] = {{"policy", std::string(controllers::to_string(system_.lost_target.policy))},
                                      {"cycles_lost", lost_cycles},
                                      {"lost_events", lost_events},
                                      {"lost_at_end", previous_lost != 0.0},
                                      {"state_at_end", previous_lost != 0.0 ? "LOST" : "tracking"}};
    summary.figures["run_log_records"] = supervised.run_log_records();
    summary.figures["camera_set"] = hw::camera_set_figures(cams->frame_set(), camera_set_.align_s, start.aligned);
    summary.figures["camera_set"]["frame_age_s"] = frame_age_figures(log.rows());
    if (auto rendering = hw::sim_render_figures(*cams); !rendering.is_null()) summary.figures["rendering"] = std::move(rendering);
    summary.figures["supervisor"] = supervised.supervisor_figures();
    summary.figures["links"] = hw::link_figures(devices);
    if (world) {
      summary.figures["ground_truth"] = ground_truth_figures(log, seconds, result.reason == hw::StopReason::kCompleted);
      const std::string key = fmt::format("method{}", static_cast<int>(method_));
      const nlohmann::json figures = oike::pendulum_figures(system_, ground_truth_run(log));
      for (const char* name : {"table1", "table1_target_lines", "table2", "central_third_fraction"}) {
        summary.figures[name][key] = figures[name];
      }
    }
    summary.notes.push_back("log.csv: both units' measured angles and supervised rate commands, both trackers' centres, "
                            "reliabilities (eq. 10), the weight w (eq. 13) and constrained camera, the stereo distance, "
                            "the camera set's skew and stale count and the loop timing per cycle; scene_time is the "
                            "simulated world's time at the cycle's deadline and truth_* the target's true pixel in each "
                            "image then (the world's target through the units' true angles; NaN without a world).");
    summary.notes.push_back(zoom_focus_ ? "Zoom and focus are driven by the zf blocks (Sec. 5) through the zoom-focus units; "
                                          "size_px, blur_px (Fig. 12, the keys `saccade simulate` writes): the ball's pinhole "
                                          "image size and blur-circle diameter per camera from the world's truth, the true "
                                          "lens and the ball's distance behind them in lens_truth (log_fig12.csv per cycle)."
                                        : "Zoom and focus are held at the config's initial focal length (no `zoom_focus:`).");
    summary.notes.push_back("lost: the lost-target rule's state (1 LOST: the units ramp to 0 within the supervisor's "
                            "acceleration limit and run the lost_target policy; docs/safety.md).");
    write_summary(summary, out);
    supervised.finish(result);
  }

 private:
  // The run as the simulation records it (oike2007::OikeRun), from the world's truth: the
  // units' true angles (as the simulation's plant angles), the trackers' centres, the angle
  // offsets s, the held focal length and the target's true pixel.
  [[nodiscard]] oike::OikeRun ground_truth_run(const OikeCycleLog& log) const {
    oike::OikeRun run;
    const double f = system_.zoom.initial_focal_length;
    for (const auto& r : log.rows()) {
      auto px = [](const std::array<double, 2>& v) { return Eigen::Vector2d(v[0], v[1]); };
      run.centre.push_back({px(r.centre_l), px(r.centre_r)});
      run.angles.push_back(r.true_angles);
      run.s.push_back(r.s);
      run.truth_px.push_back(r.truth);
      run.focal_length.push_back({f, f});
    }
    return run;
  }

  // Against a simulated world, how well the run kept the target (the simulation's measures):
  // the fraction of cycles with the target's true centre inside each image and inside the
  // central third of both (oike::in_image, in_central_third: the simulation's rule), and held_s, the
  // scene time of the first cycle at which it was outside either image (if never, the scene time
  // the run's cycles covered: a run the supervisor stopped early held it only that long).
  // kept_in_view: never outside either image in a run that completed its `seconds`.
  [[nodiscard]] nlohmann::json ground_truth_figures(const OikeCycleLog& log, double seconds, bool completed) const {
    long long in_left = 0, in_right = 0, in_both = 0, central = 0;
    const double period = loop_.period;
    double held = log.rows().empty() ? 0.0 : std::min(seconds, log.rows().back().scene_t + period);
    bool lost = false;
    for (const auto& r : log.rows()) {
      const bool l = oike::in_image(system_, r.truth[0]), rr = oike::in_image(system_, r.truth[1]);
      in_left += l;
      in_right += rr;
      in_both += l && rr;
      central += oike::in_central_third(system_, r.truth[0]) && oike::in_central_third(system_, r.truth[1]);
      if (!lost && !(l && rr)) {
        lost = true;
        held = r.scene_t;
      }
    }
    const double n = std::max<double>(1.0, static_cast<double>(log.rows().size()));
    return {{"in_view_fraction", {{"left", in_left / n}, {"right", in_right / n}, {"both", in_both / n}}},
            {"central_third_fraction", central / n},
            {"held_s", held},
            {"kept_in_view", !lost && completed}};
  }

  static void write_log_csv(const std::filesystem::path& out, const OikeCycleLog& log) {
    std::string csv =
        "t,scene_time,angle_left_pan,angle_left_tilt,angle_right_pan,angle_right_tilt,command_left_pan,command_left_tilt,"
        "command_right_pan,command_right_tilt,centre_left_u,centre_left_v,centre_right_u,centre_right_v,reliability_left,"
        "reliability_right,weight,constrained,status_left,status_right,distance_left,distance_right,frame_age_left_s,"
        "frame_age_right_s,max_skew_s,stale_cameras,wake_latency_s,execution_s,truth_left_u,truth_left_v,truth_right_u,"
        "truth_right_v,lost\n";
    for (const auto& r : log.rows()) {
      csv += fmt::format("{:.6f},{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.3f},{:.3f},{:.3f},{:.3f},{:.4f},{:.4f},"
                         "{:.4f},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.3e},{},{:.3e},{:.3e},{:.3f},{:.3f},{:.3f},{:.3f},{}\n",
                         r.t, r.scene_t, r.angle_l[0], r.angle_l[1], r.angle_r[0], r.angle_r[1], r.command_l[0], r.command_l[1],
                         r.command_r[0], r.command_r[1], r.centre_l[0], r.centre_l[1], r.centre_r[0], r.centre_r[1],
                         r.reliability[0], r.reliability[1], r.weight, r.constrained, r.status[0], r.status[1], r.distance[0],
                         r.distance[1], r.frame_age[0], r.frame_age[1], r.max_skew, r.stale, r.wake, r.exec, r.truth[0].x(),
                         r.truth[0].y(), r.truth[1].x(), r.truth[1].y(), r.lost);
    }
    write_file_atomically(out / "log.csv", csv);
  }

  // Points simulated unit i at the world target's position at t = 0 (the initial angles the
  // simulation gives its PTU plants), in the simulator's own positions.
  void place_simulated_unit(hw::devsim::DevsimPanTilt& unit, int i) const {
    if (const auto visca = hw::devsim::find_visca_devsim_camera(hw::visca::devsim_camera_name(pan_tilt_[static_cast<size_t>(i)]))) {
      visca->model().set_pan_tilt(start_angles_[static_cast<size_t>(i)][0], start_angles_[static_cast<size_t>(i)][1]);
      return;
    }
    auto* ptu = dynamic_cast<hw::devsim::PtuSimulator*>(&unit.simulator());
    if (!ptu) throw std::runtime_error(fmt::format("oike2007: {} must be a devsim+ptu: unit", kUnit[static_cast<size_t>(i)]));
    const Eigen::Vector2d q0 = start_angles_[static_cast<size_t>(i)];
    // pan_tilt_uri.cpp builds devsim+ptu: with the default PtuSimConfig: its resolution
    // [arc-seconds per position] converts.
    const hw::devsim::PtuSimConfig sim;
    constexpr double kArcsec = std::numbers::pi / (180.0 * 3600.0);
    ptu->set_position(q0[0] / (sim.pan_resolution * kArcsec), q0[1] / (sim.tilt_resolution * kArcsec));
    // The world's play between the counted steps and the camera (world.imperfections.drive.backlash).
    ptu->set_backlash(backlash_ / (sim.pan_resolution * kArcsec), backlash_ / (sim.tilt_resolution * kArcsec));
  }


  // The trackers' first-frame boxes: from the config, or from the world (the target's
  // projected extent at t = 0 with the units pointed at it, as build_oike_diagram does).
  void read_initial_boxes(const ConfigNode& root) {
    if (world_) {
      const auto doc = model::config::ConfigDocument::load_file(world_->scene_file);
      const oike::OikeSystemConfig wc = oike::OikeSystemConfig::from_yaml(doc.root());
      // The play lives in the simulated PTU (PtuSimulator::set_backlash); a devsim+visca
      // camera's pan-tilt model has none.
      const bool all_ptu = pan_tilt_[0].rfind("devsim+ptu:", 0) == 0 && pan_tilt_[1].rfind("devsim+ptu:", 0) == 0;
      check_run_imperfections(doc.root(), wc.imperfections, {all_ptu, "a devsim+visca: unit's pan-tilt model has no play"});
      backlash_ = wc.imperfections.drive.backlash;
      const oike::OikeScene scene = oike::OikeScene::from_yaml(doc.root().child("scene"), duration_);
      const Eigen::Vector3d p0 = scene.trajectory->at(0.0).p_W;
      for (int i = 0; i < 2; ++i) {
        start_angles_[static_cast<size_t>(i)] = model::optics::aim_at(wc.centre(i), p0);
        boxes_[static_cast<size_t>(i)] = oike::oike_initial_box(wc, scene, p0, i);
      }
    }
    const auto b = root.optional_child("initial_boxes");
    if (!b) {
      if (!world_) {
        root.fail("initial_boxes", "is required without a `world:` section: the trackers start from a box per camera "
                                   "({left: [x, y, width, height], right: [...]}, pixels in the first frame)");
      }
      return;
    }
    for (size_t i = 0; i < 2; ++i) {
      const auto v = b->get_numbers(kSide[i], 4);
      const cv::Rect r(static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]), static_cast<int>(v[3]));
      if (r.width < 2 || r.height < 2 || r.x < 0 || r.y < 0 || r.x + r.width > system_.camera.width ||
          r.y + r.height > system_.camera.height) {
        b->fail(kSide[i], fmt::format("box [{}, {}, {}, {}] must lie inside the {} x {} image and be at least 2 x 2 px", r.x, r.y,
                                      r.width, r.height, system_.camera.width, system_.camera.height));
      }
      boxes_[i] = r;
    }
  }

  hw::RunClock clock_;
  double duration_;
  bool status_line_;
  hw::LoopConfig loop_;
  oike::OikeSystemConfig system_;
  estimation::kmeans::CouplingMethod method_ = estimation::kmeans::CouplingMethod::kRelativeReliability;
  hw::CameraSetConfig camera_set_;
  std::array<std::string, 2> pan_tilt_;
  std::optional<WorldConfig> world_;
  double backlash_ = 0.0;  ///< the world's drive play [rad] (world.imperfections.drive.backlash), set on the simulated PTUs
  std::array<cv::Rect, 2> boxes_;
  std::array<Eigen::Vector2d, 2> start_angles_{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  safety::SafetyConfig safety_;
  std::optional<OikeZoomFocus> zoom_focus_;
};

}  // namespace

std::unique_ptr<LoopRun> make_oike2007_run(const ConfigNode& root, hw::RunClock clock) { return std::make_unique<Oike2007Run>(root, clock); }

}  // namespace saccade::systems
