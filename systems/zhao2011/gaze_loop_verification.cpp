// The gaze loop around the servo-step system's linearised diagram; see
// gaze_loop_verification.hpp.
#include "systems/zhao2011/gaze_loop_verification.hpp"

#include <fmt/format.h>

#include <cmath>

#include "systems/step/servo_step_verification.hpp"
#include "systems/verify_systems.hpp"
#include "verification/conversions.hpp"
#include "verification/interconnect.hpp"
#include "verification/linearize.hpp"
#include "verification/transfer_function.hpp"

namespace saccade::systems::zhao2011 {
namespace {

namespace v = verification;
using model::config::ConfigNode;

class GazeLoopVerification final : public v::VerifySystem {
 public:
  explicit GazeLoopVerification(const ConfigNode& root) {
    const model::config::ConfigDocument doc = load_system_config(root);
    system_file_ = root.resolve_path(root.get<std::string>("system_config"));
    servo_ = step::ServoStepConfig::from_yaml(doc.root());
    if (const auto sim = doc.root().optional_child("simulator")) simulator_ = model::SimulatorConfig::from_yaml(*sim);
    const ConfigNode op = root.child("operating_point");
    angle_ = op.get<double>("angle_rad");
    if (!std::isfinite(angle_)) op.fail("angle_rad", "must be finite");
    const ConfigNode vision = root.child("vision");
    const double f = vision.get<double>("focal_length_m");
    vision.refuse_renamed("pixel_pitch_m", "pixel_pitch");
    const double delta = vision.get<double>("pixel_pitch");
    if (!(f > 0.0)) vision.fail("focal_length_m", "must be > 0");
    if (!(delta > 0.0)) vision.fail("pixel_pitch", "must be > 0");
    image_gain_ = f / delta;
    latency_frames_ = vision.get<int>("latency_frames");
    if (latency_frames_ < 0) vision.fail("latency_frames", "must be >= 0");
    const ConfigNode gaze = root.child("gaze");
    kp_ = gaze.get<double>("kp_rad_per_px");
    ki_ = gaze.get<double>("ki_rad_per_px_s");
    if (!(std::isfinite(kp_) && std::isfinite(ki_) && kp_ >= 0.0 && ki_ >= 0.0 && kp_ + ki_ > 0.0))
      gaze.fail("ki_rad_per_px_s", "kp_rad_per_px and ki_rad_per_px_s must be >= 0 and not both 0");
  }

  [[nodiscard]] std::string kind() const override { return "gaze_loop"; }
  [[nodiscard]] std::vector<std::string> parameter_names() const override { return v::motor_parameter_names(); }

  [[nodiscard]] v::VerifyOutcome evaluate(const v::ParameterSample& parameters) const override {
    step::ServoStepConfig servo = servo_;
    servo.motor = v::with_motor_parameters(servo_.motor, parameters);
    const step::ServoStepLinearisation inner = step::linearise_servo_step(servo, angle_, "motor.voltage", simulator_);
    const v::StateSpace t_s = v::remove_unused_states(inner.reference.model);
    const double T = t_s.dt();
    // C_g(z) = k_p + k_i T z / (z - 1) = ((k_p + k_i T) z - k_p) / (z - 1), rad/px.
    const v::StateSpace c_g = v::to_state_space(v::TransferFunction({kp_ + ki_ * T, -kp_}, {1.0, -1.0}, T));
    const v::StateSpace camera = v::StateSpace::gain(Eigen::MatrixXd::Constant(1, 1, image_gain_), T);
    const v::LoopTransfer loop(v::series(v::series(t_s, camera), c_g), latency_frames_ * T);
    v::VerifyOutcome out{loop, v::analyse_loop(loop), "", {}, {}, {}, {}, {}, {}, {}};
    out.metrics = v::loop_metrics(out.analysis);
    out.step_label = "camera angle [rad] for a unit step of the target angle";
    out.linear_step = out.analysis.step;
    out.linear_step_info = out.analysis.step_info;
    out.notes = {
        fmt::format("Inner loop: the servo-step system of {} (JointServo at {:g} Hz, K_p = {:g} V/rad, K_d = {:g} "
                    "V s/rad, on the DcMotorAxis, J = {:.4g} kg m^2), its diagram linearised block by block at rest "
                    "at {:g} rad (Coulomb friction removed) and closed: T_s(z) from the reference to the angle.",
                    system_file_, 1.0 / T, servo.servo.pid.kp, servo.servo.pid.kd, servo.motor.total_inertia(), angle_),
        fmt::format("Vision (by hand, not Zhao et al.'s blocks): image error e = (f/delta)(theta_target - theta), "
                    "f/delta = {:g} px/rad; {} frame(s) of processing latency at the servo rate.",
                    image_gain_, latency_frames_),
        fmt::format("Gaze law (by hand, not the WeightedCentroidController): r_k = r_(k-1) + k_p (e_k - e_(k-1)) + "
                    "k_i T e_k, i.e. C_g(z) = k_p + k_i T z/(z-1), k_p = {:g} rad/px, k_i = {:g} rad/(px s).",
                    kp_, ki_),
        "L(z) = C_g(z) (f/delta) z^-m T_s(z) under unity feedback of the camera angle; step metrics are of "
        "the linear gaze closed loop (no nonlinear simulation of this loop)."};
    return out;
  }

 private:
  step::ServoStepConfig servo_;
  model::SimulatorConfig simulator_;
  std::string system_file_;
  double angle_ = 0.0, image_gain_ = 0.0, kp_ = 0.0, ki_ = 0.0;
  int latency_frames_ = 0;
};

}  // namespace

std::shared_ptr<const verification::VerifySystem> make_gaze_loop_verification(const ConfigNode& root) {
  return std::make_shared<GazeLoopVerification>(root);
}

}  // namespace saccade::systems::zhao2011
