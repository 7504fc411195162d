// Zhao et al.'s controller and its two boundaries (wiring only); see zhao2011_definition.hpp.
#include "systems/zhao2011/zhao2011_definition.hpp"

#include <fmt/format.h>

#include "controllers/joint_servo.hpp"
#include "controllers/target_loss_gate.hpp"
#include "controllers/weighted_centroid.hpp"
#include "estimation/target_kalman_filter.hpp"
#include "estimation/velocity_observer.hpp"
#include "estimation/zhao_stereo_block.hpp"
#include "estimation/zhao_vision_block.hpp"
#include "model/imperfections/angle_readout.hpp"
#include "model/imperfections/backlash.hpp"
#include "model/imperfections/dead_band.hpp"
#include "model/imperfections/exposure_jitter.hpp"
#include "model/imperfections/frame_latency_line.hpp"
#include "model/optics/pan_tilt_kinematics.hpp"
#include "model/plants/pan_tilt_platform.hpp"
#include "model/scene/background.hpp"
#include "model/scene/target.hpp"

namespace saccade::systems::zhao2011 {

Eigen::Vector2d start_angles(const Zhao2011Config& c) {
  if (!c.point_at_target) return Eigen::Vector2d::Zero();
  // From the pan-axis origin (W's origin for the zero mount of the paper's head).
  return model::optics::aim_at(c.head->head.mount().base_offset, c.trajectory->at(0.0).p_W);
}

ControllerOptions controller_options(const Zhao2011Config& c) {
  return {c.filter.mode == estimation::TargetFilterMode::kKalman, start_angles(c)};
}

Zhao2011Controller add_zhao2011_controller(model::DiagramBuilder& b, const Zhao2011Config& c, const ControllerOptions& o,
                                           std::shared_ptr<const model::Block> vision) {
  const model::optics::CameraHead& head = c.head->head;
  if (vision) b.add_block("vision", std::move(vision));
  else b.add<estimation::ZhaoVisionBlock>("vision", c.vision);
  b.add<estimation::ZhaoStereoBlock>("stereo", head, c.switching_points, c.frame_period);
  estimation::TargetFilterParams filter = c.filter;
  filter.mode = o.use_prediction ? estimation::TargetFilterMode::kKalman : estimation::TargetFilterMode::kHold;
  b.add<estimation::TargetFilterBlock>("target_filter", filter);
  controllers::WeightedCentroidParams ctl = c.controller;
  ctl.use_prediction = o.use_prediction;
  ctl.initial_reference = o.initial_reference;
  b.add<controllers::WeightedCentroidController>("controller", head, ctl);
  // The lost-target rule between the controller and the unit's reference; its inputs and rate
  // are the controller's.
  controllers::TargetLossParams loss = c.lost_target;
  loss.command = controllers::TargetLossParams::Command::kPosition;
  loss.status_size = loss.reliability_size = 0;
  loss.valid_size = 1;
  loss.period = c.frame_period;
  loss.offset = 0.0;
  b.add<controllers::TargetLossGate>("lost_target", loss);

  b.connect("vision.centroids", "stereo.centroids");
  b.connect("vision.pair", "stereo.pair");
  b.connect("vision.frame_angles", "stereo.frame_angles");
  b.connect("stereo.position", "target_filter.position");
  b.connect("stereo.valid", "target_filter.valid");
  b.connect("vision.centroids", "controller.centroids");
  b.connect("vision.frame_angles", "controller.frame_angles");
  b.connect("target_filter.prediction", "controller.target");
  b.connect("target_filter.valid", "controller.target_valid");
  b.connect("target_filter.velocity", "controller.target_velocity");
  b.connect("controller.reference", "lost_target.command");
  b.connect("stereo.valid", "lost_target.valid");

  Zhao2011Controller out;
  for (int i = 1; i <= 4; ++i) out.frame_inputs[static_cast<size_t>(i - 1)] = fmt::format("vision.frame_{}", i);
  out.angle_inputs = {"vision.angles", "controller.angles", "lost_target.angles"};
  out.reference_output = "lost_target.command";
  out.reference_rate_output = "controller.reference_rate";
  out.lost_state_output = "lost_target.state";
  return out;
}

std::shared_ptr<const model::scene::SceneRenderer> scene_renderer(const Zhao2011Config& c, bool with_flower) {
  auto scene = std::make_shared<model::scene::Scene>();
  if (c.background) scene->background = std::make_shared<const model::scene::Background>(c.background_settings);
  if (with_flower) scene->targets.push_back({model::scene::EllipsoidTarget::zhao2011_flower(), c.trajectory});
  // world.imperfections.illumination: a window and a light gradient (off: the uniform light).
  scene->light = c.imperfections.lighting.illumination;
  return std::make_shared<const model::scene::SceneRenderer>(scene, c.render);
}

LoadPorts zhao2011_load_ports(const Zhao2011Config& c) {
  if (c.imperfections.drive.backlash > 0.0) return {"backlash.angles", "backlash.rates"};
  return {"platform.angles", "platform.velocities"};
}

void add_zhao2011_actuator(model::DiagramBuilder& b, const Zhao2011Config& c, const Zhao2011Controller& ctl) {
  const auto& imp = c.imperfections;
  b.add<estimation::VelocityObserverBlock>(
      "velocity_observer", 2, estimation::AlphaBetaGains::critically_damped(c.velocity_observer_bandwidth, c.frame_period),
      c.frame_period);
  const auto& servo = b.add<controllers::JointServo>("servo", std::vector<controllers::JointServoAxis>{c.servo_pan, c.servo_tilt});
  b.add<model::plants::PanTiltPlatform>("platform", c.platform);
  // world.imperfections (all off: the wiring of the perfect world). The load turns behind the
  // drive's play; a DYNAMIXEL's encoder sits on its output shaft, so the servo's own loop, the
  // velocity observer and the controller all read the load, in encoder counts; the controller
  // one Sync Read late.
  const LoadPorts load = zhao2011_load_ports(c);
  if (imp.drive.backlash > 0.0) {
    model::imperfections::BacklashParams bp;
    bp.width = imp.drive.backlash;
    bp.step = c.imperfection_step();
    bp.initial_load_angles = start_angles(c);
    b.add<model::imperfections::Backlash>("backlash", bp);
    b.connect("platform.angles", "backlash.angles");
    b.connect("platform.velocities", "backlash.rates");
  }
  std::string encoder = load.angles;
  if (imp.pan_tilt_readout.resolution > 0.0) {
    model::imperfections::AngleReadoutParams ep;
    ep.resolution = imp.pan_tilt_readout.resolution;
    ep.step = c.frame_period;
    b.add<model::imperfections::AngleReadout>("encoder", ep);
    b.connect(load.angles, "encoder.angles");
    encoder = "encoder.angles";
  }
  std::string read = encoder;
  if (imp.pan_tilt_readout.delay > 0.0) {
    model::imperfections::AngleReadoutParams rp;
    rp.resolution = imp.pan_tilt_readout.resolution;
    rp.delay = imp.pan_tilt_readout.delay;
    rp.step = c.imperfection_step();
    rp.initial_angles = start_angles(c);
    b.add<model::imperfections::AngleReadout>("readout", rp);
    b.connect(load.angles, "readout.angles");
    read = "readout.angles";
  }
  for (const std::string& input : ctl.angle_inputs) b.connect(read, input);
  b.connect(ctl.reference_output, "servo.reference");
  b.connect(encoder, "servo.angle");
  b.connect(encoder, "velocity_observer.angle");
  if (servo.has_velocity_input()) {
    b.connect(c.velocity_observer ? "velocity_observer.velocity" : load.rates, "servo.velocity");
  }
  if (servo.has_reference_rate_input()) b.connect(ctl.reference_rate_output, "servo.reference_rate");
  if (imp.drive.dead_band > 0.0) {
    b.add<model::imperfections::DeadBand>("drive_dead_band", 2, imp.drive.dead_band, "V");
    b.connect("servo.voltage", "drive_dead_band.u");
    b.connect("drive_dead_band.y", "platform.voltage");
  } else {
    b.connect("servo.voltage", "platform.voltage");
  }
}

model::scene::CameraRenderSettings world_camera_render_settings(const Zhao2011Config& c, int number) {
  model::scene::CameraRenderSettings settings = camera_render_settings(c, number);
  const auto& timing = c.imperfections.camera_timing;
  settings.latency = timing.frame_latency;
  settings.exposure_offset =
      model::imperfections::exposure_offsets(timing.exposure_jitter, c.imperfections.seed, static_cast<std::uint64_t>(number));
  return settings;
}

std::array<const model::scene::CameraRenderBlock*, 4> add_zhao2011_simulation(
    model::DiagramBuilder& b, const Zhao2011Config& c, const Zhao2011Controller& ctl,
    const std::shared_ptr<const model::scene::SceneRenderer>& renderer) {
  add_zhao2011_actuator(b, c, ctl);
  // The world's head: the truth (world.imperfections.calibration), the controller's otherwise.
  const auto head = c.world_head ? c.world_head : std::make_shared<const model::optics::CameraHead>(c.head->head);
  const auto& timing = c.imperfections.camera_timing;
  LoadPorts pose = zhao2011_load_ports(c);
  if (timing.frame_latency > 0.0) {
    // The four cameras expose together: one line of the head's pose serves all of them.
    model::imperfections::FrameLatencyLineParams lp;
    lp.ports = {{"angles", 2, "rad"}, {"rates", 2, "rad/s"}};
    lp.latency = timing.frame_latency;
    lp.frame_period = c.frame_period;
    b.add<model::imperfections::FrameLatencyLine>("camera_latency", lp);
    b.connect(pose.angles, "camera_latency.angles");
    b.connect(pose.rates, "camera_latency.rates");
    pose = {"camera_latency.angles", "camera_latency.rates"};
  }
  std::array<const model::scene::CameraRenderBlock*, 4> cameras{};
  for (int i = 1; i <= 4; ++i) {
    const std::string name = fmt::format("camera_{}", i);
    cameras[static_cast<size_t>(i - 1)] = &b.add<model::scene::CameraRenderBlock>(name, renderer, head, world_camera_render_settings(c, i));
    b.connect(pose.angles, name + ".angles");
    b.connect(pose.rates, name + ".rates");
    b.connect(name + ".frame", ctl.frame_inputs[static_cast<size_t>(i - 1)]);
  }
  return cameras;
}

void place_simulated_platform(const model::Diagram& d, model::DiagramContext& ctx, const Eigen::Vector2d& q0) {
  Eigen::VectorXd& xc = ctx.state(d.block_index("platform")).xc;
  xc[1] = q0[0];  // PanTiltPlatform's state: [i_p, psi, omega_p, i_t, phi, omega_t]
  xc[4] = q0[1];
  // The load starts where the motor does, centred in the play, and the readout's line holds
  // that pose (world.imperfections).
  for (int i = 0; i < d.num_blocks(); ++i) {
    Eigen::VectorXd& xd = ctx.state(i).xd;
    if (d.block_name(i) == "backlash") xd = q0;
    if (d.block_name(i) == "readout") xd = q0.replicate(xd.size() / 2, 1);
  }
}

void add_zhao2011_hardware(model::DiagramBuilder& b, const Zhao2011Controller& ctl) {
  for (size_t i = 0; i < 4; ++i) b.export_input(kCameraNames[i], ctl.frame_inputs[i]);
  for (const std::string& input : ctl.angle_inputs) b.export_input("angle", input);
  b.export_output("angle_command", ctl.reference_output);
  b.export_output("lost_state", ctl.lost_state_output);
}

SimulationDiagram zhao2011_simulation_diagram(const Zhao2011Config& c, const ControllerOptions& o) {
  model::DiagramBuilder b;
  const Zhao2011Controller ctl = add_zhao2011_controller(b, c, o);
  SimulationDiagram out;
  out.cameras = add_zhao2011_simulation(b, c, ctl, scene_renderer(c));
  out.diagram = b.build();
  return out;
}

std::shared_ptr<const model::Diagram> zhao2011_hardware_diagram(const Zhao2011Config& c, const ControllerOptions& o) {
  model::DiagramBuilder b;
  add_zhao2011_hardware(b, add_zhao2011_controller(b, c, o));
  return b.build();
}

}  // namespace saccade::systems::zhao2011
