// Config reading, wiring and simulation of the Zhao et al. system; see zhao2011_system.hpp.
#include "systems/zhao2011/zhao2011_system.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "estimation/velocity_observer.hpp"
#include "model/config/input_limits.hpp"
#include "model/optics/switching_points.hpp"
#include "model/recorder.hpp"
#include "model/scene/background_config.hpp"
#include "model/scene/camera_render_block.hpp"
#include "model/scene/render_settings_config.hpp"
#include "model/simulator.hpp"
#include "systems/progress.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"
#include "systems/zhao2011/zhao2011_imperfections.hpp"
#include "systems/zhao2011/zhao_live_view.hpp"
#include "view/simulation_view.hpp"

namespace saccade::systems::zhao2011 {

namespace {

using model::config::ConfigNode;

Eigen::Vector3d vec3(const ConfigNode& node, std::string_view key) {
  const auto v = node.get_numbers(key, 3);
  return {v[0], v[1], v[2]};
}

std::shared_ptr<const model::scene::Trajectory> parse_trajectory(const ConfigNode& node, std::string& description) {
  const auto kind = node.get<std::string>("kind");
  if (kind == "circle") {
    const Eigen::Vector3d centre = vec3(node, "centre_m");
    const double radius = node.get<double>("radius_m");
    const double rate = node.get<double>("rev_per_s");
    const double phase = node.get_or<double>("phase_rad", 0.0);
    description = fmt::format("circle of radius {:g} mm at depth {:g} mm, {:g} rev/s", radius * 1e3, centre.z() * 1e3, rate);
    return node.build("kind", [&] { return std::make_shared<const model::scene::CircleTrajectory>(centre, radius, rate, phase); });
  }
  if (kind == "back_and_forth") {
    const auto xy = node.get_numbers("xy_m", 2);
    const double z_near = node.get<double>("z_near_m"), z_far = node.get<double>("z_far_m");
    const double f = node.get<double>("frequency_hz");
    description = fmt::format("back and forth {:g} <-> {:g} mm at {:g} Hz", z_near * 1e3, z_far * 1e3, f);
    return node.build("kind", [&] {
      return std::make_shared<const model::scene::BackAndForthTrajectory>(Eigen::Vector2d(xy[0], xy[1]), z_near, z_far, f);
    });
  }
  if (kind == "csv") {
    const std::string file = node.resolve_path(node.get<std::string>("file"));
    description = "recorded path " + std::filesystem::path(file).filename().string();
    return node.build("file", [&] { return std::make_shared<const model::scene::CsvTrajectory>(file); });
  }
  node.fail("kind", fmt::format("must be circle, back_and_forth or csv (got '{}')", kind));
}

std::array<double, 3> three(const ConfigNode& node, std::string_view key, double fallback) {
  if (!node.has(key)) return {fallback, fallback, fallback};
  if (node.is_list(key)) {
    const auto v = node.get_numbers(key, 3);
    return {v[0], v[1], v[2]};
  }
  const double x = node.get<double>(key);
  return {x, x, x};
}

}  // namespace

int Zhao2011Config::camera_for_depth(double z) const { return model::optics::camera_for_depth(z, switching_points); }

void read_zhao2011_imaging(const ConfigNode& root, Zhao2011Config& c) {
  c.name = std::filesystem::path(root.file()).stem().string();
  const ConfigNode head = root.child("camera_head");
  if (head.has("file")) {
    const std::string file = head.resolve_path(head.get<std::string>("file"));
    c.head = std::make_shared<const model::optics::CameraHeadConfig>(model::optics::load_camera_head_config(file));
  } else {
    c.head = std::make_shared<const model::optics::CameraHeadConfig>(model::optics::parse_camera_head_config(head));
  }
  if (c.head->head.camera_count() != 4) head.fail("cameras", "the Zhao system needs exactly 4 cameras");
  c.switching_points = head.build("switching_points", [&] {
    return model::optics::switching_points_in_force(c.head->error_model(), c.head->switching_points);
  });
  c.breakpoints = model::optics::weight_breakpoints(c.switching_points);  // eq. (17)-(20)

  if (const auto scene = root.optional_child("scene")) {
    // The flat keys of earlier configs; the background: mapping is every system's (docs/configs.md).
    const std::pair<const char*, const char*> renamed[] = {
        {"background_distance_m", "background.distance"}, {"background_seed", "background.seed"},
        {"background_patches", "background.patches"},      {"background_min_patch_m", "background.min_patch"},
        {"background_max_patch_m", "background.max_patch"},
        {"background_excluded_hue_half_width_deg", "background.excluded_half_width_deg"}};
    for (const auto& [old_key, new_key] : renamed) scene->refuse_renamed(old_key, new_key);
    if (const auto bn = scene->optional_child("background")) {
      c.background = bn->get_or<bool>("enabled", true);
      c.background_settings = model::scene::background_settings_from_yaml(*bn, c.background_settings);
    }
  }

  const ConfigNode camera = root.child("camera");
  camera.refuse_renamed("frame_rate_hz", "frame_rate");
  camera.refuse_renamed("exposure_s", "exposure");
  const double rate = camera.get<double>("frame_rate");
  if (!(rate > 0.0)) camera.fail("frame_rate", "must be > 0");
  c.frame_period = 1.0 / rate;
  c.exposure = camera.get<double>("exposure");
  if (!(c.exposure > 0.0 && c.exposure <= c.frame_period)) camera.fail("exposure", "must be in (0, 1 / frame_rate]");
  c.sensor.width = c.head->head.camera(1).intrinsics.width();
  c.sensor.height = c.head->head.camera(1).intrinsics.height();
  c.sensor.output = model::scene::SensorOutput::kBayerRggb;
  c.sensor.white_level_dn = camera.get_or<double>("white_level_dn", c.sensor.white_level_dn);
  // The lighting is set so that white gives white_level_dn at the chosen exposure.
  c.sensor.reference_exposure = c.exposure;
  c.sensor.noise = camera.get_or<bool>("noise", true);
  c.render.max_subsamples = camera.get_or<int>("max_subsamples", 8);
  c.render.subsample_pixels = camera.get_or<double>("subsample_pixels", 1.0);
  // Closed loops draw with the fast renderer unless a config asks for the reference (its
  // fidelity against the reference on the tracking window: docs/renderer.md, "Fast mode").
  c.render.quality = model::scene::RenderQuality::kFast;
  if (const auto r = root.optional_child("render")) model::scene::read_render_settings(*r, c.render);

  c.vision.width = c.sensor.width;
  c.vision.height = c.sensor.height;
  c.vision.period = c.frame_period;
  if (const auto vision = root.optional_child("vision")) {
    c.vision.min_mass = vision->get_or<std::int64_t>("min_mass", c.vision.min_mass);
    c.vision.window = vision->get_or<int>("window_px", c.vision.window);
    vision->build("min_mass", [&] {  // the block's own checks, each reported against its key
      estimation::ZhaoVisionParams whole = c.vision;
      whole.window = 0;
      (void)estimation::ZhaoVisionBlock(whole);
    });
    vision->build("window_px", [&] { (void)estimation::ZhaoVisionBlock(c.vision); });
  }
}

Zhao2011Config parse_zhao2011_config(const ConfigNode& root) {
  Zhao2011Config c;
  read_zhao2011_imaging(root, c);
  c.duration = root.get<double>("duration_s");
  if (!(c.duration > 0.0)) root.fail("duration_s", "must be > 0");
  c.acquisition = root.get_or<double>("acquisition_s", c.acquisition);
  if (!(c.acquisition >= 0.0 && c.acquisition < c.duration)) root.fail("acquisition_s", "must be in [0, duration_s)");
  (void)model::config::checked_samples(root, "duration_s", c.duration, c.frame_period, model::config::kMaxRecordSamples,
                                       "frames (at camera.frame_rate)");
  c.trajectory = parse_trajectory(root.child("trajectory"), c.trajectory_description);

  c.controller.period = c.frame_period;
  c.controller.breakpoints = c.breakpoints;
  c.controller.switching_points = c.switching_points;
  if (const auto ctl = root.optional_child("controller")) {
    if (ctl->is_list("image_target")) {
      const auto v = ctl->get_numbers("image_target", 2);
      c.controller.image_target = controllers::ImageTarget::kFixed;
      c.controller.fixed_target = {v[0], v[1]};
    } else if (ctl->has("image_target")) {
      const auto s = ctl->get<std::string>("image_target");
      if (s != "principal_point") ctl->fail("image_target", "must be principal_point or a pixel [u, v]");
    }
    c.controller.max_correction = ctl->get_or<double>("max_correction_rad", c.controller.max_correction);
    c.controller.fallback_depth = ctl->get_or<double>("fallback_depth_m", c.controller.fallback_depth);
    c.controller.feed_forward = ctl->get_or<bool>("feed_forward", c.controller.feed_forward);
    const auto weighting = ctl->get_or<std::string>("weights", "eq16");
    if (weighting == "selected") c.controller.weighting = controllers::CentroidWeighting::kSelected;
    else if (weighting != "eq16") ctl->fail("weights", fmt::format("must be eq16 (the paper) or selected (got '{}')", weighting));
    ctl->build([&] { c.controller.validate(c.head->head.camera_count()); });
  }

  const ConfigNode predictor = root.child("predictor");
  const bool predict = predictor.get<bool>("enabled");
  c.filter.mode = predict ? estimation::TargetFilterMode::kKalman : estimation::TargetFilterMode::kHold;
  c.filter.period = c.frame_period;
  const auto sa = three(predictor, "sigma_a_mps2", 50.0), sr = three(predictor, "sigma_r_m", 1e-3);
  for (size_t i = 0; i < 3; ++i) c.filter.noise[i] = {sa[i], sr[i]};
  // Default lead: the age of a measurement when the controller uses it: one frame of processing
  // latency plus half the exposure (the centroid is the exposure's mean position).
  c.filter.lead = predictor.get_or<double>("lead_s", c.frame_period + 0.5 * c.exposure);
  c.filter.max_coast = predictor.get_or<int>("max_coast", c.filter.max_coast);
  c.filter.gate_sigma = predictor.get_or<double>("gate_sigma", c.filter.gate_sigma);
  c.filter.initial_velocity_sigma = predictor.get_or<double>("initial_velocity_sigma_mps", c.filter.initial_velocity_sigma);
  const auto model = predictor.get_or<std::string>("motion_model", "constant_velocity");
  if (model == "constant_acceleration") {
    if (predictor.has("sigma_a_mps2")) {
      predictor.fail("sigma_a_mps2", "is the constant-velocity model's process noise; the constant-acceleration model takes "
                                     "sigma_j_mps3 (docs/zhao2011.md, section 4)");
    }
    c.filter.motion_model = estimation::MotionModel::kConstantAcceleration;
    c.filter.sigma_j = three(predictor, "sigma_j_mps3", c.filter.sigma_j[0]);
    c.filter.initial_acceleration_sigma =
        predictor.get_or<double>("initial_acceleration_sigma_mps2", c.filter.initial_acceleration_sigma);
  } else if (model != "constant_velocity") {
    predictor.fail("motion_model", fmt::format("must be constant_velocity or constant_acceleration (got '{}')", model));
  }
  predictor.build([&] { c.filter.validate(); });
  c.compare_predictor = root.get_or<bool>("compare_predictor", true);

  if (const auto obs = root.optional_child("velocity_observer")) {
    c.velocity_observer = obs->get<bool>("enabled");
    c.velocity_observer_bandwidth = obs->get_or<double>("bandwidth_hz", c.velocity_observer_bandwidth);
    obs->build("bandwidth_hz", [&] { (void)estimation::AlphaBetaGains::critically_damped(c.velocity_observer_bandwidth, c.frame_period); });
  }

  if (const auto platform = root.optional_child("platform")) c.platform = model::plants::PanTiltParams::from_yaml(*platform);
  const ConfigNode servo = root.child("servo");
  c.servo_pan = controllers::JointServoAxis::from_yaml(servo.child("pan"), &c.platform.pan);
  c.servo_tilt = controllers::JointServoAxis::from_yaml(servo.child("tilt"), &c.platform.tilt);
  if (std::abs(c.servo_pan.pid.period - c.frame_period) > 1e-12 || std::abs(c.servo_tilt.pid.period - c.frame_period) > 1e-12) {
    servo.fail("pan.pid.period", "must equal 1 / camera.frame_rate (the servo runs at the vision rate)");
  }

  const auto acquisition = root.get_or<std::string>("acquisition", "point_at_target");
  if (acquisition == "point_at_target") c.point_at_target = true;
  else if (acquisition == "home") c.point_at_target = false;
  else root.fail("acquisition", "must be point_at_target or home");

  if (const auto sim = root.optional_child("simulator")) c.simulator = model::SimulatorConfig::from_yaml(*sim);
  c.lost_target.lost_cycles = 25;  // 50 ms at 500 fps
  c.lost_target.found_cycles = 5;
  for (auto& l : c.lost_target.limits) l = {-3.14159, 3.14159, 5.0, 50.0};
  if (const auto lt = root.optional_child("lost_target")) c.lost_target = controllers::TargetLossParams::from_yaml(*lt, c.lost_target);
  if (const auto strips = root.optional_child("strips")) {
    c.strip_start = strips->get_or<double>("start_s", c.strip_start);
    c.strip_period = strips->get_or<double>("period_s", c.strip_period);
    c.strip_count = strips->get_or<int>("count", c.strip_count);
    if (!(c.strip_period > 0.0) || c.strip_count < 0 || c.strip_start < 0.0) strips->fail("period_s", "strips need period_s > 0, count >= 0, start_s >= 0");
  }
  read_zhao2011_imperfections(root, c);
  return c;
}

const std::vector<double>& Zhao2011Run::column(const std::string& name) const {
  const auto it = log.find(name);
  if (it == log.end()) throw std::invalid_argument("Zhao2011Run: no column '" + name + "'");
  return it->second;
}

model::scene::CameraRenderSettings camera_render_settings(const Zhao2011Config& c, int number) {
  model::scene::CameraRenderSettings p;
  p.camera_number = number;
  p.frame_period = c.frame_period;
  p.exposure = c.exposure;
  p.pixel_pitch = c.head->pixel_pitch;
  p.sensor = c.sensor;
  // world.imperfections.optics: the lens PSF and the OLPF on the radiance (off: the defocus disc alone).
  p.optical_filter = c.imperfections.lighting.optics;
  return p;
}

Zhao2011Run run_zhao2011(const Zhao2011Config& c, bool use_prediction, bool keep_strips, const std::string& label,
                         view::SimulationView* live) {
  const auto start = std::chrono::steady_clock::now();
  ControllerOptions options = controller_options(c);
  options.use_prediction = use_prediction;
  const SimulationDiagram diagram = zhao2011_simulation_diagram(c, options);
  model::Simulator sim(diagram.diagram, c.simulator);
  place_simulated_platform(sim.diagram(), sim.context(), start_angles(c));
  if (live) live->attach(sim, model::Period{c.frame_period, 0.0}, std::make_unique<ZhaoLiveView>(*diagram.diagram, c.vision.pattern));
  const std::vector<std::string> recorded = {
      "vision.centroids", "vision.mass", "vision.border", "vision.pair", "vision.status", "vision.frame_angles",
      "vision.frame_valid", "stereo.position", "stereo.position_head", "stereo.depth", "stereo.camera", "stereo.valid",
      "target_filter.prediction", "target_filter.valid", "controller.reference", "lost_target.command",
      "lost_target.state", "controller.reference_rate", "platform.angles",
      "platform.velocities", "platform.currents", "velocity_observer.velocity", "servo.voltage"};
  model::Recorder rec(sim, model::Period{c.frame_period, 0.0}, recorded);

  Zhao2011Run run;
  run.use_prediction = use_prediction;
  if (keep_strips && c.strip_count > 0) {
    std::vector<model::PortLocator> frames;
    for (int i = 1; i <= 4; ++i) frames.push_back(sim.diagram().output_locator(fmt::format("camera_{}.frame", i)));
    sim.add_monitor(model::Period{c.strip_period, c.strip_start}, frames, [&run, frames, &c](double t, const model::DiagramContext& ctx) {
      if (static_cast<int>(run.strips.size()) >= c.strip_count) return;
      StripFrame s;
      s.t = t;
      for (size_t i = 0; i < 4; ++i) s.frames[i] = ctx.output(frames[i]).frame.clone();
      run.strips.push_back(std::move(s));
    });
  }
  {
    Progress progress(label, c.duration);
    const int chunks = std::max(1, static_cast<int>(std::ceil(c.duration / 0.02)));
    for (int k = 1; k <= chunks; ++k) {
      // Slightly past the end so the instant at t = duration is recorded too.
      sim.advance_to(c.duration * k / chunks + (k == chunks ? 0.5 * c.frame_period : 0.0));
      progress.update(std::min(sim.time(), c.duration));
    }
    progress.finish();
  }
  run.t = rec.times();
  run.columns = rec.column_names();
  for (int k = 0; k < static_cast<int>(run.columns.size()); ++k) run.log[run.columns[static_cast<size_t>(k)]] = rec.column(k);
  for (const model::scene::CameraRenderBlock* cam : diagram.cameras) run.background_hits += cam->background_hits();
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace saccade::systems::zhao2011
