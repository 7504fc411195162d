// `saccade run` kind zhao2011: Zhao et al.'s discrete tracking blocks (vision eq. 8-13,
// stereo eq. 14 and 7, target filter, weighted-centroid control eq. 15-20) in the fixed-rate
// loop against four cameras (one CameraSetDevice) and a position-commanded pan-tilt unit,
// through the safety supervisor.
//
//   run: zhao2011
//   duration_s: 2.0
//   system: ../zhao2011/rotation.yaml        the Zhao experiment config (zhao2011_experiment.hpp):
//                                            camera head, switching points, vision, controller,
//                                            predictor, frame rate
//   cameras:                                 exactly cam1..cam4 (the paper's numbers), any URIs
//     - {name: cam1, uri: "sim:cam1"}        (hw/camera/camera_uri.hpp)
//   camera_set: {policy: reuse_last | fail, max_stale_cycles: 0, first_frame_timeout_s: 5}  optional
//   pan_tilt: "dynamixel:/dev/ttyUSB0?baud=4000000&ids=1,2&mode=position"   position mode
//   world: {...}                             only for sim: cameras (simulated_world_config.hpp);
//                                            platform: pan_tilt, and pan_tilt must be devsim+
//   status_line: true
//   loop: {...}                              hw/loop_config.hpp (period = the frame period)
//   safety: {limit_action, stale_timeout_s, stall_time_s, pan: {...}, tilt: {...}}   position-mode
//                                            supervisor; its limits are also the lost-target
//                                            rule's (the system's lost_target:, LOST after
//                                            lost_cycles frames without valid stereo)
//
// The diagram is the system's one definition (systems/zhao2011/zhao2011_definition.hpp): its
// controller inside its hardware boundary. The camera set (exported inputs cam1..cam4 ->
// vision.frame_1..4) stands for the renderers and the unit for the servo + platform: it takes
// the gated angle reference (exported output angle_command -> pan_tilt.angle_command; the
// unit's own position loop plays the simulation's JointServo) and reports its angle
// (pan_tilt.angle -> exported input angle -> every angle input of the controller). This file
// keeps only the run kind's scaffolding: devices, world, supervisor, logs and summary.
// Writes run.log (crash-safe, every cycle), log.csv, loop_stats.json, summary.md/json.
// Against a simulated world summary.json also carries the simulation's figures
// (well_focused_correct_fraction, centroid_error_rms_px, tracking_losses and the rest of
// zhao2011::compute_metrics), computed by that same function from the run's record of the
// vision and stereo outputs and the world's trajectory. --clock lockstep (run_clock.hpp) runs
// it on the world's clock; the config must then name only sim: cameras and a devsim+ unit.
#include <fmt/format.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <regex>

#include "systems/zhao2011/zhao_live_view.hpp"
#include "hw/camera/camera_set_device.hpp"
#include "hw/camera/camera_uri.hpp"
#include "hw/clock.hpp"
#include "hw/devsim/devsim_pan_tilt.hpp"
#include "hw/devsim/dynamixel_simulator.hpp"
#include "hw/dynamixel/x_series.hpp"
#include "hw/pan_tilt_loop_device.hpp"
#include "hw/pan_tilt_uri.hpp"
#include "hw/safety/halt_guard.hpp"
#include "hw/safety/safety_supervisor.hpp"
#include "hw/run/camera_set_config.hpp"
#include "hw/run/frame_alignment.hpp"
#include "systems/runs/loop_run.hpp"
#include "hw/run/live_loop_progress.hpp"
#include "systems/runs/run_kinds.hpp"
#include "hw/run/run_status_line.hpp"
#include "systems/runs/simulated_world_config.hpp"
#include "view/serve_loop_view.hpp"
#include "hw/run/supervised_loop.hpp"
#include "systems/summary.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"
#include "systems/zhao2011/zhao2011_metrics.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"

namespace saccade::systems {

namespace {

using model::config::ConfigNode;
namespace safety = hw::safety;

using zhao2011::kCameraSetDevice;
using zhao2011::kPanTiltDevice;

/// Preallocated per-cycle rows, and the atomics the status line reads.
class ZhaoCycleLog final : public hw::CycleObserver {
 public:
  struct Row {
    double t, angle_pan, angle_tilt, command_pan, command_tilt, x, y, z, camera, valid, max_skew, stale, wake, exec, lost;
  };
  ZhaoCycleLog(size_t capacity, const model::Diagram& d, const hw::LoopDevice& cams, const hw::LoopDevice& unit,
              hw::Nanoseconds period)
      : position_(d.output_locator("stereo.position")),
        camera_(d.output_locator("stereo.camera")),
        valid_(d.output_locator("stereo.valid")),
        lost_state_(d.output_locator("lost_target.state")),
        angle_(unit.state_index("angle")),
        command_(unit.command_index("angle_command")),
        skew_(cams.state_index("max_skew")),
        stale_(cams.state_index("stale_count")),
        progress_(period) {
    rows_.reserve(capacity);
  }

  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx,
                const std::vector<hw::LoopDevice*>& devices) noexcept override {
    const hw::LoopDevice& cams = *devices[0];
    const hw::LoopDevice& unit = *devices[1];
    progress_.record(r);
    const double valid = ctx.output(valid_).vector[0];
    const double camera = ctx.output(camera_).vector[0];
    tracking_camera_.store(valid > 0.5 ? static_cast<int>(camera) : 0);
    const double lost = ctx.output(lost_state_).vector[0];
    lost_.store(lost != 0.0);
    skew_now_.store(cams.state_value(skew_)[0]);
    if (rows_.size() == rows_.capacity()) return;
    const Eigen::VectorXd& p = ctx.output(position_).vector;
    const Eigen::VectorXd& a = unit.state_value(angle_);
    const Eigen::VectorXd& c = unit.command_value(command_);
    rows_.push_back({r.t, a[0], a[1], c[0], c[1], p[0], p[1], p[2], camera, valid, cams.state_value(skew_)[0],
                     cams.state_value(stale_)[0], 1e-9 * static_cast<double>((r.wake - r.deadline).count()),
                     1e-9 * static_cast<double>((r.end - r.wake).count()), lost});
  }

  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }
  hw::LiveLoopProgress& progress() { return progress_; }
  [[nodiscard]] int tracking_camera() const { return tracking_camera_.load(); }
  [[nodiscard]] double skew() const { return skew_now_.load(); }
  [[nodiscard]] bool lost() const { return lost_.load(); }

 private:
  model::PortLocator position_, camera_, valid_, lost_state_;
  int angle_, command_, skew_, stale_;
  hw::LiveLoopProgress progress_;
  std::vector<Row> rows_;
  std::atomic<double> skew_now_{0.0};
  std::atomic<int> tracking_camera_{0};
  std::atomic<bool> lost_{false};
};

/// The outputs zhao2011::compute_metrics reads, recorded per cycle as the simulation's recorder
/// names them ("block.port[i]"), into preallocated columns.
class MetricsRecord final : public hw::CycleObserver {
 public:
  static constexpr std::array<const char*, 8> kPorts = {"stereo.valid",      "stereo.camera", "stereo.position",
                                                        "vision.frame_valid", "vision.frame_angles", "vision.mass",
                                                        "vision.border",     "vision.centroids"};
  MetricsRecord(size_t capacity, const model::Diagram& d, std::shared_ptr<const hw::sim::SimulatedWorld> world)
      : world_(std::move(world)) {
    for (const char* name : kPorts) {
      const model::PortLocator where = d.output_locator(name);
      const int size = d.block(where.block).output_ports()[static_cast<size_t>(where.port)].size;
      ports_.push_back(where);
      for (int i = 0; i < size; ++i) {
        names_.push_back(size == 1 ? std::string(name) : fmt::format("{}[{}]", name, i));
        columns_.emplace_back().reserve(capacity);
      }
    }
    t_.reserve(capacity);
  }
  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx, const std::vector<hw::LoopDevice*>&) noexcept override {
    if (t_.size() == t_.capacity()) return;
    t_.push_back(world_ ? world_->scene_time(r.deadline) : r.t);
    size_t column = 0;
    for (const model::PortLocator& where : ports_) {
      const Eigen::VectorXd& v = ctx.output(where).vector;
      for (Eigen::Index i = 0; i < v.size(); ++i) columns_[column++].push_back(v[i]);
    }
  }
  /// The record as the simulation's run (zhao2011::Zhao2011Run), on scene time.
  [[nodiscard]] zhao2011::Zhao2011Run as_run(bool use_prediction) const {
    zhao2011::Zhao2011Run run;
    run.use_prediction = use_prediction;
    run.t = t_;
    run.columns = names_;
    for (size_t i = 0; i < names_.size(); ++i) run.log[names_[i]] = columns_[i];
    return run;
  }

 private:
  std::shared_ptr<const hw::sim::SimulatedWorld> world_;
  std::vector<model::PortLocator> ports_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::vector<double> t_;
};

/// Both per-cycle records.
class BothRecords final : public hw::CycleObserver {
 public:
  BothRecords(hw::CycleObserver& a, hw::CycleObserver& b) : a_(a), b_(b) {}
  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx, const std::vector<hw::LoopDevice*>& d) noexcept override {
    a_.on_cycle(r, ctx, d);
    b_.on_cycle(r, ctx, d);
  }

 private:
  hw::CycleObserver& a_;
  hw::CycleObserver& b_;
};

class Zhao2011Run final : public LoopRun {
 public:
  Zhao2011Run(const ConfigNode& root, hw::RunClock clock)
      : clock_(clock),
        duration_(root.get<double>("duration_s")),
        pan_tilt_(root.get<std::string>("pan_tilt")),
        status_line_(root.get_or<bool>("status_line", true)),
        loop_(hw::LoopConfig::from_yaml(root.child("loop"))) {
    loop_.check_duration(root, "duration_s", duration_);
    {
      const std::string file = root.resolve_path(root.get<std::string>("system"));
      const auto doc = model::config::ConfigDocument::load_file(file);
      system_ = zhao2011::parse_zhao2011_config(doc.root());
      // The drive's play is the world's (applied from the `world.scene` config to the simulated
      // servos, place_simulated_head); without a world, a real servo's play is its own.
      check_run_imperfections(doc.root(), system_.imperfections,
                              {root.optional_child("world").has_value(), "there is no `world:` section (a real servo's play is its own)"});
    }
    const std::vector<std::string> camera_names(zhao2011::kCameraNames.begin(), zhao2011::kCameraNames.end());
    camera_set_ = hw::read_camera_set_config(root, camera_names, "Zhao et al.'s four heads", loop_.period);
    {
      std::vector<std::string> names, uris;
      for (const auto& c : camera_set_.cameras) {
        names.push_back(c.name);
        uris.push_back(c.uri);
      }
      hw::require_simulated_cameras(clock_, root, names, uris);
      hw::require_simulated_pan_tilt(clock_, root, "pan_tilt", pan_tilt_);
    }
    if (const auto w = root.optional_child("world")) {
      world_ = WorldConfig::from_yaml(*w);
      // The ground truth of the metrics: the world scene's config (trajectory, head, timing).
      const auto doc = model::config::ConfigDocument::load_file(world_->scene_file);
      if (doc.root().get<std::string>("experiment") == "zhao2011") {
        truth_ = zhao2011::parse_zhao2011_config(doc.root());
        // The play lives in the simulated DYNAMIXEL servos (DynamixelSimulator::set_backlash).
        check_run_imperfections(doc.root(), truth_->imperfections,
                                {pan_tilt_.rfind("devsim+dynamixel:", 0) == 0, "only a devsim+dynamixel: head models the play"});
        start_angles_ = zhao2011::start_angles(*truth_);
      }
    }
    if (camera_set_.any_simulated() && !world_) root.fail("cameras", "sim: cameras need a `world:` section");

    const ConfigNode s = root.child("safety");
    safety_ = safety::SafetyConfig::for_pan_tilt(kPanTiltDevice, safety::CommandKind::kPosition,
                                                 safety::AxisLimits::from_yaml(s.child("pan")),
                                                 safety::AxisLimits::from_yaml(s.child("tilt")));
    safety_.read_policy(s);
    // The lost-target rule moves the reference within the supervisor's limits.
    for (size_t i = 0; i < 2; ++i) {
      const safety::AxisLimits& l = safety_.axes[i].limits;
      system_.lost_target.limits[i] = {l.position_min, l.position_max, l.velocity_max, l.acceleration_max};
    }
    for (auto& rule : safety::SafetySupervisor::guard_rules(safety_)) loop_.guard.push_back(std::move(rule));
    // The URI is checked now (scheme, keys, position mode) so a typo fails before anything opens.
    try {
      auto probe = hw::make_pan_tilt(pan_tilt_, kPanTiltDevice, std::nullopt, hw::driver_defaults(clock_));
      if (probe->mode() != hw::PanTiltMode::kPosition) root.fail("pan_tilt", "zhao2011 needs a position-mode unit (mode=position)");
      if (world_ && dynamic_cast<hw::devsim::DevsimPanTilt*>(probe.get()) == nullptr) {
        root.fail("pan_tilt", "sim: cameras need a simulated unit (devsim+dynamixel: or devsim+ptu:) to know where they look");
      }
    } catch (const std::invalid_argument& e) {
      root.fail("pan_tilt", e.what());
    }
  }

  // The system's controller inside its hardware boundary (zhao2011_definition.hpp), holding
  // the angles where the run placed a simulated head (zero otherwise) until the first frame.
  std::shared_ptr<const model::Diagram> diagram() const override {
    zhao2011::ControllerOptions options = zhao2011::controller_options(system_);
    options.initial_reference = start_angles_;
    return zhao2011::zhao2011_hardware_diagram(system_, options);
  }

  void run(const std::filesystem::path& out, std::optional<double> duration) const override {
    const double seconds = duration.value_or(duration_);
    const auto diagram = this->diagram();
    auto unit = hw::PanTiltLoopDevice::from_uri(pan_tilt_, kPanTiltDevice, hw::host_limits(safety_), hw::driver_defaults(clock_));
    safety::HaltGuard halt_guard({unit.get()});
    const auto clock_owner = hw::make_run_clock(clock_, loop_.spin_margin);
    hw::Clock& clock = *clock_owner;
    const hw::SerialOpenCvScope opencv_threads(world_.has_value());
    std::shared_ptr<const hw::sim::SimulatedWorld> world;
    if (world_) {
      auto* sim_unit = dynamic_cast<hw::devsim::DevsimPanTilt*>(&unit->unit());
      if (!sim_unit) throw std::runtime_error("zhao2011: sim: cameras need a devsim+ pan-tilt unit");
      place_simulated_head(*sim_unit);
      world = build_simulated_world(*world_, {{kPanTiltDevice, sim_unit->true_angles()}}, seconds + 1.0, hw::sim::SimulatedWorld::kNotStarted);
    }
    hw::camera::CameraSetOptions camera_options = camera_set_.options;
    // Lockstep: the clock's settle at the first instant waits for every first frame.
    if (clock_ == hw::RunClock::kLockstep) camera_options.first_frame_timeout = std::chrono::milliseconds(0);
    auto cams = hw::camera::CameraSetDevice::from_uris(kCameraSetDevice, camera_set_.cameras, clock, camera_options, world);
    hw::join_lockstep(clock, {unit.get()}, cams.get());

    hw::SupervisedLoop supervised(diagram, {cams.get(), unit.get()}, clock, loop_, safety_);
    const safety::SafetySupervisor& supervisor = supervised.supervisor();
    const size_t capacity = loop_.cycles_for(seconds);
    ZhaoCycleLog log(capacity, *diagram, *cams, *unit, supervised.loop().period());
    MetricsRecord record(capacity, *diagram, world);
    BothRecords both(log, record);
    view::serve_loop_view(supervised, live_view(), "Zhao et al. 2011: four-camera head (saccade run)",
                          std::make_unique<zhao2011::ZhaoLiveView>(*diagram, system_.vision.pattern));
    supervised.start("zhao2011: cannot start", out);
    hw::RunStatusLine status(status_line_, [&log, &supervisor, seconds] {
      const int cam = log.tracking_camera();
      return log.progress().status_text(seconds) +
             fmt::format(" | {} | skew {:6.2f} ms | {}",
                         log.lost()  ? std::string("LOST             ")
                         : cam > 0   ? fmt::format("tracking, camera {}", cam)
                                     : std::string("searching        "),
                         1e3 * log.skew(), safety::to_string(supervisor.state()));
    });
    // The scene starts with the loop (built not started, it stands at scene time 0 until then),
    // on the cameras' frames with camera_set.align_s.
    const hw::LoopStart start = hw::start_on_frames(supervised.loop(), *cams, camera_set_.align_s, clock_, clock);
    if (world) world->set_epoch(start.t0);
    const hw::LoopResult result = supervised.run_for(seconds, both);
    status.stop();

    std::string csv = "t,angle_pan,angle_tilt,command_pan,command_tilt,x,y,z,camera,valid,max_skew_s,stale_cameras,wake_latency_s,execution_s,lost\n";
    for (const auto& r : log.rows()) {
      csv += fmt::format("{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{},{},{:.3e},{},{:.3e},{:.3e},{}\n", r.t, r.angle_pan,
                         r.angle_tilt, r.command_pan, r.command_tilt, r.x, r.y, r.z, r.camera, r.valid, r.max_skew, r.stale,
                         r.wake, r.exec, r.lost);
    }
    write_file_atomically(out / "log.csv", csv);
    supervised.write_loop_stats(out);
    long long tracked = 0, lost_cycles = 0, lost_events = 0;
    double previous_lost = 0.0;
    for (const auto& r : log.rows()) {
      tracked += r.valid > 0.5 ? 1 : 0;
      lost_cycles += r.lost != 0.0;
      lost_events += r.lost != 0.0 && previous_lost == 0.0;
      previous_lost = r.lost;
    }

    Summary summary;
    summary.title = "Zhao et al. 2011 four-camera tracking head in the fixed-rate loop";
    summary.figures["clock"] = std::string(to_string(clock_));
    summary.figures["pan_tilt"] = pan_tilt_;
    summary.figures["cameras"] = hw::camera_uri_figures(camera_set_);
    summary.figures["stop_reason"] = std::string(hw::to_string(result.reason));
    summary.figures["stop_message"] = result.message;
    summary.figures["cycles"] = static_cast<long long>(log.rows().size());
    summary.figures["cycles_with_valid_stereo"] = tracked;
    summary.figures["lost_target"] = {{"policy", std::string(controllers::to_string(system_.lost_target.policy))},
                                      {"cycles_lost", lost_cycles},
                                      {"lost_events", lost_events},
                                      {"state_at_end", previous_lost != 0.0 ? "LOST" : "tracking"}};
    summary.figures["run_log_records"] = supervised.run_log_records();
    summary.figures["camera_set"] = hw::camera_set_figures(cams->frame_set(), camera_set_.align_s, start.aligned);
    if (auto rendering = hw::sim_render_figures(*cams); !rendering.is_null()) summary.figures["rendering"] = std::move(rendering);
    summary.figures["supervisor"] = supervised.supervisor_figures();
    if (world && truth_) {
      const zhao2011::Zhao2011Metrics m =
          zhao2011::compute_metrics(*truth_, record.as_run(system_.filter.mode == estimation::TargetFilterMode::kKalman));
      summary.figures["frames"] = m.frames;
      summary.figures["tracked_frames"] = m.tracked_frames;
      summary.figures["well_focused_correct_fraction"] = m.well_focused_correct_fraction;
      summary.figures["position_error_rms_m"] = m.position_error_rms_m;
      summary.figures["position_error_max_m"] = m.position_error_max_m;
      summary.figures["centroid_error_rms_px"] = m.centroid_error_rms_px;
      summary.figures["centroid_error_max_px"] = m.centroid_error_max_px;
      summary.figures["tracking_losses"] = m.tracking_losses;
      summary.figures["selected_view_lost_frames"] = m.selected_view_lost_frames;
      summary.notes.push_back("well_focused_correct_fraction, centroid_error_rms_px, tracking_losses and the other "
                              "tracking figures: zhao2011::compute_metrics (the simulation's) on this run's vision and "
                              "stereo outputs against the world's trajectory, on scene time.");
    }
    summary.notes.push_back("log.csv: measured and commanded angles, the stereo position (eq. 14), the selected camera "
                            "(eq. 7), the camera set's skew and stale count, and the loop timing per cycle; run.log: "
                            "every cycle's exported inputs and outputs and timing (crash-safe, `saccade replay`).");
    write_summary(summary, out);
    supervised.finish(result);
  }

 private:
  // Against a world whose config says `acquisition: point_at_target`, the simulation starts
  // the head aimed at the target's t = 0 position with that as the controller's reference
  // (zhao2011_system.cpp): the run does the same to the simulated servos, in their counts
  // (hw/dynamixel/x_series.hpp: angle = (count - 2048) 2 pi / 4096).
  // The world's drive play (world.imperfections.drive.backlash) goes onto the servos too.
  void place_simulated_head(hw::devsim::DevsimPanTilt& unit) const {
    const double backlash = truth_ ? truth_->imperfections.drive.backlash : 0.0;
    if (start_angles_.isZero() && backlash == 0.0) return;
    auto* dxl = dynamic_cast<hw::devsim::DynamixelSimulator*>(&unit.simulator());
    if (!dxl) throw std::runtime_error("zhao2011: aiming a simulated head needs a devsim+dynamixel: unit");
    const auto ids = pan_tilt_ids();
    namespace xs = hw::dynamixel::xseries;
    if (!start_angles_.isZero()) {
      for (int i = 0; i < 2; ++i) dxl->set_position(ids[static_cast<size_t>(i)], xs::kCenterCount + start_angles_[i] / xs::kRadPerCount);
    }
    dxl->set_backlash(backlash / xs::kRadPerCount);
  }
  // The pan and tilt IDs of the unit's URI (ids=P,T; 1,2 by default, hw/pan_tilt_uri.hpp).
  [[nodiscard]] std::array<std::uint8_t, 2> pan_tilt_ids() const {
    std::smatch m;
    if (std::regex_search(pan_tilt_, m, std::regex("ids=(\\d+),(\\d+)"))) {
      return {static_cast<std::uint8_t>(std::stoi(m[1])), static_cast<std::uint8_t>(std::stoi(m[2]))};
    }
    return {1, 2};
  }

  hw::RunClock clock_;
  double duration_;
  std::string pan_tilt_;
  bool status_line_;
  hw::LoopConfig loop_;
  zhao2011::Zhao2011Config system_;
  hw::CameraSetConfig camera_set_;
  std::optional<WorldConfig> world_;
  std::optional<zhao2011::Zhao2011Config> truth_;
  Eigen::Vector2d start_angles_ = Eigen::Vector2d::Zero();
  safety::SafetyConfig safety_;
};

}  // namespace

std::unique_ptr<LoopRun> make_zhao2011_run(const ConfigNode& root, hw::RunClock clock) { return std::make_unique<Zhao2011Run>(root, clock); }

}  // namespace saccade::systems
