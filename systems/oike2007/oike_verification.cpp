// Oike et al.'s PTU velocity loop verified from the system's own blocks; see
// oike_verification.hpp.
#include "systems/oike2007/oike_verification.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/config/input_limits.hpp"
#include "model/optics/pan_tilt_kinematics.hpp"
#include "model/primitives/sources.hpp"
#include "model/recorder.hpp"
#include "model/simulator.hpp"
#include "systems/oike2007/geometric_stereo_measurement.hpp"
#include "systems/oike2007/oike_system.hpp"
#include "systems/verify_systems.hpp"
#include "verification/diagram_verification.hpp"
#include "verification/linearize.hpp"

namespace saccade::systems::oike2007 {
namespace {

namespace v = verification;
using model::config::ConfigNode;

/// Frames at the operating point before the step (the PIDs' first frame primes them).
constexpr int kSettleFrames = 10;
/// The signal compared in the step comparison: the left unit's pan angle.
constexpr const char* kComparedOutput = "ptu_left.angles[0]";

/// The names a Monte Carlo sample may set: the PTU plant's fields (model/plants/ptu_velocity_unit.hpp).
constexpr const char* kServoTimeConstant = "servo_time_constant";
constexpr const char* kLatency = "latency";

/// Margin metrics whose worst case over the operating points is the smallest value.
bool worst_is_smallest(const std::string& metric) {
  return metric == "gain_margin" || metric == "gain_margin_db" || metric == "phase_margin_deg" ||
         metric == "delay_margin_s" || metric == "stability_margin" || metric == "stable";
}

/// One operating point: the target at rest at `target`, the units aimed at it, the system of
/// `system_file` (the experiment it belongs to).
struct OperatingPoint {
  std::string name;
  std::string system_file;
  OikeSystemConfig system;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

class OikeVerification final : public v::VerifySystem {
 public:
  explicit OikeVerification(const ConfigNode& root) {
    const model::config::ConfigDocument doc = load_system_config(root);
    const std::string default_file = root.resolve_path(root.get<std::string>("system_config"));
    const OikeSystemConfig default_system = OikeSystemConfig::from_yaml(doc.root());
    const std::optional<ConfigNode> pid = root.optional_child("pid");

    const std::vector<ConfigNode> points = root.children("operating_points");
    if (points.empty()) root.fail("operating_points", "must list at least one operating point");
    for (const ConfigNode& op : points) {
      OperatingPoint point;
      point.name = op.get<std::string>("name");
      if (point.name.empty() || point.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        op.fail("name", "must be a non-empty name of a-z, 0-9 and _ (it prefixes the point's metrics)");
      for (const OperatingPoint& other : points_)
        if (other.name == point.name) op.fail("name", fmt::format("'{}' is given twice", point.name));
      if (op.has("system_config")) {
        const model::config::ConfigDocument own = load_system_config(op);
        point.system_file = op.resolve_path(op.get<std::string>("system_config"));
        point.system = OikeSystemConfig::from_yaml(own.root());
      } else {
        point.system_file = default_file;
        point.system = default_system;
      }
      if (point.system.imperfections.any()) {
        // A quantiser, a per-command latency and a stale partner have no linearisation; the
        // geometric measurement has no calibration error. verify checks the nominal loop.
        (op.has("system_config") ? op : root)
            .fail("system_config", point.system_file + ": world.imperfections cannot be verified (verify linearises the "
                                   "nominal system; docs/imperfections.md)");
      }
      if (pid) override_gains(*pid, point.system);
      const auto p = op.get_numbers("target_position_m", 3);
      point.target = Eigen::Vector3d(p[0], p[1], p[2]);
      if (!point.target.allFinite()) op.fail("target_position_m", "must be finite");
      for (int i = 0; i < 2; ++i)
        if (!((point.target - point.system.centre(i)).z() > 0.0))
          op.fail("target_position_m",
                  fmt::format("must be in front of both units (z > {:g} m)", point.system.centre(i).z()));
      if (std::abs(point.system.frame_rate - default_system.frame_rate) > 1e-12)
        op.fail("system_config", "must have the frame rate of the top-level system_config");
      points_.push_back(std::move(point));
    }
    loop_break_ = root.get_or<std::string>("loop_break", "ptu_left_delay.u[0]");
    const ConfigNode cmp = root.child("step_comparison");
    offset_ = cmp.get<double>("target_offset_m");
    if (!(std::isfinite(offset_) && offset_ != 0.0)) cmp.fail("target_offset_m", "must be finite and non-zero");
    duration_ = cmp.get<double>("duration_s");
    if (!(duration_ > 10.0 * frame_period())) cmp.fail("duration_s", "must exceed ten frames");
    (void)model::config::checked_samples(cmp, "duration_s", duration_, frame_period(), model::config::kMaxRecordSamples,
                                         "frames");
    try {
      (void)v::source_of_input(*build(points_.front(), Eigen::Vector3d::Zero(), false).diagram, loop_break_);
    } catch (const std::invalid_argument& e) {
      root.fail("loop_break", e.what());
    }
  }

  [[nodiscard]] std::string kind() const override { return "oike2007"; }
  [[nodiscard]] std::vector<std::string> parameter_names() const override { return {kLatency, kServoTimeConstant}; }

  [[nodiscard]] v::VerifyOutcome evaluate(const v::ParameterSample& parameters) const override {
    const double T = frame_period();
    std::vector<OperatingPoint> points = points_;
    for (OperatingPoint& p : points) p.system.ptu = with_ptu_parameters(p.system.ptu, parameters);

    // The margins at every operating point; the report's loop is the one with the smallest gain margin.
    struct PointLoop {
      v::LoopTransfer loop;
      v::LoopAnalysis analysis;
      v::LinearisedDiagram broken;
    };
    std::vector<PointLoop> loops;
    size_t worst = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      Built op = build(points[i], Eigen::Vector3d::Zero(), true);
      const std::string source = v::source_of_input(*op.diagram, loop_break_);
      v::LinearisedDiagram broken = v::linearise_diagram(
          *op.diagram, op.ctx, op.t, {{{v::LinearInput::Kind::kReplaceInput, loop_break_}}, {source}});
      v::LoopTransfer loop = v::broken_loop_transfer(broken);
      v::LoopAnalysis analysis = v::analyse_loop(loop);
      if (loops.empty() || analysis.margins.gain_margin_db < loops[worst].analysis.margins.gain_margin_db) worst = i;
      loops.push_back({std::move(loop), std::move(analysis), std::move(broken)});
    }

    v::VerifyOutcome out{loops[worst].loop, loops[worst].analysis, "", {}, {}, {}, {}, {}, {}, {}};
    out.metrics = v::margin_metrics(out.analysis);
    for (size_t i = 0; i < points.size(); ++i) {
      for (const auto& [metric, value] : v::margin_metrics(loops[i].analysis)) {
        out.metrics[points[i].name + "." + metric] = value;
        if (worst_is_smallest(metric) && !(out.metrics[metric] <= value)) out.metrics[metric] = value;
      }
    }

    // The step at the first operating point: the target moves by offset_ along x; the left
    // unit's pan should follow by the angle that re-aims it (model::optics::aim_at).
    const OperatingPoint& first = points.front();
    Built op = build(first, Eigen::Vector3d::Zero(), true);
    const v::LinearisedDiagram target = v::linearise_diagram(
        *op.diagram, op.ctx, op.t, {{{v::LinearInput::Kind::kAddToOutput, "target.y[0]"}}, {kComparedOutput}});
    const Eigen::Vector3d step(offset_, 0.0, 0.0);
    const double pan0 = model::optics::aim_at(first.system.centre(0), first.target)[0];
    const double amplitude = model::optics::aim_at(first.system.centre(0), first.target + step)[0] - pan0;
    out.step_label = fmt::format(
        "left pan angle [rad] for a {:g} m lateral step of the target at operating point {} ({:g} m ahead; {:.4g} rad)",
        offset_, first.name, first.target.z(), amplitude);
    const int samples = static_cast<int>(std::floor(duration_ / T + 1e-9)) + 1;
    add_target_step(out, target.model, offset_, simulate(first, step, samples), pan0, amplitude, T, kComparedOutput);

    const OikeSystemConfig& sys = first.system;
    const controllers::OikePidParams& pid = sys.pan_pid;
    out.notes = {
        fmt::format("System: Oike et al.'s controller and plants as systems/oike2007/oike_system.cpp wires them "
                    "(add_oike_controller, add_oike_plants) for {}: pixel -> angle, PID eq. (14)-(18) at {:g} Hz "
                    "(K_p = {:g}, K_i = {:g}, K_d = {:g}), lost-target rule, PTU command delay {:g} s as a {}-slot "
                    "delay line at {:g} s, velocity servo tau = {:g} s, zoom and focus.",
                    first.system_file, sys.frame_rate, pid.kp, pid.ki, pid.kd, sys.ptu.latency, sys.ptu.delay_slots(),
                    sys.ptu.delay_step, sys.ptu.servo_time_constant),
        fmt::format("Measurement: the render blocks and the K-means tracker replaced by the ideal stereo measurement "
                    "(geometric_stereo_measurement.hpp): the target centre's projection averaged over the {:g} s "
                    "exposure with the renderer's pose extrapolation, through the same camera model; images and "
                    "K-means clustering cannot be linearised (non-smooth: pixel quantisation, cluster reassignment).",
                    sys.camera.exposure)};
    for (size_t i = 0; i < points.size(); ++i) {
      const OperatingPoint& p = points[i];
      const v::LoopAnalysis& a = loops[i].analysis;
      out.notes.push_back(fmt::format(
          "Operating point {}{} ({}): target at rest at ({:g}, {:g}, {:g}) m, both units aimed at it (left pan {:.4g} "
          "rad, tilt {:.4g} rad), after {} frames at rest; K_p = {:g}, K_i = {:g}, K_d = {:g}: gain margin {:.4g} dB "
          "at {:.4g} rad/s, phase margin {:.4g} deg at {:.4g} rad/s, closed loop {}.",
          p.name, i == worst ? " (smallest gain margin: the loop of the plots)" : "", p.system_file, p.target.x(),
          p.target.y(), p.target.z(), model::optics::aim_at(p.system.centre(0), p.target)[0],
          model::optics::aim_at(p.system.centre(0), p.target)[1], kSettleFrames, p.system.pan_pid.kp,
          p.system.pan_pid.ki, p.system.pan_pid.kd, a.margins.gain_margin_db, a.margins.phase_crossover_frequency,
          a.margins.phase_margin_deg, a.margins.gain_crossover_frequency, a.stable ? "stable" : "UNSTABLE"));
    }
    const v::LinearisedDiagram& broken = loops[worst].broken;
    out.notes.push_back(fmt::format(
        "Linearised block by block (verification/diagram_linearization.hpp): base step {:g} s (the delay line), lifted "
        "to the frame period {:g} s ({} steps), the delay line and the frame sample-and-hold exact (z^-k, no Pade "
        "approximant); {} states before reduction. Metrics without a prefix are the worst over the operating points "
        "(smallest margins; crossover frequencies of the point with the smallest gain margin), NAME.metric the "
        "point's; step metrics are of the first point.",
        broken.base_step, broken.model.dt(), broken.steps_per_period, broken.model.num_states()));
    const std::string source = v::source_of_input(*build(first, Eigen::Vector3d::Zero(), false).diagram, loop_break_);
    out.notes.push_back(fmt::format("Loop broken at {} (its source {}): L = -{} / {}, negative unity feedback.",
                                    loop_break_, source, source, loop_break_));
    out.notes.push_back(fmt::format(
        "Non-smooth blocks, linearised at the operating point: the PTU servo's speed and acceleration clamps "
        "(+-{:g} rad/s, +-{:g} rad/s^2), the lost-target rule (tracking: passes the command), the lenses' rate "
        "limits; all inactive at rest. The small step stays inside them if K_i / T x the pan step is below the "
        "acceleration bound (here {:.3g} rad/s^2 at the first frame after the command delay).",
        sys.ptu.max_speed, sys.ptu.max_acceleration,
        std::abs((pid.kp + pid.ki + pid.kd) * amplitude / T) / sys.ptu.servo_time_constant));
    out.notes.push_back(
        "Step metrics without prefix: the nonlinear simulation of the same diagram (steady state = last sample); "
        "prefix linear_: the linear model (steady state = dc gain).");
    for (std::string& n : v::linearisation_notes(broken)) out.notes.push_back(std::move(n));
    return out;
  }

 private:
  struct Built {
    std::shared_ptr<const model::Diagram> diagram;
    model::DiagramContext ctx;
    double t;
  };

  [[nodiscard]] double frame_period() const { return 1.0 / points_.front().system.frame_rate; }

  /// The verify config's `pid: {pan: {kp, ki, kd}, tilt: {...}}` in place of the system config's
  /// gains (each axis optional), to verify other gains on the same system.
  static void override_gains(const ConfigNode& pid, OikeSystemConfig& system) {
    if (const auto pan = pid.optional_child("pan")) {
      system.pan_pid = controllers::OikePidParams::from_yaml(*pan, system.pan_pid.period, system.pan_pid.offset);
      system.pan_pid.axis = 0;
    }
    if (const auto tilt = pid.optional_child("tilt")) {
      system.tilt_pid = controllers::OikePidParams::from_yaml(*tilt, system.tilt_pid.period, system.tilt_pid.offset);
      system.tilt_pid.axis = 1;
    }
  }

  /// The PTU with a Monte Carlo sample's servo_time_constant and latency. The latency is
  /// rounded to a whole number of the delay line's slots (delay_step, 1/300 s in the configs):
  /// the line is exact only on a grid that holds every frame instant, and a finer grid makes
  /// each linearisation about (slots)^3 dearer (T/20: 9 times, measured). @throws std::invalid_argument
  static model::plants::PtuVelocityUnitParams with_ptu_parameters(model::plants::PtuVelocityUnitParams ptu,
                                                                   const v::ParameterSample& sample) {
    for (const auto& [name, value] : sample) {
      if (name == kServoTimeConstant) {
        ptu.servo_time_constant = value;
      } else if (name == kLatency) {
        if (!(std::isfinite(value) && value >= 0.0))
          throw std::invalid_argument(fmt::format("latency must be >= 0, got {:g}", value));
        ptu.latency = std::round(value / ptu.delay_step) * ptu.delay_step;
      } else {
        throw std::invalid_argument(
            fmt::format("the oike2007 system has no Monte Carlo parameter '{}' (it has {}, {})", name, kLatency,
                        kServoTimeConstant));
      }
    }
    ptu.validate();
    return ptu;
  }

  /// The diagram with the target at the point's position, stepping by `step` after
  /// kSettleFrames; with `settle` the context at the instant kSettleFrames (the operating
  /// point), else the initial one.
  [[nodiscard]] Built build(const OperatingPoint& point, const Eigen::Vector3d& step, bool settle) const {
    const OikeSystemConfig& system = point.system;
    const double T = frame_period();
    const estimation::kmeans::StereoTrackerParams tp =
        oike_tracker_params(system, estimation::kmeans::CouplingMethod::kRelativeReliability);
    model::DiagramBuilder b;
    b.add<model::StepSource>("target", point.target, point.target + step, (kSettleFrames - 0.5) * T,
                             model::Period{T, 0.0}, "m");
    for (int i = 0; i < 2; ++i) add_oike_plants(b, system, i, model::optics::aim_at(system.centre(i), point.target));
    const OikeControllerPorts ctl = add_oike_controller(
        b, system, tp,
        std::make_shared<const GeometricStereoMeasurement>(tp.cameras, tp.period, tp.offset, system.camera.exposure));
    for (int i = 0; i < 2; ++i) {
      const std::string s = i == 0 ? "left" : "right";
      connect_oike_plants(b, system, ctl, i);
      b.connect("ptu_" + s + ".rates", "tracker.rates_" + s);
    }
    b.connect("target.y", "tracker.target");
    const auto diagram = b.build();
    if (!settle) return {diagram, diagram->create_context(), 0.0};
    model::Simulator sim(diagram, system.simulator);
    const double t = kSettleFrames * T;
    sim.advance_to(t);  // the instant at t itself is not processed yet
    return {diagram, copy_states(*diagram, sim), t};
  }

  /// The compared output at the frames from the step instant on.
  [[nodiscard]] Eigen::VectorXd simulate(const OperatingPoint& point, const Eigen::Vector3d& step, int samples) const {
    const double T = frame_period(), t0 = kSettleFrames * T;
    const Built built = build(point, step, false);
    model::Simulator sim(built.diagram, point.system.simulator);
    return record_samples(sim, T, t0, samples, "ptu_left.angles", kComparedOutput);
  }

  std::vector<OperatingPoint> points_;
  std::string loop_break_;
  double offset_ = 0.0, duration_ = 0.0;
};

}  // namespace

std::shared_ptr<const verification::VerifySystem> make_oike_verification(const ConfigNode& root) {
  return std::make_shared<OikeVerification>(root);
}

}  // namespace saccade::systems::oike2007
