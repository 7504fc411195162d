// Wiring of Oike et al.'s binocular active cameras and reading of their configuration; see
// oike_system.hpp.
#include "systems/oike2007/oike_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/late_frame_offset.hpp"
#include "estimation/exposure_angle_history.hpp"
#include "estimation/exposure_state.hpp"
#include "estimation/fixed_threshold_tracker_block.hpp"
#include "model/config/input_limits.hpp"
#include "model/diagram_builder.hpp"
#include "model/imperfections/angle_readout.hpp"
#include "model/imperfections/backlash.hpp"
#include "model/imperfections/calibration_error.hpp"
#include "model/imperfections/camera_auto_exposure.hpp"
#include "model/imperfections/dead_band.hpp"
#include "model/imperfections/exposure_jitter.hpp"
#include "model/imperfections/frame_latency_line.hpp"
#include "model/imperfections/jittered_command_delay.hpp"
#include "model/optics/camera_head.hpp"
#include "model/primitives/sources.hpp"
#include "model/scene/background_config.hpp"
#include "model/scene/camera_render_block.hpp"
#include "model/scene/render_settings_config.hpp"
#include "model/whole_steps.hpp"

namespace saccade::systems::oike2007 {

using model::config::ConfigError;
using model::config::ConfigNode;

Mux2::Mux2(std::string unit) {
  declare_input(model::PortSpec::vector("a", 1, unit));
  declare_input(model::PortSpec::vector("b", 1, unit));
  declare_output(model::PortSpec::vector("y", 2, unit));
}

void Mux2::output(double, const model::BlockState&, const model::InputPorts& u, model::OutputPorts& y) const {
  y[0] << u[0][0], u[1][0];
}

Eigen::Vector3d OikeSystemConfig::centre(int i) const {
  const Eigen::Vector3d left(-0.5 * camera.baseline, 0.0, 0.0);
  if (i == 1 && camera.calibration) return left + camera.calibration->cameras[1].X_C1C.translation();
  return i == 0 ? left : Eigen::Vector3d(0.5 * camera.baseline, 0.0, 0.0);
}

namespace {
Eigen::Vector3d vec3(const ConfigNode& n, const char* key) {
  const auto v = n.get_numbers(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}
std::array<bool, 2> bool_pair(const ConfigNode& n, const char* key) {
  const auto v = n.get_list<bool>(key);
  if (v.size() != 2) n.fail(key, "must list [left, right]");
  return {v[0], v[1]};
}
}  // namespace

OikeSystemConfig OikeSystemConfig::from_yaml(const ConfigNode& root) {
  OikeSystemConfig c;
  c.frame_rate = root.get_or("frame_rate", c.frame_rate);
  c.frames = root.get_or("frames", c.frames);
  if (!(c.frame_rate > 0.0)) root.fail("frame_rate", "must be > 0");
  (void)root.check_in("frames", c.frames, 2, static_cast<int>(model::config::kMaxRecordSamples));
  const double T = 1.0 / c.frame_rate;

  const auto cam = root.child("camera");
  c.camera.width = cam.get_or("width", c.camera.width);
  c.camera.height = cam.get_or("height", c.camera.height);
  c.camera.pixel_pitch = cam.get_or("pixel_pitch", c.camera.pixel_pitch);
  c.camera.f_number = cam.get_or("f_number", c.camera.f_number);
  c.camera.exposure = cam.get_or("exposure", c.camera.exposure);
  c.camera.baseline = cam.get_or("baseline", c.camera.baseline);
  (void)cam.check_in("width", c.camera.width, 16, model::config::kMaxImageSide);
  (void)cam.check_in("height", c.camera.height, 16, model::config::kMaxImageSide);
  if (!(c.camera.pixel_pitch > 0.0)) cam.fail("pixel_pitch", "must be > 0");
  if (!(c.camera.f_number > 0.0)) cam.fail("f_number", "must be > 0");
  if (!(c.camera.exposure >= 0.0 && c.camera.exposure <= T)) cam.fail("exposure", "must lie in [0, 1/frame_rate]");
  if (!(c.camera.baseline > 0.0)) cam.fail("baseline", "must be > 0");
  if (cam.has("calibration")) {
    const std::string file = cam.resolve_path(cam.get<std::string>("calibration"));
    try {
      c.camera.calibration = model::optics::load_head_calibration(file, {"left", "right"}, c.camera.width, c.camera.height);
    } catch (const std::runtime_error& e) {
      cam.fail("calibration", e.what());
    }
    const auto& cal = *c.camera.calibration;
    if (cal.tilt_axis_offset || cal.cameras[0].X_TC || cal.cameras[1].X_TC) {
      cam.fail("calibration", file + ": a hand_eye section is not supported by the Oike system (two separate units)");
    }
  }
  auto& s = c.camera.sensor;
  s.width = c.camera.width;
  s.height = c.camera.height;
  s.output = model::scene::SensorOutput::kBgr;
  s.reference_exposure = c.camera.exposure > 0.0 ? c.camera.exposure : 1.0 / 60.0;
  if (const auto sn = cam.optional_child("sensor")) {
    s.white_level_dn = sn->get_or("white_level_dn", s.white_level_dn);
    s.full_well_electrons = sn->get_or("full_well_electrons", s.full_well_electrons);
    s.read_noise_electrons = sn->get_or("read_noise_electrons", s.read_noise_electrons);
    s.gamma = sn->get_or("gamma", s.gamma);
    s.noise = sn->get_or("noise", s.noise);
  }

  c.render.quality = model::scene::RenderQuality::kFast;  // closed loops draw fast (docs/renderer.md)
  if (const auto r = root.optional_child("render")) model::scene::read_render_settings(*r, c.render);
  c.ptu = model::plants::PtuVelocityUnitParams::from_yaml(root.child("ptu"));
  c.zoom = model::plants::ZoomLensParams::from_yaml(root.child("zoom"));
  c.focus = model::plants::FocusMechanismParams::from_yaml(root.child("focus"));
  const auto pid = root.child("pid");
  c.pan_pid = controllers::OikePidParams::from_yaml(pid.child("pan"), T, 0.0);
  c.tilt_pid = controllers::OikePidParams::from_yaml(pid.child("tilt"), T, 0.0);
  c.pan_pid.axis = 0;
  c.tilt_pid.axis = 1;
  c.tracker = estimation::kmeans::kmeans_tracker_params_from_yaml(root.child("tracker"));
  const auto init = root.child("initialisation");
  c.box_scale = init.get_or("box_scale", c.box_scale);
  c.box_target_centres = init.get_or("target_centres", c.box_target_centres);
  if (!(c.box_scale > 0.0)) init.fail("box_scale", "must be > 0");
  if (c.box_target_centres < 1 || c.box_target_centres > estimation::kmeans::kMaxTargetCentres) {
    init.fail("target_centres", "must be in 1..8");
  }
  if (const auto zf = root.optional_child("zoom_focus")) {
    c.zoom_control = bool_pair(*zf, "zoom_control");
    c.focus_control = bool_pair(*zf, "focus_control");
    if (zf->has("focus_table")) {
      c.focus_table = std::make_shared<const controllers::FocusTable>(controllers::FocusTable::from_yaml(zf->child("focus_table")));
    }
    if (zf->has("lens_map")) {
      // The identified map (`saccade identify focus`) replaces the thin-lens table.
      if (c.focus_table) zf->fail("lens_map", "give either focus_table or lens_map, not both");
      const auto map = model::optics::LensMap::load_file(zf->resolve_path(zf->get<std::string>("lens_map")));
      std::vector<double> d;  // 60 distances, geometric from just beyond the near limit to the far limit
      for (int k = 0; k < 60; ++k) d.push_back(1.05 * c.focus.near_distance * std::pow(c.focus.far_distance / (1.05 * c.focus.near_distance), k / 59.0));
      c.focus_table = zf->build("lens_map", [&] {
        return std::make_shared<const controllers::FocusTable>(controllers::FocusTable::from_lens_map(map, c.zoom.initial_focal_length, d));
      });
    }
    if ((c.focus_control[0] || c.focus_control[1]) && !c.focus_table) zf->fail("focus_table", "is required with focus_control");
  }
  if (const auto sim = root.optional_child("simulator")) c.simulator = model::SimulatorConfig::from_yaml(*sim);
  for (auto& l : c.lost_target.limits) {
    l.velocity_max = c.ptu.max_speed;
    l.acceleration_max = c.ptu.max_acceleration;
  }
  if (const auto lt = root.optional_child("lost_target")) c.lost_target = controllers::TargetLossParams::from_yaml(*lt, c.lost_target);
  c.imperfections = model::imperfections::WorldImperfections::from_root(root);
  if (const auto ctl = root.optional_child("controller")) {
    c.camera_latency.frame_latency = ctl->get_or_in("frame_latency", 0.0, 0.0, 1.0);
    c.camera_latency.predictor = ctl->get_or("latency_predictor", false);
    if (c.camera_latency.predictor && !(c.camera_latency.frame_latency > 0.0)) {
      ctl->fail("latency_predictor", "needs controller.frame_latency > 0");
    }
  }
  if (const auto f = root.optional_child("fixed_threshold_tracker")) {
    estimation::FixedThresholdParams p;
    p.inner_fraction = f->get_or_in("inner_fraction", p.inner_fraction, 0.0, 1.0, model::config::Bound::kExclusive);
    p.percentile = f->get_or_in("percentile", p.percentile, 0.0, 49.0);
    p.margin = f->get_or_in("margin", p.margin, 0.0, 10.0);
    p.search_scale = f->get_or_in("search_scale", p.search_scale, 1.0, 10.0);
    p.min_pixels = f->get_or_in("min_pixels", p.min_pixels, 1, 1000000);
    c.fixed_threshold = p;
  }
  if (const auto w = root.optional_child("world")) {
    // The readout's delay and the command jitter live on the PTU's delay-line grid.
    if (const auto imp = w->optional_child("imperfections")) {
      const double h = c.ptu.delay_step;
      if (!model::whole_steps(c.imperfections.pan_tilt_readout.delay, h)) {
        imp->fail("pan_tilt_readout.delay", fmt::format("must be a whole number of ptu.delay_step ({} s)", h));
      }
      if (c.imperfections.partner_link.delay * c.frame_rate > 30.0 + 1e-9) imp->fail("partner_link.delay", "must be at most 30 frames");
      if (!model::whole_steps(c.imperfections.camera_timing.frame_latency, 1.0 / c.frame_rate)) {
        imp->fail("camera_timing.frame_latency", fmt::format("must be a whole number of frame periods ({} s)", 1.0 / c.frame_rate));
      }
      if (c.imperfections.calibration.model != model::imperfections::CalibrationErrorSpec::Model::kNominal) {
        imp->child("calibration").fail("model", fmt::format("{} is implemented for zhao2011 only (docs/imperfections.md)",
                                                            imp->child("calibration").get<std::string>("model")));
      }
    }
  }
  return c;
}

OikeScene OikeScene::from_yaml(const ConfigNode& node, double duration) {
  const auto tn = node.child("target");
  Eigen::Vector3d hsv(0.0, 0.0, 1.0);
  if (tn.has("hsv")) hsv = vec3(tn, "hsv");
  const auto pattern_name = tn.get<std::string>("pattern");
  model::scene::TargetPattern pattern{};
  try {
    pattern = model::scene::target_pattern_from_string(pattern_name);
  } catch (const std::invalid_argument& e) {
    tn.fail("pattern", e.what());
  }
  model::scene::EllipsoidTarget target(vec3(tn, "semi_axes"), pattern, hsv);

  const auto tr = node.child("trajectory");
  tr.refuse_renamed("type", "kind");
  const auto type = tr.get<std::string>("kind");
  std::shared_ptr<const model::scene::Trajectory> trajectory;
  std::optional<PendulumRelease> pendulum;
  if (type == "pendulum") {
    pendulum = PendulumRelease{vec3(tr, "pivot"), tr.get<double>("length"), tr.get<double>("theta0"),
                               vec3(tr, "swing_direction"), duration + 1.0};
    trajectory = std::make_shared<model::scene::PendulumTrajectory>(pendulum->pivot, pendulum->length, pendulum->theta0,
                                                                    pendulum->swing_direction, pendulum->duration);
  } else if (type == "linear") {
    trajectory = std::make_shared<model::scene::LinearTrajectory>(vec3(tr, "start"), vec3(tr, "velocity"),
                                                                  tr.get_or("bob_amplitude", 0.0),
                                                                  tr.get_or("bob_frequency", 0.0));
  } else {
    tr.fail("kind", "must be pendulum or linear");
  }

  const auto bn = node.child("background");
  const model::scene::BackgroundSettings bg = model::scene::background_settings_from_yaml(bn);

  auto scene = std::make_shared<model::scene::Scene>();
  try {
    scene->background = std::make_shared<const model::scene::Background>(bg);
  } catch (const std::invalid_argument& e) {
    bn.fail("texel", e.what());  // the background's own checks (sizes, texel, patches), named in this file
  }
  scene->targets.push_back({target, trajectory});
  return OikeScene{scene, trajectory, target, pendulum};
}

namespace {
/// A trajectory seen `lead` seconds later: at(t) = base.at(t + lead).
class LeadTrajectory final : public model::scene::Trajectory {
 public:
  LeadTrajectory(std::shared_ptr<const model::scene::Trajectory> base, double lead) : base_(std::move(base)), lead_(lead) {}
  [[nodiscard]] model::scene::TargetState at(double t) const override { return base_->at(t + lead_); }

 private:
  std::shared_ptr<const model::scene::Trajectory> base_;
  double lead_;
};
}  // namespace

OikeScene OikeScene::released(double theta0_offset, double release_lead) const {
  if (!pendulum) throw std::logic_error("OikeScene::released: the trajectory is not a pendulum");
  if (!(release_lead >= 0.0)) throw std::invalid_argument("OikeScene::released: release_lead must be >= 0");
  OikeScene out = *this;
  out.pendulum->theta0 += theta0_offset;
  std::shared_ptr<const model::scene::Trajectory> swing = std::make_shared<model::scene::PendulumTrajectory>(
      out.pendulum->pivot, out.pendulum->length, out.pendulum->theta0, out.pendulum->swing_direction,
      out.pendulum->duration + release_lead);
  out.trajectory = release_lead > 0.0 ? std::make_shared<LeadTrajectory>(swing, release_lead) : swing;
  auto s = std::make_shared<model::scene::Scene>(*scene);
  s->targets.front().trajectory = out.trajectory;
  out.scene = s;
  return out;
}

std::shared_ptr<const model::optics::CameraHead> fv_ptz_head(const OikeSystemConfig& c, int i) {
  // FV-PTZ (Sec. 2): one camera with its optical centre on the pan/tilt intersection; the pan
  // axis stands at the optical centre. The lens and intrinsics at the zoom's initial focal length
  // and the focus's initial distance; the render block's zoom/focus inputs and the tracker
  // rescale them every frame (CameraIntrinsics::scaled_focal_length).
  const double f0 = c.zoom.initial_focal_length;
  const model::optics::ThinLens lens(f0, c.camera.f_number, c.focus.in_focus_distance(c.focus.initial_position));
  if (c.camera.calibration) {
    const auto& cal = c.camera.calibration->cameras[static_cast<std::size_t>(i)];
    return std::make_shared<const model::optics::CameraHead>(
        model::optics::single_camera_unit(c.centre(i), lens, cal.intrinsics, cal.X_C1C.linear()));
  }
  return std::make_shared<const model::optics::CameraHead>(model::optics::single_camera_unit(
      c.centre(i), lens,
      model::optics::CameraIntrinsics::from_lens(f0, c.camera.pixel_pitch, c.camera.width, c.camera.height)));
}

estimation::kmeans::StereoCameraGeometry fv_ptz_geometry(const OikeSystemConfig& c, int i) {
  return estimation::kmeans::StereoCameraGeometry{fv_ptz_head(c, i), 1, c.zoom.initial_focal_length};
}

std::shared_ptr<const model::optics::CameraHead> fv_ptz_world_head(const OikeSystemConfig& c, int i) {
  const auto& spec = c.imperfections.calibration;
  if (!spec.enabled()) return fv_ptz_head(c, i);
  return fv_ptz_true_head(c, i, model::imperfections::draw_calibration_error(spec, c.imperfections.seed, i));
}

std::shared_ptr<const model::optics::CameraHead> fv_ptz_true_head(const OikeSystemConfig& c, int i,
                                                                  const model::imperfections::CameraCalibrationError& e) {
  const auto model_head = fv_ptz_head(c, i);
  const model::optics::HeadCamera& cam = model_head->camera(1);
  return std::make_shared<const model::optics::CameraHead>(model::optics::single_camera_unit(
      c.centre(i) + e.centre, cam.lens, e.true_intrinsics(cam.intrinsics), e.true_rotation(cam.R_HC)));
}

estimation::kmeans::StereoCameraGeometry fv_ptz_world_geometry(const OikeSystemConfig& c, int i) {
  return estimation::kmeans::StereoCameraGeometry{fv_ptz_world_head(c, i), 1, c.zoom.initial_focal_length};
}

int partner_delay_frames(const OikeSystemConfig& c) {
  return static_cast<int>(std::ceil(c.imperfections.partner_link.delay * c.frame_rate - 1e-9));
}

model::scene::CameraRenderSettings fv_ptz_render_settings(const OikeSystemConfig& c, int i) {
  model::scene::CameraRenderSettings cs;
  cs.camera_number = 1;
  cs.noise_stream = 2 * c.noise_run + i;  // left 0, right 1 (run 0): both heads' only camera is number 1
  cs.frame_period = 1.0 / c.frame_rate;
  cs.exposure = c.camera.exposure;
  cs.pixel_pitch = c.camera.pixel_pitch;
  cs.sensor = c.camera.sensor;
  cs.zoom_focus_inputs = true;
  return cs;
}

model::scene::CameraRenderSettings fv_ptz_world_render_settings(const OikeSystemConfig& c, int i) {
  model::scene::CameraRenderSettings cs = fv_ptz_render_settings(c, i);
  const auto& lighting = c.imperfections.lighting;
  cs.optical_filter = lighting.optics;
  cs.gains_input = lighting.camera_response();
  const auto& timing = c.imperfections.camera_timing;
  cs.latency = timing.frame_latency;
  cs.exposure_offset =
      model::imperfections::exposure_offsets(timing.exposure_jitter, c.imperfections.seed, static_cast<std::uint64_t>(cs.noise_stream));
  return cs;
}

std::optional<model::imperfections::CameraAutoExposureParams> fv_ptz_camera_response(const OikeSystemConfig& c) {
  const auto& lighting = c.imperfections.lighting;
  if (!lighting.camera_response()) return std::nullopt;
  model::imperfections::CameraAutoExposureParams ap;
  ap.period = 1.0 / c.frame_rate;
  ap.gamma = c.camera.sensor.gamma;
  ap.output = c.camera.sensor.output;
  ap.width = c.camera.width;
  ap.height = c.camera.height;
  ap.exposure_time_constant = lighting.auto_exposure.time_constant;
  ap.min_gain = lighting.auto_exposure.min_gain;
  ap.max_gain = lighting.auto_exposure.max_gain;
  ap.white_balance_time_constant = lighting.white_balance.time_constant;
  return ap;
}

std::shared_ptr<const model::scene::Scene> oike_world_scene(const OikeSystemConfig& c,
                                                            const std::shared_ptr<const model::scene::Scene>& scene) {
  if (!c.imperfections.lighting.illumination.enabled()) return scene;
  auto lit = std::make_shared<model::scene::Scene>(*scene);
  lit->light = c.imperfections.lighting.illumination;
  return lit;
}

estimation::kmeans::StereoTrackerParams oike_tracker_params(const OikeSystemConfig& c,
                                                           estimation::kmeans::CouplingMethod method) {
  estimation::kmeans::StereoTrackerParams tp;
  tp.tracker = c.tracker;
  tp.method = method;
  tp.period = 1.0 / c.frame_rate;
  tp.partner_delay_frames = partner_delay_frames(c);
  for (int i = 0; i < 2; ++i) tp.cameras[static_cast<size_t>(i)] = fv_ptz_geometry(c, i);
  return tp;
}

cv::Rect oike_initial_box(const OikeSystemConfig& c, const OikeScene& scene, const Eigen::Vector3d& p0, int i) {
  return oike_initial_box(c, scene, p0, i, *fv_ptz_head(c, i));
}

cv::Rect oike_initial_box(const OikeSystemConfig& c, const OikeScene& scene, const Eigen::Vector3d& p0, int i,
                          const model::optics::CameraHead& unit) {
  // The target is on the platform's axis in the first frame: the box is its projected extent
  // about the pixel where its centre projects, through the unit's camera at the initial zoom,
  // the unit aimed by the controller's model.
  const model::optics::CameraIntrinsics& K = unit.camera(1).intrinsics;
  const Eigen::Vector2d q0 = model::optics::aim_at(c.centre(i), p0);
  Eigen::Vector2d centre(K.cx(), K.cy());
  const bool on_axis = unit.camera(1).R_HC.isIdentity(0.0) &&
                       unit.X_WC(1, 0.0, 0.0).translation().isApprox(c.centre(i), 0.0);
  if (!on_axis) {
    // A camera turned or moved in its unit: the centre is off the principal point.
    if (const auto px = K.project(unit.X_WC(1, q0[0], q0[1]).inverse() * p0)) centre = *px;
  }
  const double z = (p0 - c.centre(i)).norm();
  const double half_w = c.box_scale * K.fx() * scene.target.semi_axes().x() / z;
  const double half_h = c.box_scale * K.fy() * scene.target.semi_axes().y() / z;
  return cv::Rect(static_cast<int>(std::lround(centre.x() - half_w)), static_cast<int>(std::lround(centre.y() - half_h)),
                  static_cast<int>(std::lround(2 * half_w)), static_cast<int>(std::lround(2 * half_h)));
}

OikeControllerPorts add_oike_controller(model::DiagramBuilder& b, const OikeSystemConfig& c,
                                        const estimation::kmeans::StereoTrackerParams& tp,
                                        std::shared_ptr<const model::Block> tracker_block) {
  const char* side[2] = {"left", "right"};
  OikeControllerPorts ports;
  for (int i = 0; i < 2; ++i) {
    const std::string s = side[i];
    const auto& geo = tp.cameras[static_cast<size_t>(i)];
    b.add<controllers::TargetAngleOffset>("angle_" + s, geo.intrinsics(), geo.reference_focal_length);
    if (const double L = c.camera_latency.frame_latency; L > 0.0) {
      // A known camera latency: the frame was exposed over [t - L - e, t - L]. The tracker's
      // epipolar line and triangulation take the unit's angles at the exposure's end (as they
      // take them at t without latency), s the target's direction at its middle (the blurred
      // centroid's instant, as v_cam's exposure angles), about the angles v_cam refers to.
      estimation::ExposureAngleHistoryParams hp;
      hp.period = c.pan_pid.period;
      hp.offset = c.pan_pid.offset;
      hp.ages = {L, L + 0.5 * c.camera.exposure};
      b.add<estimation::ExposureAngleHistory>("frame_angles_" + s, hp);
      controllers::LateFrameOffsetParams op;
      op.R_HC = geo.unit->camera(geo.camera_number).R_HC;
      op.period = c.pan_pid.period;
      op.offset = c.pan_pid.offset;
      op.predictor_horizon = c.camera_latency.predictor ? L : 0.0;
      b.add<controllers::LateFrameOffset>("late_offset_" + s, op);
    }
    b.add<controllers::OikePidAxis>("pid_" + s + "_pan", c.pan_pid);
    b.add<controllers::OikePidAxis>("pid_" + s + "_tilt", c.tilt_pid);
    b.add<Mux2>("mux_" + s, "rad/s");
    // The rule's inputs and rate are the controller's whatever the config said.
    controllers::TargetLossParams loss = c.lost_target;
    loss.command = controllers::TargetLossParams::Command::kVelocity;
    loss.status_size = 2;
    loss.reliability_size = 2;
    loss.valid_size = 0;
    loss.period = c.pan_pid.period;
    loss.offset = c.pan_pid.offset;
    b.add<controllers::TargetLossGate>("lost_target_" + s, loss);
  }
  if (tracker_block) {
    b.add_block("tracker", std::move(tracker_block));
  } else {
    b.add<estimation::kmeans::StereoTrackerBlock>("tracker", tp);
  }
  for (int i = 0; i < 2; ++i) {
    const std::string s = side[i];
    auto& p = ports.cameras[static_cast<size_t>(i)];
    p.frame = "tracker.frame_" + s;
    p.focal_length = {"tracker.focal_length_" + s, "angle_" + s + ".focal_length"};
    b.connect("tracker.centre_" + s, "angle_" + s + ".centre");
    std::string s_port = "angle_" + s + ".s";
    if (c.camera_latency.frame_latency > 0.0) {
      const std::string history = "frame_angles_" + s, late = "late_offset_" + s;
      p.angles = {history + ".angle", "lost_target_" + s + ".angles"};
      p.unit_rates = {history + ".rate"};
      p.reference_angles = {late + ".reference"};
      b.connect(history + ".angles_0", "tracker.angles_" + s);
      b.connect(history + ".angles_1", late + ".exposure");
      b.connect(s_port, late + ".s_image");
      s_port = late + ".s";
    } else {
      p.angles = {"tracker.angles_" + s, "lost_target_" + s + ".angles"};
    }
    for (const char* axis : {"pan", "tilt"}) {
      const std::string pid = "pid_" + s + "_" + axis;
      b.connect(s_port, pid + ".s");
      p.rates.push_back(pid + ".v_cam");
    }
    b.connect("pid_" + s + "_pan.v_u", "mux_" + s + ".a");
    b.connect("pid_" + s + "_tilt.v_u", "mux_" + s + ".b");
    b.connect("mux_" + s + ".y", "lost_target_" + s + ".command");
    b.connect("tracker.status", "lost_target_" + s + ".status");
    b.connect("tracker.reliability", "lost_target_" + s + ".reliability");
    p.rate_command = "lost_target_" + s + ".command";
    // Sec. 5: zoom and focus from the stereo distance (a sampled block of the controller, so the
    // simulation's lens plants and the hardware run's zoom-focus units take the same commands).
    controllers::ZoomFocusParams zp;
    zp.camera = i;
    zp.zoom_control = c.zoom_control[static_cast<size_t>(i)];
    zp.focus_control = c.focus_control[static_cast<size_t>(i)];
    zp.reference_focal_length = c.zoom.initial_focal_length;
    zp.hold_focus_position = c.focus.initial_position;
    zp.period = 1.0 / c.frame_rate;
    const controllers::FocusTable table =
        c.focus_table ? *c.focus_table : controllers::FocusTable({1.0, 2.0}, {c.focus.initial_position, c.focus.initial_position});
    b.add<controllers::ZoomFocusController>("zf_" + s, zp, table);
    b.connect("tracker.distance", "zf_" + s + ".distance");
    p.focal_length_command = "zf_" + s + ".focal_length_command";
    p.focus_command = "zf_" + s + ".focus_command";
  }
  ports.distance = "tracker.distance";
  ports.lost_state = "lost_target_left.state";
  return ports;
}

void add_oike_plants(model::DiagramBuilder& b, const OikeSystemConfig& c, int i, const Eigen::Vector2d& initial_angles) {
  const std::string s = i == 0 ? "left" : "right";
  model::plants::PtuVelocityUnitParams ptu = c.ptu;
  ptu.initial_angles = initial_angles;
  const auto& imp = c.imperfections;
  const std::string unit = "ptu_" + s;
  if (imp.command_link.enabled()) {
    // A latency that varies per command in place of the unit's fixed delay line (same ports).
    model::imperfections::JitteredCommandDelayParams jp;
    jp.latency = ptu.latency;
    jp.jitter = imp.command_link.jitter;
    jp.step = ptu.delay_step;
    jp.offset = ptu.delay_offset;
    jp.command_period = 1.0 / c.frame_rate;
    jp.seed = imp.seed ^ (0x6a697474ULL + static_cast<std::uint64_t>(i));  // one sequence per unit
    b.add<model::imperfections::JitteredCommandDelay>(unit + "_delay", jp);
  } else if (imp.drive.dead_band > 0.0) {
    b.add<model::plants::PtuCommandDelay>(unit + "_delay", ptu);
  }
  if (imp.command_link.enabled() || imp.drive.dead_band > 0.0) {
    b.add<model::plants::PtuVelocityServo>(unit, ptu);
    if (imp.drive.dead_band > 0.0) {
      // The unit's controller takes speeds in whole positions per second: what rounds to 0 moves nothing.
      b.add<model::imperfections::DeadBand>(unit + "_dead_band", 2, imp.drive.dead_band, "rad/s");
      b.connect(unit + "_delay.y", unit + "_dead_band.u");
      b.connect(unit + "_dead_band.y", unit + ".rate_command");
    } else {
      b.connect(unit + "_delay.y", unit + ".rate_command");
    }
  } else {
    model::plants::add_ptu_velocity_unit(b, unit, ptu);
  }
  if (imp.drive.backlash > 0.0) {
    // The worm gear's play between the stepper and the camera: the camera turns with the load,
    // the unit reports its step count (the motor side).
    model::imperfections::BacklashParams bp;
    bp.width = imp.drive.backlash;
    bp.step = 0.25 * ptu.delay_step;
    bp.offset = ptu.delay_offset;
    bp.initial_load_angles = initial_angles;
    b.add<model::imperfections::Backlash>("backlash_" + s, bp);
    b.connect(unit + ".angles", "backlash_" + s + ".angles");
    b.connect(unit + ".rates", "backlash_" + s + ".rates");
  }
  if (imp.pan_tilt_readout.enabled()) {
    model::imperfections::AngleReadoutParams rp;
    rp.resolution = imp.pan_tilt_readout.resolution;
    rp.delay = imp.pan_tilt_readout.delay;
    rp.step = ptu.delay_step;
    rp.offset = ptu.delay_offset;
    rp.initial_angles = initial_angles;
    b.add<model::imperfections::AngleReadout>("readout_" + s, rp);
    b.connect("ptu_" + s + ".angles", "readout_" + s + ".angles");
  }
  // v_cam of eq. (14): the unit's mean rate between the exposures of the last two frames, as the
  // hardware boundary measures it (estimation/exposure_state.hpp, systems/runs/oike2007_run.cpp),
  // so that v_obj = v_Robj + v_cam is the target's rate over the very interval of eq. (15)'s
  // v_Robj. The exposure's instant is its middle, t_k - e/2: the blurred blob's centroid, which
  // the tracker measures, is the target seen from the angles q(t_k) - q'(t_k) e/2 (the
  // renderer's pose extrapolation over [t_k - e, t_k]). docs/oike2007.md, "PID gains".
  const model::Period frame{1.0 / c.frame_rate, 0.0};
  b.add<model::ClockSource>("clock_" + s, 0.0, frame);
  b.add<model::ClockSource>("exposure_time_" + s, -0.5 * c.camera.exposure, frame);
  b.add<estimation::ExposureAngles>("exposure_angles_" + s);
  b.add<estimation::ExposureRate>("exposure_rate_" + s, 1.0 / c.frame_rate);
  b.add<model::plants::ZoomLens>("zoom_" + s, c.zoom);
  b.add<model::plants::FocusMechanism>("focus_" + s, c.focus);
}

std::string oike_camera_angle_port(const OikeSystemConfig& c, int i) {
  const std::string s = i == 0 ? "left" : "right";
  return (c.imperfections.drive.backlash > 0.0 ? "backlash_" : "ptu_") + s + ".angles";
}

std::string oike_angle_readout_port(const OikeSystemConfig& c, int i) {
  const std::string s = i == 0 ? "left" : "right";
  return (c.imperfections.pan_tilt_readout.enabled() ? "readout_" : "ptu_") + s + ".angles";
}

void connect_oike_plants(model::DiagramBuilder& b, const OikeSystemConfig& c, const OikeControllerPorts& ctl, int i) {
  const std::string s = i == 0 ? "left" : "right";
  const auto& p = ctl.cameras[static_cast<size_t>(i)];
  // The controller reads the angles through the readout (if any): the tracker's epipolar line,
  // the lost-target rule and v_cam (the exposure's angles) all see what the unit reports.
  const std::string read = oike_angle_readout_port(c, i);
  for (const auto& to : p.angles) b.connect(read, to);
  for (const auto& to : p.focal_length) b.connect("zoom_" + s + ".focal_length", to);
  b.connect(read, "exposure_angles_" + s + ".angle");
  b.connect("ptu_" + s + ".rates", "exposure_angles_" + s + ".rate");
  b.connect("clock_" + s + ".y", "exposure_angles_" + s + ".now");
  b.connect("exposure_time_" + s + ".y", "exposure_angles_" + s + ".stamp");
  b.connect("exposure_angles_" + s + ".angles", "exposure_rate_" + s + ".angles");
  b.connect("exposure_time_" + s + ".y", "exposure_rate_" + s + ".stamp");
  b.connect("ptu_" + s + ".rates", "exposure_rate_" + s + ".rate");
  for (const auto& to : p.rates) b.connect("exposure_rate_" + s + ".v_cam", to);
  for (const auto& to : p.unit_rates) b.connect("ptu_" + s + ".rates", to);
  for (const auto& to : p.reference_angles) b.connect("exposure_angles_" + s + ".angles", to);
  b.connect(p.rate_command, "ptu_" + s + "_delay.u");
  b.connect(p.focal_length_command, "zoom_" + s + ".focal_length_command");
  b.connect(p.focus_command, "focus_" + s + ".focus_command");
}

OikeDiagram build_oike_diagram(const OikeSystemConfig& c, const OikeScene& scene,
                               estimation::kmeans::CouplingMethod method) {
  const auto& lighting = c.imperfections.lighting;
  auto renderer = std::make_shared<const model::scene::SceneRenderer>(oike_world_scene(c, scene.scene), c.render);
  const Eigen::Vector3d p0 = scene.trajectory->at(0.0).p_W;
  const char* side[2] = {"left", "right"};

  estimation::kmeans::StereoTrackerParams tp = oike_tracker_params(c, method);
  OikeDiagram out;
  model::DiagramBuilder b;
  // The simulated boundary: render blocks, PTU plants, zoom lenses and focus mechanisms around
  // the shared discrete controller (add_oike_controller, which includes the zoom/focus control).
  for (int i = 0; i < 2; ++i) {
    const std::string s = side[i];
    const Eigen::Vector2d q0 = model::optics::aim_at(c.centre(i), p0);
    out.initial_angles[static_cast<size_t>(i)] = {q0[0], q0[1]};

    // The renderer draws through the true unit (camera model and kinematics): the tracker's
    // model itself unless world.imperfections.calibration makes the two differ.
    const auto world_unit =
        c.imperfections.calibration.enabled() ? fv_ptz_world_head(c, i) : tp.cameras[static_cast<size_t>(i)].unit;
    b.add<model::scene::CameraRenderBlock>("cam_" + s, renderer, world_unit, fv_ptz_world_render_settings(c, i));
    if (const auto response = fv_ptz_camera_response(c)) {
      b.add<model::imperfections::CameraAutoExposure>("camera_response_" + s, *response);
    }

    auto& init = tp.initialisation[static_cast<size_t>(i)];
    init.mode = estimation::kmeans::TrackerInitialisation::Mode::kBox;
    init.box_target_centres = c.box_target_centres;
    init.box = oike_initial_box(c, scene, p0, i, *world_unit);
    if (c.fixed_threshold) {
      estimation::FixedThresholdTrackerParams fp;
      fp.threshold = *c.fixed_threshold;
      fp.box = init.box;
      fp.width = c.camera.width;
      fp.height = c.camera.height;
      fp.period = 1.0 / c.frame_rate;
      b.add<estimation::FixedThresholdTrackerBlock>("fixed_" + s, fp);
    }

    add_oike_plants(b, c, i, q0);
  }
  const OikeControllerPorts ctl = add_oike_controller(b, c, tp);
  for (int i = 0; i < 2; ++i) {
    const std::string s = side[i];
    connect_oike_plants(b, c, ctl, i);
    // The camera turns with the load (behind the play, if any) and, with a frame latency, the
    // frame delivered now was exposed L ago: its pose and lens come through the latency line.
    const std::string load = c.imperfections.drive.backlash > 0.0 ? "backlash_" + s : "ptu_" + s;
    std::array<std::string, 4> render_inputs = {load + ".angles", load + ".rates", "zoom_" + s + ".focal_length",
                                                "focus_" + s + ".focus_distance"};
    const std::array<std::string, 4> ports = {"angles", "rates", "focal_length", "focus_distance"};
    if (c.imperfections.camera_timing.frame_latency > 0.0) {
      model::imperfections::FrameLatencyLineParams lp;
      lp.ports = {{"angles", 2, "rad"}, {"rates", 2, "rad/s"}, {"focal_length", 1, "m"}, {"focus_distance", 1, "m"}};
      lp.latency = c.imperfections.camera_timing.frame_latency;
      lp.frame_period = 1.0 / c.frame_rate;
      b.add<model::imperfections::FrameLatencyLine>("cam_" + s + "_latency", lp);
      for (size_t k = 0; k < 4; ++k) {
        b.connect(render_inputs[k], "cam_" + s + "_latency." + ports[k]);
        render_inputs[k] = "cam_" + s + "_latency." + ports[k];
      }
    }
    for (size_t k = 0; k < 4; ++k) b.connect(render_inputs[k], "cam_" + s + "." + ports[k]);
    b.connect("cam_" + s + ".frame", ctl.cameras[static_cast<size_t>(i)].frame);
    if (lighting.camera_response()) {
      b.connect("cam_" + s + ".frame", "camera_response_" + s + ".frame");
      b.connect("camera_response_" + s + ".gains", "cam_" + s + ".gains");
    }
    if (c.fixed_threshold) b.connect("cam_" + s + ".frame", "fixed_" + s + ".frame");
  }
  out.diagram = b.build();
  return out;
}

}  // namespace saccade::systems::oike2007
