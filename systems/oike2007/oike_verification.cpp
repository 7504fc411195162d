// Oike et al.'s PTU velocity loop verified from the system's own blocks; see
// oike_verification.hpp.
#include "systems/oike2007/oike_verification.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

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

class OikeVerification final : public v::VerifySystem {
 public:
  explicit OikeVerification(const ConfigNode& root) {
    const model::config::ConfigDocument doc = load_system_config(root);
    system_file_ = root.resolve_path(root.get<std::string>("system_config"));
    system_ = OikeSystemConfig::from_yaml(doc.root());

    const ConfigNode op = root.child("operating_point");
    const auto p = op.get_numbers("target_position_m", 3);
    target_ = Eigen::Vector3d(p[0], p[1], p[2]);
    if (!target_.allFinite()) op.fail("target_position_m", "must be finite");
    for (int i = 0; i < 2; ++i)
      if (!((target_ - system_.centre(i)).z() > 0.0))
        op.fail("target_position_m", fmt::format("must be in front of both units (z > {:g} m)", system_.centre(i).z()));
    loop_break_ = root.get_or<std::string>("loop_break", "ptu_left_delay.u[0]");
    const ConfigNode cmp = root.child("step_comparison");
    offset_ = cmp.get<double>("target_offset_m");
    if (!(std::isfinite(offset_) && offset_ != 0.0)) cmp.fail("target_offset_m", "must be finite and non-zero");
    duration_ = cmp.get<double>("duration_s");
    if (!(duration_ > 10.0 * frame_period())) cmp.fail("duration_s", "must exceed ten frames");
    (void)model::config::checked_samples(cmp, "duration_s", duration_, frame_period(), model::config::kMaxRecordSamples,
                                         "frames");
    try {
      (void)v::source_of_input(*build(Eigen::Vector3d::Zero(), false).diagram, loop_break_);
    } catch (const std::invalid_argument& e) {
      root.fail("loop_break", e.what());
    }
  }

  [[nodiscard]] std::string kind() const override { return "oike2007"; }
  [[nodiscard]] std::vector<std::string> parameter_names() const override { return {}; }

  [[nodiscard]] v::VerifyOutcome evaluate(const v::ParameterSample& parameters) const override {
    if (!parameters.empty()) throw std::invalid_argument("the oike2007 system has no Monte Carlo parameters");
    const double T = frame_period();
    Built op = build(Eigen::Vector3d::Zero(), true);
    const std::string source = v::source_of_input(*op.diagram, loop_break_);
    const v::LinearisedDiagram broken = v::linearise_diagram(
        *op.diagram, op.ctx, op.t, {{{v::LinearInput::Kind::kReplaceInput, loop_break_}}, {source}});
    const v::LoopTransfer loop = v::broken_loop_transfer(broken);
    const v::LinearisedDiagram target = v::linearise_diagram(
        *op.diagram, op.ctx, op.t, {{{v::LinearInput::Kind::kAddToOutput, "target.y[0]"}}, {kComparedOutput}});

    v::VerifyOutcome out{loop, v::analyse_loop(loop), "", {}, {}, {}, {}, {}, {}, {}};
    out.metrics = v::margin_metrics(out.analysis);

    // The step: the target moves by offset_ along x; the left unit's pan should follow by the
    // angle that re-aims it (model::optics::aim_at).
    const Eigen::Vector3d step(offset_, 0.0, 0.0);
    const double pan0 = model::optics::aim_at(system_.centre(0), target_)[0];
    const double amplitude = model::optics::aim_at(system_.centre(0), target_ + step)[0] - pan0;
    out.step_label = fmt::format("left pan angle [rad] for a {:g} m lateral step of the target at {:g} m ({:.4g} rad)",
                                 offset_, target_.z(), amplitude);
    const int samples = static_cast<int>(std::floor(duration_ / T + 1e-9)) + 1;
    add_target_step(out, target.model, offset_, simulate(step, samples), pan0, amplitude, T, kComparedOutput);

    const controllers::OikePidParams& pid = system_.pan_pid;
    out.notes = {
        fmt::format("System: Oike et al.'s controller and plants as systems/oike2007/oike_system.cpp wires them "
                    "(add_oike_controller, add_oike_plants) for {}: pixel -> angle, PID eq. (14)-(18) at {:g} Hz "
                    "(K_p = {:g}, K_i = {:g}, K_d = {:g}), lost-target rule, PTU command delay {:g} s as a {}-slot "
                    "delay line at {:g} s, velocity servo tau = {:g} s, zoom and focus.",
                    system_file_, system_.frame_rate, pid.kp, pid.ki, pid.kd, system_.ptu.latency,
                    system_.ptu.delay_slots(), system_.ptu.delay_step, system_.ptu.servo_time_constant),
        fmt::format("Measurement: the render blocks and the K-means tracker replaced by the ideal stereo measurement "
                    "(geometric_stereo_measurement.hpp): the target centre's projection averaged over the {:g} s "
                    "exposure with the renderer's pose extrapolation, through the same camera model; images and "
                    "K-means clustering cannot be linearised (non-smooth: pixel quantisation, cluster reassignment).",
                    system_.camera.exposure),
        fmt::format("Operating point: target at rest at ({:g}, {:g}, {:g}) m, both units aimed at it (left pan {:.4g} "
                    "rad), after {} frames at rest; linearised block by block (verification/diagram_linearization.hpp): "
                    "base step {:g} s (the delay line), lifted to the frame period {:g} s ({} steps), the delay line and "
                    "the frame sample-and-hold exact (z^-k, no Pade approximant); {} states before reduction.",
                    target_.x(), target_.y(), target_.z(), pan0, kSettleFrames, broken.base_step, broken.model.dt(),
                    broken.steps_per_period, broken.model.num_states()),
        fmt::format("Loop broken at {} (its source {}): L = -{} / {}, negative unity feedback.", loop_break_, source,
                    source, loop_break_),
        fmt::format("Non-smooth blocks, linearised at the operating point: the PTU servo's speed and acceleration "
                    "clamps (+-{:g} rad/s, +-{:g} rad/s^2), the lost-target rule (tracking: passes the command), the "
                    "lenses' rate limits; all inactive at rest. The small step stays inside them if "
                    "K_i / T x the pan step is below the acceleration bound (here {:.3g} rad/s^2 at the first frame "
                    "after the command delay).",
                    system_.ptu.max_speed, system_.ptu.max_acceleration,
                    std::abs((pid.kp + pid.ki + pid.kd) * amplitude / T) / system_.ptu.servo_time_constant),
        "Step metrics without prefix: the nonlinear simulation of the same diagram (steady state = last sample); "
        "prefix linear_: the linear model (steady state = dc gain)."};
    for (std::string& n : v::linearisation_notes(broken)) out.notes.push_back(std::move(n));
    return out;
  }

 private:
  struct Built {
    std::shared_ptr<const model::Diagram> diagram;
    model::DiagramContext ctx;
    double t;
  };

  [[nodiscard]] double frame_period() const { return 1.0 / system_.frame_rate; }

  /// The diagram with the target at target_, stepping by `step` after kSettleFrames; with
  /// `settle` the context at the instant kSettleFrames (the operating point), else the initial one.
  [[nodiscard]] Built build(const Eigen::Vector3d& step, bool settle) const {
    const double T = frame_period();
    const estimation::kmeans::StereoTrackerParams tp =
        oike_tracker_params(system_, estimation::kmeans::CouplingMethod::kRelativeReliability);
    model::DiagramBuilder b;
    b.add<model::StepSource>("target", target_, target_ + step, (kSettleFrames - 0.5) * T, model::Period{T, 0.0}, "m");
    for (int i = 0; i < 2; ++i) add_oike_plants(b, system_, i, model::optics::aim_at(system_.centre(i), target_));
    const OikeControllerPorts ctl = add_oike_controller(
        b, system_, tp, std::make_shared<const GeometricStereoMeasurement>(tp.cameras, tp.period, tp.offset, system_.camera.exposure));
    for (int i = 0; i < 2; ++i) {
      const std::string s = i == 0 ? "left" : "right";
      connect_oike_plants(b, ctl, i);
      b.connect("ptu_" + s + ".rates", "tracker.rates_" + s);
    }
    b.connect("target.y", "tracker.target");
    const auto diagram = b.build();
    if (!settle) return {diagram, diagram->create_context(), 0.0};
    model::Simulator sim(diagram, system_.simulator);
    const double t = kSettleFrames * T;
    sim.advance_to(t);  // the instant at t itself is not processed yet
    return {diagram, copy_states(*diagram, sim), t};
  }

  /// The compared output at the frames from the step instant on.
  [[nodiscard]] Eigen::VectorXd simulate(const Eigen::Vector3d& step, int samples) const {
    const double T = frame_period(), t0 = kSettleFrames * T;
    const Built built = build(step, false);
    model::Simulator sim(built.diagram, system_.simulator);
    return record_samples(sim, T, t0, samples, "ptu_left.angles", kComparedOutput);
  }

  OikeSystemConfig system_;
  std::string system_file_, loop_break_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double offset_ = 0.0, duration_ = 0.0;
};

}  // namespace

std::shared_ptr<const verification::VerifySystem> make_oike_verification(const ConfigNode& root) {
  return std::make_shared<OikeVerification>(root);
}

}  // namespace saccade::systems::oike2007
