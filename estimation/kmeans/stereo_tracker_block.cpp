// Stereo K-means tracking block: both trackers, relative-reliability coupling, epipolar shift and
// visual-line triangulation in one frame; see stereo_tracker_block.hpp.
#include "estimation/kmeans/stereo_tracker_block.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "estimation/triangulation.hpp"

namespace saccade::estimation::kmeans {

KMeansTrackerParams kmeans_tracker_params_from_yaml(const model::config::ConfigNode& node) {
  KMeansTrackerParams p;
  p.non_target_centres = node.get_or("non_target_centres", p.non_target_centres);
  p.mass_percent = node.get_or("mass_percent", p.mass_percent);
  if (node.has("colour_weights")) {
    const auto w = node.get_numbers("colour_weights", 3);
    p.colour_weights = Eigen::Vector3d(w[0], w[1], w[2]);
  }
  p.position_scale = node.get_or("position_scale", p.position_scale);
  p.min_target_pixels = node.get_or("min_target_pixels", p.min_target_pixels);
  p.min_semi_axis_px = node.get_or("min_semi_axis_px", p.min_semi_axis_px);
  p.box_kmeans_iterations = node.get_or("box_kmeans_iterations", p.box_kmeans_iterations);
  p.contour_sample_spacing_px = node.get_or("contour_sample_spacing_px", p.contour_sample_spacing_px);
  p.max_non_target_centres = node.get_or("max_non_target_centres", p.max_non_target_centres);
  p.interior_sectors = node.get_or("interior_sectors", p.interior_sectors);
  p.interior_min_pixels = node.get_or("interior_min_pixels", p.interior_min_pixels);
  p.interior_min_reliability = node.get_or("interior_min_reliability", p.interior_min_reliability);
  // The tracker's own checks, reported against this node.
  node.build([&] { (void)KMeansTracker(p); });
  return p;
}

double target_image_size(const KMeansTrackerState& state) noexcept {
  const double det = state.ellipse.covariance.determinant();
  return det > 0.0 ? 4.0 * std::pow(det, 0.25) : 0.0;
}

namespace {
// Everything KMeansTracker::initialise / initialise_from_box would refuse on a frame of the
// camera's size, decided here: the first frame's initialisation runs inside the loop's step,
// which must not throw.
void check_initialisation(const TrackerInitialisation& init, int width, int height, const char* camera) {
  const auto inside = [&](const Eigen::Vector2d& p) {
    return p.allFinite() && p.x() >= -0.5 && p.y() >= -0.5 && p.x() < width - 0.5 && p.y() < height - 0.5;
  };
  if (init.mode == TrackerInitialisation::Mode::kPoints) {
    if (init.target_points.empty() || static_cast<int>(init.target_points.size()) > kMaxTargetCentres) {
      throw std::invalid_argument(fmt::format("StereoTrackerBlock: camera {} initialisation needs 1..{} target points",
                                              camera, kMaxTargetCentres));
    }
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : init.target_points) {
      if (!inside(p)) {
        throw std::invalid_argument(
            fmt::format("StereoTrackerBlock: camera {} initialisation target point outside the image", camera));
      }
      centroid += p;
    }
    centroid /= static_cast<double>(init.target_points.size());
    if (!init.background_point.allFinite() || !((init.background_point - centroid).squaredNorm() > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "StereoTrackerBlock: camera {} initialisation background point must be finite and off the target centroid",
          camera));
    }
    return;
  }
  if (init.box_target_centres < 1 || init.box_target_centres > kMaxTargetCentres) {
    throw std::invalid_argument(fmt::format("StereoTrackerBlock: camera {} initialisation box_target_centres must be in 1..{}",
                                            camera, kMaxTargetCentres));
  }
  const cv::Rect& b = init.box;
  if (b.width < 2 || b.height < 2 || b.x < 0 || b.y < 0 || b.x + b.width > width || b.y + b.height > height) {
    throw std::invalid_argument(fmt::format(
        "StereoTrackerBlock: camera {} initialisation box must be at least 2 x 2 and inside the {} x {} image", camera,
        width, height));
  }
}
}  // namespace

StereoTrackerBlock::StereoTrackerBlock(const StereoTrackerParams& params)
    : params_(params), tracker_(params.tracker) {
  if (!(std::isfinite(params_.period) && params_.period > 0.0)) {
    throw std::invalid_argument("StereoTrackerBlock: period must be > 0");
  }
  if (!(std::isfinite(params_.offset) && params_.offset >= 0.0)) {
    throw std::invalid_argument("StereoTrackerBlock: offset must be >= 0");
  }
  if (!(params_.max_line_angle > 0.0 && params_.max_line_angle <= 1.5707963267948966)) {
    throw std::invalid_argument("StereoTrackerBlock: max_line_angle must be in (0, pi/2]");
  }
  const char* names[2] = {"left", "right"};
  for (int i = 0; i < 2; ++i) {
    const auto& cam = params_.cameras[static_cast<size_t>(i)];
    if (!cam.unit) throw std::invalid_argument(fmt::format("StereoTrackerBlock: camera {} has no unit", names[i]));
    if (cam.camera_number < 1 || cam.camera_number > cam.unit->camera_count()) {
      throw std::invalid_argument(fmt::format("StereoTrackerBlock: camera {} camera_number {} is not in 1..{}", names[i],
                                              cam.camera_number, cam.unit->camera_count()));
    }
    if (cam.intrinsics().width() < 2 || cam.intrinsics().height() < 2) {
      throw std::invalid_argument(fmt::format("StereoTrackerBlock: camera {} width/height must be >= 2", names[i]));
    }
    if (!(std::isfinite(cam.reference_focal_length) && cam.reference_focal_length > 0.0)) {
      throw std::invalid_argument(
          fmt::format("StereoTrackerBlock: camera {} reference_focal_length must be > 0", names[i]));
    }
    check_initialisation(params_.initialisation[static_cast<size_t>(i)], cam.intrinsics().width(),
                         cam.intrinsics().height(), names[i]);
  }
  if ((params_.cameras[1].unit->X_WC(params_.cameras[1].camera_number, 0.0, 0.0).translation() -
       params_.cameras[0].unit->X_WC(params_.cameras[0].camera_number, 0.0, 0.0).translation())
          .norm() <= 0.0) {
    throw std::invalid_argument("StereoTrackerBlock: the two optical centres coincide (baseline 0)");
  }
  for (int i = 0; i < 2; ++i) {
    const auto& cam = params_.cameras[static_cast<size_t>(i)];
    declare_input(model::PortSpec::image(std::string("frame_") + names[i], cam.intrinsics().height(),
                                         cam.intrinsics().width(), CV_8UC3));
  }
  declare_input(model::PortSpec::vector("angles_left", 2, "rad"));
  declare_input(model::PortSpec::vector("angles_right", 2, "rad"));
  declare_input(model::PortSpec::vector("focal_length_left", 1, "m"));
  declare_input(model::PortSpec::vector("focal_length_right", 1, "m"));
  declare_output(model::PortSpec::vector("centre_left", 2, "px"));
  declare_output(model::PortSpec::vector("centre_right", 2, "px"));
  declare_output(model::PortSpec::vector("reliability", 2, "1"));
  declare_output(model::PortSpec::vector("weight", 1, "1"));
  declare_output(model::PortSpec::vector("constrained", 1, "1"));
  declare_output(model::PortSpec::vector("shift", 2, "px"));
  declare_output(model::PortSpec::vector("size", 2, "px"));
  declare_output(model::PortSpec::vector("target", 3, "m"));
  declare_output(model::PortSpec::vector("distance", 2, "m"));
  declare_output(model::PortSpec::vector("status", 2, "1"));
  if (params_.partner_delay_frames < 0 || params_.partner_delay_frames > 30) {
    throw std::invalid_argument("StereoTrackerBlock: partner_delay_frames must be in 0..30");
  }
  declare_discrete_state(kStateSize + 2 * PartnerObservation::kPackedSize * params_.partner_delay_frames);
}

StereoFrameResult StereoTrackerBlock::process(bool initialised, const std::array<KMeansTrackerState, 2>& states,
                                              const std::array<cv::Mat, 2>& frames,
                                              const std::array<Eigen::Vector2d, 2>& angles,
                                              const std::array<double, 2>& focal_lengths,
                                              const std::array<PartnerObservation, 2>& partner) const {
  StereoFrameResult r;
  std::array<KMeansTrackerState, 2> in = states;
  if (!initialised) {
    for (size_t i = 0; i < 2; ++i) {
      const auto& init = params_.initialisation[i];
      in[i] = init.mode == TrackerInitialisation::Mode::kPoints
                  ? tracker_.initialise(frames[i], init.target_points, init.background_point)
                  : tracker_.initialise_from_box(frames[i], init.box, init.box_target_centres);
    }
  }
  for (size_t i = 0; i < 2; ++i) {
    const auto step = tracker_.step(frames[i], in[i]);
    r.states[i] = step.state;
    r.status[i] = step.status;
  }
  const std::array<std::optional<model::optics::CameraView>, 2> views = {
      params_.cameras[0].view(focal_lengths[0], angles[0][0], angles[0][1]),
      params_.cameras[1].view(focal_lengths[1], angles[1][0], angles[1][1])};
  if (params_.partner_delay_frames == 0) {
    r.decision = decide_coupling(params_.method, r.states[0].reliability, r.states[1].reliability);
    if (!views[0] || !views[1]) return r;  // no valid zoom: no epipolar shift, no triangulation
    const size_t c = r.decision.constrained == StereoCamera::kLeft ? 0 : 1;
    const size_t ref = 1 - c;
    if (r.decision.weight > 0.0) constrain(r, c, *views[c], *views[ref], r.states[ref].ellipse.centre, r.decision.weight);
  } else {
    // Two computers: each decides with its own reliability now and the partner's stale one.
    r.decision = CouplingDecision{StereoCamera::kRight, 0.0};
    const std::array<KMeansTrackerState, 2> own = r.states;  // both decide on their own unshifted centres
    for (size_t c = 0; c < 2; ++c) {
      const PartnerObservation& p = partner[1 - c];
      if (!p.valid || !views[c]) continue;
      const double r_left = c == 0 ? own[0].reliability : p.reliability;
      const double r_right = c == 1 ? own[1].reliability : p.reliability;
      const CouplingDecision d = decide_coupling(params_.method, r_left, r_right);
      const size_t dc = d.constrained == StereoCamera::kLeft ? 0 : 1;
      if (dc != c || !(d.weight > 0.0)) continue;
      const auto view_p = params_.cameras[1 - c].view(p.focal_length, p.angles[0], p.angles[1]);
      if (!view_p) continue;
      StereoFrameResult one = r;
      constrain(one, c, *views[c], *view_p, p.centre, d.weight);
      r.states[c] = one.states[c];
      if (d.weight > r.decision.weight) {
        r.decision = d;
        r.shift = one.shift;
        r.applied_shift = one.applied_shift;
      }
    }
    if (!views[0] || !views[1]) {
      for (size_t i = 0; i < 2; ++i) r.observed[i] = {true, r.states[i].ellipse.centre, angles[i], focal_lengths[i], r.states[i].reliability};
      return r;
    }
  }
  for (size_t i = 0; i < 2; ++i) {
    r.centres_B[i] = views[i]->centre_W();
    r.observed[i] = {true, r.states[i].ellipse.centre, angles[i], focal_lengths[i], r.states[i].reliability};
  }
  r.target_B = triangulate_midpoint(views[0]->centre_W(),
                                    model::optics::visual_line_direction(*views[0], r.states[0].ellipse.centre),
                                    views[1]->centre_W(),
                                    model::optics::visual_line_direction(*views[1], r.states[1].ellipse.centre));
  return r;
}

void StereoTrackerBlock::constrain(StereoFrameResult& r, size_t c, const model::optics::CameraView& view_c,
                                   const model::optics::CameraView& view_ref, const Eigen::Vector2d& centre_ref,
                                   double w) const {
  // Eq. (11)-(12) in the constrained camera's ideal pixels, where the epipolar curve is a line.
  const model::optics::CameraIntrinsics& K = view_c.intrinsics;
  const Eigen::Vector2d centre = r.states[c].ellipse.centre;
  const Eigen::Vector2d ideal = K.ideal_pixel(centre);
  const auto line = model::optics::epipolar_line(view_ref, centre_ref, view_c);
  r.shift = epipolar_centre_shift(line, ideal, w, params_.max_line_angle);
  r.applied_shift = K.distortion_free() ? r.shift.shift : Eigen::Vector2d(K.pixel_from_ideal(ideal + r.shift.shift) - centre);
  r.states[c] = shift_ellipse_centre(r.states[c], r.applied_shift);
}

StereoFrameResult StereoTrackerBlock::compute(const model::BlockState& x, const model::InputPorts& u) const {
  constexpr int n = KMeansTrackerState::kPackedSize;
  const bool initialised = x.xd[0] > 0.5;
  std::array<KMeansTrackerState, 2> states;
  if (initialised) {
    states[0] = KMeansTrackerState::unpack(x.xd.segment(1, n));
    states[1] = KMeansTrackerState::unpack(x.xd.segment(1 + n, n));
  }
  const std::array<cv::Mat, 2> frames = {u.frame(0), u.frame(1)};
  const auto bad = [&](size_t i) {
    const model::optics::CameraIntrinsics& K = params_.cameras[i].intrinsics();
    return frames[i].type() != CV_8UC3 || frames[i].cols != K.width() || frames[i].rows != K.height();
  };
  if (bad(0) || bad(1)) {
    StereoFrameResult r;
    r.states = states;
    r.status = {TrackStatus::kBadFrame, TrackStatus::kBadFrame};
    return r;
  }
  std::array<PartnerObservation, 2> partner;
  if (const int d = params_.partner_delay_frames; d > 0 && initialised) {
    // The oldest slot of the line: each camera's observation of D frames ago.
    const int base = kStateSize + 2 * PartnerObservation::kPackedSize * (d - 1);
    for (size_t i = 0; i < 2; ++i) {
      const auto v = x.xd.segment(base + PartnerObservation::kPackedSize * static_cast<int>(i), PartnerObservation::kPackedSize);
      partner[i] = {v[0] > 0.5, Eigen::Vector2d(v[1], v[2]), Eigen::Vector2d(v[3], v[4]), v[5], v[6]};
    }
  }
  return process(initialised, states, frames, {Eigen::Vector2d(u[2]), Eigen::Vector2d(u[3])}, {u[4][0], u[5][0]}, partner);
}

void StereoTrackerBlock::write_state(const StereoFrameResult& r, const model::BlockState& x,
                                     Eigen::Ref<Eigen::VectorXd> xd_next) const {
  constexpr int n = KMeansTrackerState::kPackedSize;
  if (r.status[0] == TrackStatus::kBadFrame && x.xd[0] < 0.5) return;  // nothing to initialise from
  xd_next[0] = 1.0;
  r.states[0].pack(xd_next.segment(1, n));
  r.states[1].pack(xd_next.segment(1 + n, n));
  if (const int d = params_.partner_delay_frames; d > 0) {
    // The link's line: shift by one frame, this frame's observations (a bad frame sends none) first.
    constexpr int slot = 2 * PartnerObservation::kPackedSize;
    for (int j = d - 1; j >= 1; --j) xd_next.segment(kStateSize + slot * j, slot) = x.xd.segment(kStateSize + slot * (j - 1), slot);
    for (size_t i = 0; i < 2; ++i) {
      const PartnerObservation& o = r.observed[i];
      auto v = xd_next.segment(kStateSize + PartnerObservation::kPackedSize * static_cast<int>(i), PartnerObservation::kPackedSize);
      v << (o.valid ? 1.0 : 0.0), o.centre.x(), o.centre.y(), o.angles.x(), o.angles.y(), o.focal_length, o.reliability;
    }
  }
}

void StereoTrackerBlock::write_outputs(const StereoFrameResult& r, model::OutputPorts& y) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  y[0] = r.states[0].ellipse.centre;
  y[1] = r.states[1].ellipse.centre;
  y[2] << r.states[0].reliability, r.states[1].reliability;
  y[3][0] = r.decision.weight;
  y[4][0] = r.decision.constrained == StereoCamera::kLeft ? 0.0 : 1.0;
  y[5] = r.applied_shift;
  y[6] << target_image_size(r.states[0]), target_image_size(r.states[1]);
  if (r.target_B) {
    y[7] = *r.target_B;
    y[8] << (*r.target_B - r.centres_B[0]).norm(), (*r.target_B - r.centres_B[1]).norm();
  } else {
    y[7].setConstant(nan);
    y[8].setConstant(nan);
  }
  y[9] << static_cast<double>(r.status[0]), static_cast<double>(r.status[1]);
}

void StereoTrackerBlock::update(double, const model::BlockState& x, const model::InputPorts& u,
                                Eigen::Ref<Eigen::VectorXd> xd_next) const {
  write_state(compute(x, u), x, xd_next);
}

void StereoTrackerBlock::output(double, const model::BlockState& x, const model::InputPorts& u,
                                model::OutputPorts& y) const {
  write_outputs(compute(x, u), y);
}

// The frame's step once: both trackers, the coupling and the triangulation feed the outputs and
// the next state alike.
void StereoTrackerBlock::output_and_update(double, const model::BlockState& x, const model::InputPorts& u,
                                           model::OutputPorts& y, Eigen::Ref<Eigen::VectorXd> xd_next) const {
  const StereoFrameResult r = compute(x, u);
  write_outputs(r, y);
  write_state(r, x, xd_next);
}

}  // namespace saccade::estimation::kmeans
