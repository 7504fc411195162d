// Runs and reports Oike et al.'s experiments (Sec. 6); see oike_experiments.hpp.
#include "systems/oike2007/oike_experiments.hpp"

#include "systems/oike2007/oike_live_view.hpp"
#include "systems/oike2007/oike_pendulum_study.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "estimation/blur_measure.hpp"
#include "model/optics/epipolar_geometry.hpp"
#include "model/io/gnuplot.hpp"
#include "model/simulator.hpp"
#include "systems/progress.hpp"
#include "systems/summary.hpp"
#include "verification/monte_carlo.hpp"

namespace saccade::systems::oike2007 {

namespace {
using estimation::kmeans::CouplingMethod;
using model::config::ConfigNode;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Stats {
  double avg = 0.0, dev = 0.0;
};
/// Average and (population) standard deviation of |v|.
Stats abs_stats(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.avg += std::abs(x);
  s.avg /= static_cast<double>(v.size());
  for (double x : v) s.dev += (std::abs(x) - s.avg) * (std::abs(x) - s.avg);
  s.dev = std::sqrt(s.dev / static_cast<double>(v.size()));
  return s;
}

/// Inter-frame position error (Table 2, 3): |s_t - s_(t-1)| [deg] of camera `cam`, axis `axis`.
std::vector<double> inter_frame_error(const OikeRun& run, int cam, int axis) {
  std::vector<double> e;
  for (size_t k = 1; k < run.s.size(); ++k) {
    e.push_back(kDeg * (run.s[k][static_cast<size_t>(cam)][axis] - run.s[k - 1][static_cast<size_t>(cam)][axis]));
  }
  return e;
}

std::vector<int> read_frames(const ConfigNode& n, const char* key, int frames) {
  const auto v = n.get_list<int>(key);
  for (int k : v) {
    if (k < 0 || k >= frames) n.fail(key, fmt::format("frame {} is outside 0..{}", k, frames - 1));
  }
  return v;
}

/// Camera i at frame k of a run as the system sees it: the camera model at the run's focal
/// length and the unit's pose at the angles the controller read (the geometry the tracker uses;
/// the renderer's too unless world.imperfections make them differ). Empty for an invalid
/// focal length.
std::optional<model::optics::CameraView> view_of(const OikeSystemConfig& c, const OikeRun& run, size_t k, int i) {
  const auto& q = (run.readout_angles.empty() ? run.angles : run.readout_angles)[k][static_cast<size_t>(i)];
  return fv_ptz_geometry(c, i).view(run.focal_length[k][static_cast<size_t>(i)], q[0], q[1]);
}

/// One strip per camera: the kept frames side by side (half size), the tracker centre (green
/// cross) and, in the right camera, the left camera's visual line through its target centre
/// (red, as in Fig. 9).
void write_strips(const OikeSystemConfig& c, const OikeRun& run, const std::vector<int>& keep,
                  const std::filesystem::path& path, bool draw_line) {
  std::vector<cv::Mat> rows;
  for (int cam = 0; cam < 2; ++cam) {
    std::vector<cv::Mat> tiles;
    for (int k : keep) {
      cv::Mat img = run.frames[static_cast<size_t>(k)][static_cast<size_t>(cam)].clone();
      if (img.empty()) continue;
      const auto& ctr = run.centre[static_cast<size_t>(k)][static_cast<size_t>(cam)];
      cv::drawMarker(img, cv::Point(static_cast<int>(std::lround(ctr.x())), static_cast<int>(std::lround(ctr.y()))),
                     cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 20, 2);
      const auto left = view_of(c, run, static_cast<size_t>(k), 0);
      const auto right = view_of(c, run, static_cast<size_t>(k), 1);
      if (draw_line && cam == 1 && left && right) {
        // The line is in the right camera's ideal pixels (the same as its pixels without distortion).
        const auto line = model::optics::epipolar_line(*left, run.centre[static_cast<size_t>(k)][0], *right);
        const Eigen::Vector3d l = line.coeffs;
        if (line.status != model::optics::EpipolarStatus::kDegenerate && std::abs(l[1]) > 1e-9) {
          const double x1 = img.cols - 1.0;
          cv::line(img, cv::Point(0, static_cast<int>(std::lround(-l[2] / l[1]))),
                   cv::Point(static_cast<int>(x1), static_cast<int>(std::lround(-(l[0] * x1 + l[2]) / l[1]))),
                   cv::Scalar(0, 0, 255), 2);
        }
      }
      cv::putText(img, fmt::format("{} #{}", cam == 0 ? "L" : "R", k), cv::Point(8, 28), cv::FONT_HERSHEY_SIMPLEX, 0.9,
                  cv::Scalar(255, 255, 255), 2);
      cv::Mat half;
      cv::resize(img, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      tiles.push_back(half);
    }
    if (tiles.empty()) continue;
    cv::Mat row;
    cv::hconcat(tiles, row);
    rows.push_back(row);
  }
  if (rows.empty()) return;
  cv::Mat all;
  cv::vconcat(rows, all);
  if (!cv::imwrite(path.string(), all)) throw std::runtime_error("cannot write " + path.string());
}

// kmeans_colours.csv: per frame and camera, the K-means colour model against the head's true
// colours (kmeans_colour_diagnosis.hpp), with the camera's exposure gain.
std::string kmeans_colours_csv(const OikeRun& r) {
  std::string csv = "frame,side,gain_g,error_px,target_pixels,head_area_px,face_Y,face_U,face_V,hair_Y,hair_U,hair_V,"
                    "face_to_target,face_to_contour,face_to_interior,hair_to_target,hair_to_contour,hair_to_interior,contour_samples,"
                    "saturated_samples,interior_centres";
  for (int j = 0; j < 3; ++j) csv += fmt::format(",t{0}_Y,t{0}_U,t{0}_V,t{0}_du,t{0}_dv", j);
  csv += "\n";
  const char* side[2] = {"left", "right"};
  for (size_t k = 0; k < r.kmeans_colours.size(); ++k) {
    for (size_t i = 0; i < 2; ++i) {
      const KMeansColourRecord& c = r.kmeans_colours[k][i];
      csv += fmt::format("{},{},{:.4f},{:.2f},{},{:.0f},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},"
                         "{:.1f},{},{},{}",
                         k, side[i], r.gains.empty() ? 1.0 : r.gains[k][i][1], (r.centre[k][i] - r.truth_px[k][i]).norm(),
                         c.target_pixels, c.head_area_px, c.face_yuv[0], c.face_yuv[1], c.face_yuv[2], c.hair_yuv[0],
                         c.hair_yuv[1], c.hair_yuv[2], c.face_to_target, c.face_to_contour, c.face_to_interior,
                         c.hair_to_target, c.hair_to_contour, c.hair_to_interior, c.contour_samples, c.saturated_samples,
                         c.interior_centres);
      for (size_t j = 0; j < 3; ++j) {
        if (static_cast<int>(j) < c.n_target) {
          csv += fmt::format(",{:.1f},{:.1f},{:.1f},{:.2f},{:.2f}", c.target_yuv[j][0], c.target_yuv[j][1], c.target_yuv[j][2],
                             c.target_position[j][0], c.target_position[j][1]);
        } else {
          csv += ",,,,,";
        }
      }
      csv += "\n";
    }
  }
  return csv;
}

std::vector<double> frame_axis(size_t n, size_t from = 0) {
  std::vector<double> x;
  for (size_t k = from; k < n; ++k) x.push_back(static_cast<double>(k));
  return x;
}
}  // namespace

OikeRun run_oike_system(const OikeSystemConfig& c, const OikeScene& scene, CouplingMethod method,
                        const std::vector<int>& keep_frames, view::SimulationView* live) {
  const auto built = build_oike_diagram(c, scene, method);
  const auto& d = *built.diagram;
  model::Simulator sim(built.diagram, c.simulator);
  const double T = 1.0 / c.frame_rate;
  if (live) live->attach(sim, model::Period{T, 0.0}, std::make_unique<OikeLiveView>(d, oike_tracker_params(c, method)));
  const char* side[2] = {"left", "right"};
  struct Loc {
    model::PortLocator centre, angles, readout, s, focal, focus, frame;
  };
  std::array<Loc, 2> loc;
  std::vector<model::PortLocator> all;
  for (int i = 0; i < 2; ++i) {
    const std::string s = side[i];
    loc[static_cast<size_t>(i)] = {d.output_locator("tracker.centre_" + s), d.output_locator(oike_camera_angle_port(c, i)),
                                   d.output_locator(oike_angle_readout_port(c, i)), d.output_locator("angle_" + s + ".s"), d.output_locator("zoom_" + s + ".focal_length"),
                                   d.output_locator("focus_" + s + ".focus_distance"), d.output_locator("cam_" + s + ".frame")};
    const auto& l = loc[static_cast<size_t>(i)];
    all.insert(all.end(), {l.centre, l.angles, l.readout, l.s, l.focal, l.focus, l.frame});
  }
  const auto rel = d.output_locator("tracker.reliability"), w = d.output_locator("tracker.weight"),
             con = d.output_locator("tracker.constrained"), size = d.output_locator("tracker.size");
  all.insert(all.end(), {rel, w, con, size});
  const auto status = d.output_locator("tracker.status"), lost = d.output_locator("lost_target_left.state");
  std::array<model::PortLocator, 2> command{d.output_locator("lost_target_left.command"), d.output_locator("lost_target_right.command")};
  std::array<model::PortLocator, 2> rates{d.output_locator("ptu_left.rates"), d.output_locator("ptu_right.rates")};
  all.insert(all.end(), {status, lost, command[0], command[1], rates[0], rates[1]});
  // The optional observers: the fixed-threshold trackers and the cameras' gains.
  std::vector<std::array<model::PortLocator, 2>> fixed, gains;
  if (c.fixed_threshold) {
    fixed.push_back({d.output_locator("fixed_left.centre"), d.output_locator("fixed_right.centre")});
    fixed.push_back({d.output_locator("fixed_left.status"), d.output_locator("fixed_right.status")});
    for (const auto& pair : fixed) all.insert(all.end(), pair.begin(), pair.end());
  }
  if (c.imperfections.lighting.camera_response()) {
    gains.push_back({d.output_locator("camera_response_left.gains"), d.output_locator("camera_response_right.gains")});
    all.insert(all.end(), gains[0].begin(), gains[0].end());
  }

  const int tracker_block = c.fixed_threshold ? d.block_index("tracker") : -1;
  OikeRun run;
  // Ground truth through the true cameras (the world's: the model unless calibration error).
  const std::array<estimation::kmeans::StereoCameraGeometry, 2> geometry = {fv_ptz_world_geometry(c, 0),
                                                                            fv_ptz_world_geometry(c, 1)};
  // What the system reads differs from the camera's true angles with a readout, or behind a play.
  const bool readout = c.imperfections.pan_tilt_readout.enabled() || c.imperfections.drive.backlash > 0.0;
  std::vector<char> keep(static_cast<size_t>(c.frames), 0);
  for (int k : keep_frames) keep[static_cast<size_t>(k)] = 1;
  sim.add_monitor(model::Period{T, 0.0}, all, [&](double t, const model::DiagramContext& ctx) {
    const size_t k = run.centre.size();
    if (k >= static_cast<size_t>(c.frames)) return;
    const Eigen::Vector3d p_W = scene.trajectory->at(t).p_W;
    std::array<Eigen::Vector2d, 2> centre, angles, read, s, truth;
    std::array<double, 2> focal{}, focus{}, dist{};
    std::array<cv::Mat, 2> frames;
    for (size_t i = 0; i < 2; ++i) {
      centre[i] = ctx.output(loc[i].centre).vector;
      angles[i] = ctx.output(loc[i].angles).vector;
      read[i] = ctx.output(loc[i].readout).vector;
      s[i] = ctx.output(loc[i].s).vector;
      focal[i] = ctx.output(loc[i].focal).vector[0];
      focus[i] = ctx.output(loc[i].focus).vector[0];
      // Ground truth through the camera the renderer draws with (model and pose at this frame).
      const auto view = geometry[i].view(focal[i], angles[i][0], angles[i][1]);
      const auto px = view ? view->intrinsics.project(view->X_WC.inverse() * p_W) : std::nullopt;
      truth[i] = px ? *px : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
      dist[i] = view && c.imperfections.calibration.enabled() ? (p_W - view->centre_W()).norm()
                                                              : (p_W - c.centre(static_cast<int>(i))).norm();
      if (keep[k]) frames[i] = ctx.output(loc[i].frame).frame.clone();
    }
    run.centre.push_back(centre);
    run.angles.push_back(angles);
    if (readout) run.readout_angles.push_back(read);
    run.s.push_back(s);
    run.truth_px.push_back(truth);
    run.focal_length.push_back(focal);
    run.focus_distance.push_back(focus);
    run.true_distance.push_back(dist);
    run.frames.push_back(frames);
    const auto& r = ctx.output(rel).vector;
    const auto& sz = ctx.output(size).vector;
    run.reliability.push_back({r[0], r[1]});
    run.size_px.push_back({sz[0], sz[1]});
    run.weight.push_back(ctx.output(w).vector[0]);
    run.constrained.push_back(ctx.output(con).vector[0]);
    const auto& st = ctx.output(status).vector;
    run.status.push_back({st[0], st[1]});
    run.lost.push_back(ctx.output(lost).vector[0]);
    run.rate_command.push_back({ctx.output(command[0]).vector, ctx.output(command[1]).vector});
    run.rates.push_back({ctx.output(rates[0]).vector, ctx.output(rates[1]).vector});
    if (!fixed.empty()) {
      run.fixed_centre.push_back({ctx.output(fixed[0][0]).vector, ctx.output(fixed[0][1]).vector});
      run.fixed_status.push_back({ctx.output(fixed[1][0]).vector[0], ctx.output(fixed[1][1]).vector[0]});
    }
    if (!gains.empty()) run.gains.push_back({ctx.output(gains[0][0]).vector, ctx.output(gains[0][1]).vector});
    if (tracker_block >= 0) {
      // The tracker's state after this frame (the monitor runs after the instant's updates).
      constexpr int n = estimation::kmeans::KMeansTrackerState::kPackedSize;
      const Eigen::VectorXd& xd = ctx.state(tracker_block).xd;
      const Eigen::Vector3d axes = scene.target.semi_axes();
      std::array<KMeansColourRecord, 2> rec;
      for (size_t i = 0; i < 2; ++i) {
        const auto state = estimation::kmeans::KMeansTrackerState::unpack(xd.segment(1 + n * static_cast<int>(i), n));
        const double px_per_m = focal[i] / (dist[i] * c.camera.pixel_pitch);
        rec[i] = diagnose_kmeans_colours(ctx.output(loc[i].frame).frame, state, truth[i], axes.x() * px_per_m,
                                         axes.y() * px_per_m, c.tracker.colour_weights);
      }
      run.kmeans_colours.push_back(rec);
    }
  });
  Progress progress(fmt::format("method {}", static_cast<int>(method)), c.frames);
  for (int k = 1; k <= c.frames; ++k) {
    sim.advance_to((k - 0.5) * T);
    progress.update(k);
  }
  return run;
}

std::vector<double> optical_axis_plane_error(const OikeSystemConfig& c, const OikeRun& run, Table1Measure measure) {
  std::vector<double> e;
  const bool truth = measure == Table1Measure::kTruth;
  const std::array<std::shared_ptr<const model::optics::CameraHead>, 2> units =
      truth ? std::array{fv_ptz_world_head(c, 0), fv_ptz_world_head(c, 1)} : std::array{fv_ptz_head(c, 0), fv_ptz_head(c, 1)};
  const Eigen::Vector3d baseline = units[1]->X_WC(1, 0.0, 0.0).translation() - units[0]->X_WC(1, 0.0, 0.0).translation();
  const auto& angles = truth || run.readout_angles.empty() ? run.angles : run.readout_angles;
  for (const auto& q : angles) {
    // The optical axes z_C in W, R_WC e_z, of the cameras at the run's angles.
    e.push_back(model::optics::epipolar_plane_normal_angle(baseline, units[0]->X_WC(1, q[0][0], q[0][1]).linear().col(2),
                                                           units[1]->X_WC(1, q[1][0], q[1][1]).linear().col(2)));
  }
  return e;
}

bool in_image(const OikeSystemConfig& c, const Eigen::Vector2d& p) {
  const double W = c.camera.width, H = c.camera.height;
  return p.x() >= -0.5 && p.x() < W - 0.5 && p.y() >= -0.5 && p.y() < H - 0.5;
}

bool in_central_third(const OikeSystemConfig& c, const Eigen::Vector2d& p) {
  const double W = c.camera.width, H = c.camera.height;
  return p.x() >= W / 3 - 0.5 && p.x() < 2 * W / 3 - 0.5 && p.y() >= H / 3 - 0.5 && p.y() < 2 * H / 3 - 0.5;
}

double central_third_fraction(const OikeSystemConfig& c, const OikeRun& run) {
  if (run.truth_px.empty()) return 0.0;
  int inside = 0;
  for (const auto& t : run.truth_px) {
    bool ok = true;
    for (const auto& p : t) ok = ok && in_central_third(c, p);
    inside += ok;
  }
  return static_cast<double>(inside) / static_cast<double>(run.truth_px.size());
}

nlohmann::json tracker_comparison(const OikeSystemConfig& c, const OikeRun& r, const std::vector<std::array<double, 2>>& radius) {
  const size_t n = r.truth_px.size();
  if (r.fixed_centre.size() != n || r.fixed_status.size() != n || r.centre.size() != n || radius.size() != n || n == 0) {
    throw std::invalid_argument("tracker_comparison: the run has no fixed-threshold record of every frame");
  }
  auto figures = [&](const std::vector<std::array<Eigen::Vector2d, 2>>& centre) {
    double sum = 0.0, worst = 0.0;
    int on = 0, central = 0, count = 0;
    for (size_t k = 0; k < n; ++k) {
      bool both = true;
      for (size_t i = 0; i < 2; ++i) {
        const double e = (centre[k][i] - r.truth_px[k][i]).norm();
        const bool hit = e <= radius[k][i];  // NaN truth (target outside the view): a miss
        sum += std::isfinite(e) ? e : 0.0;
        worst = std::isfinite(e) ? std::max(worst, e) : worst;
        count += std::isfinite(e);
        on += hit;
        both = both && hit && in_central_third(c, centre[k][i]);
      }
      central += both;
    }
    return nlohmann::json{{"error_px", {{"mean", count > 0 ? sum / count : 0.0}, {"max", worst}}},
                          {"on_target_fraction", static_cast<double>(on) / (2.0 * static_cast<double>(n))},
                          {"central_third_fraction", static_cast<double>(central) / static_cast<double>(n)}};
  };
  nlohmann::json out{{"kmeans", figures(r.centre)}, {"fixed_threshold", figures(r.fixed_centre)}};
  int lost = 0;
  for (const auto& s : r.fixed_status) lost += (s[0] != 0.0) + (s[1] != 0.0);
  out["fixed_threshold"]["lost_fraction"] = static_cast<double>(lost) / (2.0 * static_cast<double>(n));
  out["truth_central_third_fraction"] = central_third_fraction(c, r);
  return out;
}

namespace {
/// Table 1's errors per frame [deg]: between the optical axes' planes, and between the
/// planes of the visual lines through the tracked centres.
struct PlaneErrors {
  std::vector<double> axes_deg, centres_deg, truth_deg;
};
PlaneErrors plane_errors_deg(const OikeSystemConfig& c, const OikeRun& r) {
  PlaneErrors e;
  for (double x : optical_axis_plane_error(c, r)) e.axes_deg.push_back(kDeg * x);
  for (double x : optical_axis_plane_error(c, r, Table1Measure::kTruth)) e.truth_deg.push_back(kDeg * x);
  for (size_t k = 0; k < e.axes_deg.size(); ++k) {
    const auto left = view_of(c, r, k, 0);
    const auto right = view_of(c, r, k, 1);
    const double angle = left && right ? model::optics::epipolar_plane_normal_angle(*left, r.centre[k][0], *right, r.centre[k][1])
                                       : std::numeric_limits<double>::quiet_NaN();
    e.centres_deg.push_back(kDeg * angle);
  }
  return e;
}
}  // namespace

nlohmann::json pendulum_figures(const OikeSystemConfig& c, const OikeRun& r) {
  const PlaneErrors err = plane_errors_deg(c, r);
  const auto t1 = abs_stats(err.axes_deg);
  const auto t1c = abs_stats(err.centres_deg);
  const auto t1t = abs_stats(err.truth_deg);
  std::vector<double> h, v;
  for (int cam = 0; cam < 2; ++cam) {
    const auto eh = inter_frame_error(r, cam, 0), ev = inter_frame_error(r, cam, 1);
    h.insert(h.end(), eh.begin(), eh.end());
    v.insert(v.end(), ev.begin(), ev.end());
  }
  const auto sh = abs_stats(h), sv = abs_stats(v);
  return {{"table1", {{"avg_deg", t1.avg}, {"dev_deg", t1.dev}}},
          {"table1_target_lines", {{"avg_deg", t1c.avg}, {"dev_deg", t1c.dev}}},
          {"table1_truth", {{"avg_deg", t1t.avg}, {"dev_deg", t1t.dev}}},
          {"table2", {{"horizontal", {{"avg_deg", sh.avg}, {"dev_deg", sh.dev}}}, {"vertical", {{"avg_deg", sv.avg}, {"dev_deg", sv.dev}}}}},
          {"central_third_fraction", central_third_fraction(c, r)}};
}

namespace {

/// One study point: the system, the scene, the runs and their variation.
struct PendulumPoint {
  OikeSystemConfig config;
  OikeScene scene;
};

/// The system and the scene of a pendulum config's root.
PendulumPoint read_point(const ConfigNode& root) {
  OikeSystemConfig config = OikeSystemConfig::from_yaml(root);
  OikeScene scene = OikeScene::from_yaml(root.child("scene"), config.frames / config.frame_rate);
  return PendulumPoint{std::move(config), std::move(scene)};
}

/// The figures of one run of one method (pendulum_figures + mean_weight).
nlohmann::json run_figures(const OikeSystemConfig& c, const OikeRun& r) {
  nlohmann::json f = pendulum_figures(c, r);
  f["mean_weight"] = std::accumulate(r.weight.begin(), r.weight.end(), 0.0) / static_cast<double>(r.weight.size());
  return f;
}

class PendulumExperiment final : public Experiment {
 public:
  [[nodiscard]] bool has_live_view() const override { return true; }

 public:
  explicit PendulumExperiment(const ConfigNode& root)
      : base_(read_point(root)), strip_(read_frames(root, "strip_frames", base_.config.frames)) {
    for (int m : root.get_list<int>("methods")) {
      if (m < 1 || m > 3) root.fail("methods", "must list methods 1, 2 or 3");
      methods_.push_back(static_cast<CouplingMethod>(m));
    }
    if (methods_.empty()) root.fail("methods", "must list at least one of the methods 1, 2, 3 (an empty list compares nothing)");
    runs_ = root.get_or_in("runs", 1, 1, 1000);
    if (const auto v = root.optional_child("release_variation")) {
      variation_ = ReleaseVariation::from_yaml(*v);
      if (!base_.scene.pendulum) root.fail("release_variation", "needs scene.trajectory.kind pendulum");
    }
    if (const auto sw = root.optional_child("sweep")) {
      sweep_ = SweepSpec::from_yaml(*sw, root);
      // Every point is read (and refused) before anything runs.
      for (double value : sweep_->values) {
        const auto doc = sweep_point_document(root.file(), *sweep_, value);
        points_.push_back(read_point(doc.root()));
      }
    }
  }

  void run(const std::filesystem::path& out) const override {
    if (sweep_) {
      SimulationTimer clock;
      std::vector<nlohmann::json> units;
      for (int u = 0; u < unit_count(); ++u) units.push_back(run_unit(u, clock));
      write_sweep(units, clock, out);
    } else {
      run_single(out);
    }
  }

  // Sharding (`saccade simulate --shard k/N`, `--merge`): the units are the independent runs,
  // u = (point p, method index i, run r) = (p M + i) R + r for P sweep points (1 without a
  // sweep), M methods and R runs; shard k of N runs units [floor(k U / N), floor((k + 1) U / N)).
  [[nodiscard]] bool supports_shards() const override { return true; }

  void run_shard(const std::filesystem::path& out, int index, int count) const override {
    const auto [begin, end] = verification::shard_range(unit_count(), verification::Shard{index, count});
    SimulationTimer clock;
    nlohmann::json doc = {{"experiment", "oike2007_pendulum"}, {"units", unit_count()}, {"shard", {index, count}}};
    doc["figures"] = nlohmann::json::object();
    for (int u = begin; u < end; ++u) doc["figures"][std::to_string(u)] = run_unit(u, clock);
    doc["wall_time_s"] = clock.wall_time_s();
    doc["simulated_time_s"] = clock.simulated_time_s();
    write_file_atomically(out / "shard.json", doc.dump(1));
    fmt::print("shard {}/{}: units {}..{} of {} (merge with `saccade simulate CONFIG --merge DIR...`)\n", index, count, begin,
               end - 1, unit_count());
  }

  void merge_shards(const std::vector<nlohmann::json>& shards, const std::filesystem::path& out) const override {
    std::vector<nlohmann::json> units(static_cast<size_t>(unit_count()));
    std::vector<char> seen(units.size(), 0);
    SimulationTimer clock;
    for (const auto& doc : shards) {
      if (doc.value("experiment", "") != "oike2007_pendulum" || doc.value("units", -1) != unit_count()) {
        throw std::runtime_error(fmt::format("merge: a shard is not of this config's study ({} units)", unit_count()));
      }
      for (const auto& [key, value] : doc.at("figures").items()) {
        const int u = std::stoi(key);
        if (u < 0 || u >= unit_count() || seen[static_cast<size_t>(u)]) {
          throw std::runtime_error(fmt::format("merge: unit {} is out of range or in two shards", u));
        }
        seen[static_cast<size_t>(u)] = 1;
        units[static_cast<size_t>(u)] = value;
      }
      clock.add(doc.value("wall_time_s", 0.0), doc.value("simulated_time_s", 0.0));
    }
    for (size_t u = 0; u < seen.size(); ++u) {
      if (!seen[u]) throw std::runtime_error(fmt::format("merge: unit {} of {} is in no shard", u, unit_count()));
    }
    if (sweep_) {
      write_sweep(units, clock, out);
    } else {
      Summary summary;
      summary.title = "Oike et al. 2007, Sec. 6.1: comparative pendulum experiment (merged shards: figures only)";
      add_single_figures(summary, units);
      record_real_time_factor(summary, clock);
      summary.notes.push_back(kSingleNote);
      write_summary(summary, out);
    }
  }

 private:
  [[nodiscard]] int point_count() const { return sweep_ ? static_cast<int>(points_.size()) : 1; }
  [[nodiscard]] int unit_count() const { return point_count() * static_cast<int>(methods_.size()) * runs_; }
  [[nodiscard]] int unit(int point, size_t method, int run) const {
    return (point * static_cast<int>(methods_.size()) + static_cast<int>(method)) * runs_ + run;
  }
  /// The figures of unit u (run_figures).
  [[nodiscard]] nlohmann::json run_unit(int u, SimulationTimer& clock) const {
    const int r = u % runs_;
    const size_t i = static_cast<size_t>((u / runs_) % static_cast<int>(methods_.size()));
    const int point = u / runs_ / static_cast<int>(methods_.size());
    const PendulumPoint& base = sweep_ ? points_[static_cast<size_t>(point)] : base_;
    const PendulumPoint p = run_point(base, r);
    const int m = static_cast<int>(methods_[i]);
    if (sweep_) fmt::print("sweep {} = {}: method {}, run {} of {}\n", sweep_->name, sweep_->values[static_cast<size_t>(point)], m, r + 1, runs_);
    const auto run = clock.time(p.config.frames / p.config.frame_rate, [&] { return run_oike_system(p.config, p.scene, methods_[i], {}); });
    return run_figures(p.config, run);
  }

  /// The summary's figures of the study without a sweep from its units' figures.
  void add_single_figures(Summary& summary, const std::vector<nlohmann::json>& units) const {
    for (size_t i = 0; i < methods_.size(); ++i) {
      const std::string key = fmt::format("method{}", static_cast<int>(methods_[i]));
      std::vector<nlohmann::json> per_run;
      for (int r = 0; r < runs_; ++r) per_run.push_back(units[static_cast<size_t>(unit(0, i, r))]);
      const nlohmann::json figures = aggregate_runs(per_run);
      for (const char* name : {"table1", "table1_target_lines", "table1_truth", "table2", "central_third_fraction", "mean_weight"}) {
        summary.figures[name][key] = figures[name];
      }
      if (runs_ > 1) {
        for (const auto& f : per_run) summary.figures["table1_runs"][key].push_back(f["table1"]["avg_deg"]);
      }
    }
    if (runs_ > 1) summary.figures["runs"] = runs_;
  }

  static constexpr const char* kSingleNote =
      "table1: |angle| between the normals of the planes through the baseline and each camera's optical axis "
      "(average and standard deviation over the frames, degrees), measured as the paper did, by the system itself: its "
      "camera model at the angles it read; table1_truth: the same through the true cameras at the true angles (equal "
      "without world.imperfections); table1_target_lines: the system's measure with the visual lines through the "
      "tracked target centres. table2: |s_t - s_(t-1)| per axis, both cameras pooled. With runs: N every figure is "
      "the mean over the runs and avg_deg_ci95 its 95 % Student-t interval (log.csv and Fig. 10: every run / run 0). "
      "Paper: Table 1 0.84/0.28, 1.06/0.71, 0.33/0.20; Table 2 1:h 3.8/2.7, 3:h 3.7/2.5, 1:v 3.5/2.2, 3:v 3.8/2.9. "
      "See docs/oike2007.md and docs/imperfections.md.";

  /// Run r's system and scene: the release drawn for r and sensor noise streams 2 r, 2 r + 1.
  [[nodiscard]] PendulumPoint run_point(const PendulumPoint& p, int r) const {
    PendulumPoint q = p;
    q.config.noise_run = r;
    if (variation_.enabled) {
      const Release rel = draw_release(variation_, r);
      q.scene = p.scene.released(rel.theta0_offset, rel.lead);
    }
    return q;
  }

  void run_single(const std::filesystem::path& out) const {
    Summary summary;
    summary.title = "Oike et al. 2007, Sec. 6.1: comparative pendulum experiment";
    model::io::Figure fig10;
    fig10.title = "Fig. 10: angle between the epipolar-plane normals of the two optical axes";
    model::io::PlotPanel panel{"", "frame", "error [deg]", {}, false, false, ""};
    std::string csv = "method,frame,error_deg,error_centre_deg,s_left_pan,s_left_tilt,s_right_pan,s_right_tilt,R_left,R_right,w,constrained,"
                      "error_truth_deg,run\n";
    SimulationTimer clock;
    const double simulated = base_.config.frames / base_.config.frame_rate;
    std::optional<view::SimulationView> live;
    if (const auto v = live_view()) live.emplace(*v, "Oike et al. 2007, Sec. 6.1: pendulum, methods in turn (saccade simulate)");
    std::vector<nlohmann::json> units(static_cast<size_t>(unit_count()));
    for (size_t i = 0; i < methods_.size(); ++i) {
      const CouplingMethod method = methods_[i];
      const int m = static_cast<int>(method);
      for (int run = 0; run < runs_; ++run) {
        const PendulumPoint p = run_point(base_, run);
        const std::vector<int> keep = run == 0 ? strip_ : std::vector<int>{};
        const auto r = clock.time(simulated, [&] { return run_oike_system(p.config, p.scene, method, keep, live ? &*live : nullptr); });
        const PlaneErrors err = plane_errors_deg(p.config, r);
        for (size_t k = 0; k < err.axes_deg.size(); ++k) {
          csv += fmt::format("{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.4f},{:.4f},{:.4f},{},{:.6f},{}\n", m, k,
                             err.axes_deg[k], err.centres_deg[k], kDeg * r.s[k][0][0], kDeg * r.s[k][0][1],
                             kDeg * r.s[k][1][0], kDeg * r.s[k][1][1], r.reliability[k][0], r.reliability[k][1],
                             r.weight[k], r.constrained[k], err.truth_deg[k], run);
        }
        units[static_cast<size_t>(unit(0, i, run))] = run_figures(p.config, r);
        if (run == 0) {
          panel.series.push_back({frame_axis(err.axes_deg.size()), err.axes_deg, fmt::format("Method {}", m), "lines"});
          write_strips(p.config, r, strip_, out / fmt::format("strips_method{}.png", m), true);
          summary.plots.push_back(fmt::format("strips_method{}.png", m));
        }
      }
    }
    add_single_figures(summary, units);
    record_real_time_factor(summary, clock);
    write_file_atomically(out / "log.csv", csv);
    fig10.panels.push_back(panel);
    add_plot(summary, fig10, out, "fig10_error.png");
    summary.notes.push_back(kSingleNote);
    write_summary(summary, out);
  }

  /// The sweep's outputs from its units' figures.
  void write_sweep(const std::vector<nlohmann::json>& units, const SimulationTimer& clock, const std::filesystem::path& out) const {
    Summary summary;
    summary.title = fmt::format("Oike et al. 2007, Sec. 6.1: Table 1 against {} ({})", sweep_->name, sweep_->key);
    std::string csv = "value,method,avg_deg,dev_deg,avg_deg_ci95_lo,avg_deg_ci95_hi,truth_avg_deg,truth_dev_deg,"
                      "truth_avg_deg_ci95_lo,truth_avg_deg_ci95_hi,runs\n";
    // method -> Table 1 average per value (the system's measure, the truth's)
    std::map<int, std::vector<double>> avg, truth;
    for (size_t v = 0; v < points_.size(); ++v) {
      for (size_t i = 0; i < methods_.size(); ++i) {
        const int m = static_cast<int>(methods_[i]);
        std::vector<nlohmann::json> per_run;
        for (int r = 0; r < runs_; ++r) per_run.push_back(units[static_cast<size_t>(unit(static_cast<int>(v), i, r))]);
        const nlohmann::json f = aggregate_runs(per_run);
        const auto ci = [](const nlohmann::json& t, int k) {
          return t.contains("avg_deg_ci95") ? fmt::format("{:.6g}", t["avg_deg_ci95"][k].get<double>()) : std::string();
        };
        const auto& t1 = f["table1"];
        const auto& tt = f["table1_truth"];
        csv += fmt::format("{},{},{:.6g},{:.6g},{},{},{:.6g},{:.6g},{},{},{}\n", sweep_->values[v], m, t1["avg_deg"].get<double>(),
                           t1["dev_deg"].get<double>(), ci(t1, 0), ci(t1, 1), tt["avg_deg"].get<double>(),
                           tt["dev_deg"].get<double>(), ci(tt, 0), ci(tt, 1), runs_);
        avg[m].push_back(t1["avg_deg"].get<double>());
        truth[m].push_back(tt["avg_deg"].get<double>());
        const std::string key = fmt::format("method{}", m);
        summary.figures["sweep"]["table1"][key].push_back(t1);
        summary.figures["sweep"]["table1_truth"][key].push_back(tt);
        summary.figures["sweep"]["table2"][key].push_back(f["table2"]);
      }
    }
    summary.figures["sweep"]["name"] = sweep_->name;
    summary.figures["sweep"]["key"] = sweep_->key;
    summary.figures["sweep"]["values"] = sweep_->values;
    summary.figures["runs"] = runs_;
    if (avg.count(1) && avg.count(2) && avg.count(3)) {
      const auto from = [&](std::map<int, std::vector<double>>& a) {
        const double x = method2_worst_from(sweep_->values, a[1], a[2], a[3]);
        return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x);
      };
      summary.figures["sweep"]["method2_worst_from"] = from(avg);
      summary.figures["sweep"]["method2_worst_from_truth"] = from(truth);
    }
    record_real_time_factor(summary, clock);
    write_file_atomically(out / fmt::format("sweep_{}.csv", sweep_->name), csv);
    model::io::Figure fig;
    fig.title = fmt::format("Table 1 average against {}", sweep_->key);
    model::io::PlotPanel sys{"measured by the system (the paper's measure)", sweep_->key, "Table 1 avg [deg]", {}, false, false, ""};
    model::io::PlotPanel tru{"through the true cameras", sweep_->key, "Table 1 avg [deg]", {}, false, false, ""};
    for (const auto method : methods_) {
      const int m = static_cast<int>(method);
      sys.series.push_back({sweep_->values, avg[m], fmt::format("Method {}", m), "linespoints"});
      tru.series.push_back({sweep_->values, truth[m], fmt::format("Method {}", m), "linespoints"});
    }
    fig.panels = {sys, tru};
    add_plot(summary, fig, out, fmt::format("sweep_{}.png", sweep_->name));
    summary.notes.push_back(
        "sweep.table1 / sweep.table1_truth: Table 1 per method at each value (the system's measure / the truth's), the "
        "mean over the runs with avg_deg_ci95; method2_worst_from: the first value from which Method 2's average exceeds "
        "both others' at every later value (null: never). See docs/imperfections.md.");
    write_summary(summary, out);
  }

  PendulumPoint base_;
  std::vector<int> strip_;
  std::vector<CouplingMethod> methods_;
  int runs_ = 1;
  ReleaseVariation variation_;
  std::optional<SweepSpec> sweep_;
  std::vector<PendulumPoint> points_;
};

class HeadExperiment final : public Experiment {
 public:
  [[nodiscard]] bool has_live_view() const override { return true; }

 public:
  explicit HeadExperiment(const ConfigNode& root)
      : config_(OikeSystemConfig::from_yaml(root)),
        scene_(OikeScene::from_yaml(root.child("scene"), config_.frames / config_.frame_rate)),
        strip_(read_frames(root, "strip_frames", config_.frames)),
        method_(static_cast<CouplingMethod>(root.get_or("method", 3))) {}

  void run(const std::filesystem::path& out) const override {
    SimulationTimer clock;
    std::optional<view::SimulationView> live;
    if (const auto v = live_view()) live.emplace(*v, "Oike et al. 2007, Sec. 6.2: a walking head (saccade simulate)");
    const auto r = clock.time(config_.frames / config_.frame_rate,
                              [&] { return run_oike_system(config_, scene_, method_, strip_, live ? &*live : nullptr); });
    Summary summary;
    summary.title = "Oike et al. 2007, Sec. 6.2: tracking a walking head";
    record_real_time_factor(summary, clock);
    std::vector<double> all;
    const char* names[2] = {"left", "right"};
    std::string csv = "frame,s_left_pan,s_right_pan,true_distance_left,R_left,R_right,size_px_left,size_px_right,"
                      "truth_u_left,truth_u_right,centre_u_left,centre_u_right,truth_v_left,truth_v_right,"
                      "centre_v_left,centre_v_right,centre_error_px_left,centre_error_px_right,true_size_px_left,"
                      "true_size_px_right\n";
    // The head's true image size in the tracker's measure (target_image_size): a uniform ellipse
    // with semi-axes a, b has 4 det(Sigma)^(1/4) = 2 sqrt(a b); pinhole image of the x and y semi-axes.
    const Eigen::Vector3d axes = scene_.target.semi_axes();
    const auto true_size = [&](size_t k, size_t i) {
      return 2.0 * std::sqrt(axes.x() * axes.y()) * r.focal_length[k][i] / (r.true_distance[k][i] * config_.camera.pixel_pitch);
    };
    for (size_t k = 0; k < r.s.size(); ++k) {
      csv += fmt::format("{},{:.6f},{:.6f},{:.4f},{:.4f},{:.4f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},"
                         "{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f}\n",
                         k, kDeg * r.s[k][0][0], kDeg * r.s[k][1][0], r.true_distance[k][0], r.reliability[k][0],
                         r.reliability[k][1], r.size_px[k][0], r.size_px[k][1], r.truth_px[k][0].x(),
                         r.truth_px[k][1].x(), r.centre[k][0].x(), r.centre[k][1].x(), r.truth_px[k][0].y(),
                         r.truth_px[k][1].y(), r.centre[k][0].y(), r.centre[k][1].y(),
                         (r.centre[k][0] - r.truth_px[k][0]).norm(), (r.centre[k][1] - r.truth_px[k][1]).norm(),
                         true_size(k, 0), true_size(k, 1));
    }
    for (int cam = 0; cam < 2; ++cam) {
      const auto e = inter_frame_error(r, cam, 0);
      const auto st = abs_stats(e);
      summary.figures["table3"][names[cam]] = {{"avg_deg", st.avg}, {"dev_deg", st.dev}};
      all.insert(all.end(), e.begin(), e.end());
    }
    const auto st = abs_stats(all);
    summary.figures["table3"]["summary"] = {{"avg_deg", st.avg}, {"dev_deg", st.dev}};
    summary.figures["central_third_fraction"] = central_third_fraction(config_, r);
    size_t closest = 0;
    for (size_t k = 0; k < r.true_distance.size(); ++k) {
      const double mid = r.true_distance[k][0] + r.true_distance[k][1];
      if (mid < r.true_distance[closest][0] + r.true_distance[closest][1]) closest = k;
    }
    summary.figures["closest_frame"] = closest;
    if (config_.fixed_threshold) {
      // Oike et al. Sec. 3: the K-means tracker against a fixed colour threshold on the same frames.
      std::vector<std::array<double, 2>> radius;
      for (size_t k = 0; k < r.s.size(); ++k) radius.push_back({0.5 * true_size(k, 0), 0.5 * true_size(k, 1)});
      summary.figures["tracker_comparison"] = tracker_comparison(config_, r, radius);
      std::string ill = "frame,error_px_kmeans_left,error_px_kmeans_right,error_px_fixed_left,error_px_fixed_right,"
                        "fixed_status_left,fixed_status_right,true_radius_px_left,true_radius_px_right,gain_g_left,"
                        "gain_g_right,gain_b_over_r_left,gain_b_over_r_right\n";
      for (size_t k = 0; k < r.s.size(); ++k) {
        const bool g = !r.gains.empty();
        ill += fmt::format("{},{:.2f},{:.2f},{:.2f},{:.2f},{},{},{:.2f},{:.2f},{:.4f},{:.4f},{:.4f},{:.4f}\n", k,
                           (r.centre[k][0] - r.truth_px[k][0]).norm(), (r.centre[k][1] - r.truth_px[k][1]).norm(),
                           (r.fixed_centre[k][0] - r.truth_px[k][0]).norm(), (r.fixed_centre[k][1] - r.truth_px[k][1]).norm(),
                           r.fixed_status[k][0], r.fixed_status[k][1], radius[k][0], radius[k][1], g ? r.gains[k][0][1] : 1.0,
                           g ? r.gains[k][1][1] : 1.0, g ? r.gains[k][0][2] / r.gains[k][0][0] : 1.0,
                           g ? r.gains[k][1][2] / r.gains[k][1][0] : 1.0);
      }
      write_file_atomically(out / "illumination.csv", ill);
      write_file_atomically(out / "kmeans_colours.csv", kmeans_colours_csv(r));
      summary.notes.push_back("tracker_comparison: the K-means tracker drives the loop; the fixed colour-threshold "
                              "tracker watches the same frames (illumination.csv per frame).");
    }
    summary.notes.push_back("table3: |s_t - s_(t-1)| of the pan axis per camera (degrees). Paper: right 2.4/2.6, "
                            "left 2.1/2.2, summary 2.2/2.4.");
    write_file_atomically(out / "log.csv", csv);
    write_strips(config_, r, strip_, out / "strips.png", false);
    summary.plots.push_back("strips.png");
    write_summary(summary, out);
  }

 private:
  OikeSystemConfig config_;
  OikeScene scene_;
  std::vector<int> strip_;
  CouplingMethod method_;
};

class ZoomFocusExperiment final : public Experiment {
 public:
  [[nodiscard]] bool has_live_view() const override { return true; }

 public:
  explicit ZoomFocusExperiment(const ConfigNode& root)
      : config_(OikeSystemConfig::from_yaml(root)),
        scene_(OikeScene::from_yaml(root.child("scene"), config_.frames / config_.frame_rate)),
        strip_(read_frames(root, "strip_frames", config_.frames)) {}

  void run(const std::filesystem::path& out) const override {
    SimulationTimer clock;
    std::optional<view::SimulationView> live;
    if (const auto v = live_view()) live.emplace(*v, "Oike et al. 2007, Sec. 6.3: zoom and focus (saccade simulate)");
    // Every frame is kept: Fig. 12's size and blur are measured in each.
    std::vector<int> all_frames(static_cast<size_t>(config_.frames));
    std::iota(all_frames.begin(), all_frames.end(), 0);
    const auto r = clock.time(config_.frames / config_.frame_rate, [&] {
      return run_oike_system(config_, scene_, CouplingMethod::kRelativeReliability, all_frames, live ? &*live : nullptr);
    });
    Summary summary;
    summary.title = "Oike et al. 2007, Sec. 6.3: zoom and focus control (left: without, right: with)";
    record_real_time_factor(summary, clock);
    std::string csv = "frame,true_distance_left,true_distance_right,true_size_px_left,true_size_px_right,"
                      "tracker_size_px_left,tracker_size_px_right,blur_px_left,blur_px_right,focal_length_left,"
                      "focal_length_right,focus_distance_left,focus_distance_right,edge_size_px_left,edge_size_px_right,"
                      "edge_blur_px_left,edge_blur_px_right\n";
    std::array<std::vector<double>, 2> size, blur, tracker_size, edge_size, edge_blur;
    const double ball_d = 2.0 * scene_.target.semi_axes().x();
    // The sharp twin of every frame: the system's own camera blocks with the lens blur off,
    // fed the recorded angles, rates, focal length and focus of that frame.
    model::scene::RenderSettings sharp_settings = config_.render;
    sharp_settings.defocus = false;
    const auto sharp_renderer = std::make_shared<const model::scene::SceneRenderer>(scene_.scene, sharp_settings);
    std::array<std::unique_ptr<model::scene::CameraRenderBlock>, 2> twin;
    for (int i = 0; i < 2; ++i) {
      twin[static_cast<size_t>(i)] = std::make_unique<model::scene::CameraRenderBlock>(sharp_renderer, fv_ptz_head(config_, i),
                                                                                       fv_ptz_render_settings(config_, i));
    }
    const auto sharp_frame = [&](size_t k, size_t i) {
      std::array<model::PortValue, 4> in;
      in[0].vector = r.angles[k][i];
      in[1].vector = r.rates[k][i];
      in[2].vector = Eigen::VectorXd::Constant(1, r.focal_length[k][i]);
      in[3].vector = Eigen::VectorXd::Constant(1, r.focus_distance[k][i]);
      const std::array<const model::PortValue*, 4> ptr = {&in[0], &in[1], &in[2], &in[3]};
      std::array<model::PortValue, 1> out;
      model::OutputPorts y(out);
      twin[i]->output(static_cast<double>(k) / config_.frame_rate, model::BlockState{}, model::InputPorts(ptr), y);
      return out[0].frame;
    };
    for (size_t k = 0; k < r.s.size(); ++k) {
      std::array<double, 2> sz{}, bl{};
      std::array<Fig12ImageMeasures, 2> im{};
      for (size_t i = 0; i < 2; ++i) {
        const Fig12Measures m = fig12_measures(config_, ball_d, r.focal_length[k][i], r.focus_distance[k][i], r.true_distance[k][i]);
        sz[i] = m.size_px;
        bl[i] = m.blur_px;
        im[i] = fig12_image_measures(config_, r.frames[k][i], sharp_frame(k, i), r.truth_px[k][i], m.size_px);
        size[i].push_back(sz[i]);
        blur[i].push_back(bl[i]);
        tracker_size[i].push_back(r.size_px[k][i]);
        edge_size[i].push_back(im[i].size_px);
        edge_blur[i].push_back(im[i].blur_px);
      }
      csv += fmt::format("{},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.6f},{:.6f},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f}\n", k,
                         r.true_distance[k][0], r.true_distance[k][1], sz[0], sz[1], r.size_px[k][0], r.size_px[k][1],
                         bl[0], bl[1], r.focal_length[k][0], r.focal_length[k][1], r.focus_distance[k][0],
                         r.focus_distance[k][1], im[0].size_px, im[1].size_px, im[0].blur_px, im[1].blur_px);
    }
    const char* names[2] = {"left", "right"};
    // first, last, min, max over the frames where the value exists.
    const auto stats = [](const std::vector<double>& v) {
      double lo = INFINITY, hi = -INFINITY;
      for (double x : v) {
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
      }
      const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
      return nlohmann::json{{"first", num(v.front())}, {"last", num(v.back())}, {"min", num(lo)}, {"max", num(hi)}};
    };
    // rms, median and largest |measured - analytic| and the mean of measured - analytic over the
    // frames where both exist, and how many.
    const auto difference = [](const std::vector<double>& measured, const std::vector<double>& analytic) {
      std::vector<double> d;
      for (size_t k = 0; k < measured.size(); ++k) {
        if (std::isfinite(measured[k]) && std::isfinite(analytic[k])) d.push_back(measured[k] - analytic[k]);
      }
      double sq = 0.0, sum = 0.0, worst = 0.0;
      std::vector<double> a;
      for (double x : d) sq += x * x, sum += x, worst = std::max(worst, std::abs(x)), a.push_back(std::abs(x));
      std::sort(a.begin(), a.end());
      const double n = static_cast<double>(d.size());
      return nlohmann::json{{"rms_px", d.empty() ? 0.0 : std::sqrt(sq / n)},
                            {"mean_px", d.empty() ? 0.0 : sum / n},
                            {"median_abs_px", a.empty() ? 0.0 : a[a.size() / 2]},
                            {"max_abs_px", worst},
                            {"frames", static_cast<int>(d.size())}};
    };
    for (size_t i = 0; i < 2; ++i) {
      double lo = size[i][0], hi = size[i][0];
      for (double s : size[i]) lo = std::min(lo, s), hi = std::max(hi, s);
      summary.figures["size_px"][names[i]] = {{"first", size[i].front()}, {"last", size[i].back()}, {"min", lo}, {"max", hi}};
      summary.figures["blur_px"][names[i]] = {{"first", blur[i].front()}, {"last", blur[i].back()}};
      summary.figures["tracker_size_px"][names[i]] = stats(tracker_size[i]);
      summary.figures["edge_size_px"][names[i]] = stats(edge_size[i]);
      summary.figures["edge_blur_px"][names[i]] = stats(edge_blur[i]);
      summary.figures["measured_vs_analytic"][names[i]] = {{"tracker_size", difference(tracker_size[i], size[i])},
                                                           {"edge_size", difference(edge_size[i], size[i])},
                                                           {"edge_blur", difference(edge_blur[i], blur[i])}};
    }
    summary.notes.push_back(
        "size_px, blur_px: analytic (f D / (z delta), the thin lens's c(z) / delta). tracker_size_px: the K-means "
        "tracker's ellipse (4 det(Sigma)^(1/4)). edge_size_px, edge_blur_px: the ball's rim diameter and blur-disc "
        "diameter measured by edge spread in each rendered frame, the blur against the frame's twin rendered without "
        "lens blur (docs/oike2007.md).");
    summary.figures["central_third_fraction"] = central_third_fraction(config_, r);
    write_file_atomically(out / "log.csv", csv);
    model::io::Figure fig;
    fig.title = "Target size and blur per frame";
    const auto x = frame_axis(r.s.size());
    fig.panels.push_back({"image size of the ball (lines: analytic; points: measured in the frames)", "frame", "diameter [px]",
                          {{x, size[0], "left (no control)", "lines lc rgb '#1f77b4'"},
                           {x, size[1], "right (zoom-focus control)", "lines lc rgb '#d62728'"},
                           {x, tracker_size[0], "left, tracker ellipse", "points pt 6 lc rgb '#1f77b4'"},
                           {x, tracker_size[1], "right, tracker ellipse", "points pt 6 lc rgb '#d62728'"},
                           {x, edge_size[0], "left, edge spread", "points pt 7 ps 0.6 lc rgb '#1f77b4'"},
                           {x, edge_size[1], "right, edge spread", "points pt 7 ps 0.6 lc rgb '#d62728'"}},
                          false, false, ""});
    fig.panels.push_back({"blur circle at the ball (lines: thin lens; points: edge spread in the frames)", "frame", "diameter [px]",
                          {{x, blur[0], "left (no control)", "lines lc rgb '#1f77b4'"},
                           {x, blur[1], "right (zoom-focus control)", "lines lc rgb '#d62728'"},
                           {x, edge_blur[0], "left, edge spread", "points pt 7 ps 0.6 lc rgb '#1f77b4'"},
                           {x, edge_blur[1], "right, edge spread", "points pt 7 ps 0.6 lc rgb '#d62728'"}},
                          false, false, ""});
    add_plot(summary, fig, out, "size_blur.png");
    write_strips(config_, r, strip_, out / "strips.png", false);
    summary.plots.push_back("strips.png");
    write_summary(summary, out);
  }

 private:
  OikeSystemConfig config_;
  OikeScene scene_;
  std::vector<int> strip_;
};

}  // namespace

std::unique_ptr<Experiment> make_oike2007_pendulum_experiment(const ConfigNode& root) {
  return std::make_unique<PendulumExperiment>(root);
}
std::unique_ptr<Experiment> make_oike2007_head_experiment(const ConfigNode& root) {
  return std::make_unique<HeadExperiment>(root);
}
Fig12Measures fig12_measures(const OikeSystemConfig& config, double ball_diameter, double focal_length, double focus_distance,
                             double distance) {
  const double f = focal_length, z = distance;
  const double a = std::max(focus_distance, 1.01 * f);
  return {f * ball_diameter / (z * config.camera.pixel_pitch),
          model::optics::ThinLens(f, config.camera.f_number, a).circle_of_confusion(z) / config.camera.pixel_pitch};
}

Fig12ImageMeasures fig12_image_measures(const OikeSystemConfig& config, const cv::Mat& frame, const cv::Mat& sharp,
                                        const Eigen::Vector2d& centre, double size_px) {
  Fig12ImageMeasures m;
  if (frame.empty() || frame.type() != CV_8UC3 || sharp.size() != frame.size() || sharp.type() != CV_8UC3 || !centre.allFinite() ||
      !(size_px > 0.0)) {
    return m;
  }
  // Linear radiance: the edge is a mixture of ball and background in radiance, not in the
  // gamma-encoded DN.
  const auto grey = [&](const cv::Mat& bgr) {
    cv::Mat linear, g;
    bgr.convertTo(linear, CV_32FC3, 1.0 / 255.0);
    cv::pow(linear, config.camera.sensor.gamma, linear);
    cv::cvtColor(linear, g, cv::COLOR_BGR2GRAY);
    return g;
  };
  estimation::EdgeSpreadParams p;
  const double radius = 0.5 * size_px;
  p.half_width_px = std::min(8.0, 0.6 * radius);  // w < R: the inside levels stay on the ball
  p.min_contrast = 0.02;                          // of full scale
  p.sharp_variance_px2 = 0.0;                     // the twin's spread is subtracted instead
  try {
    const estimation::EdgeSpread e = estimation::measure_edge_spread(grey(frame), centre, radius, p);
    const estimation::EdgeSpread e0 = estimation::measure_edge_spread(grey(sharp), centre, radius, p);
    m.size_px = 2.0 * e.rim_radius_px;
    m.blur_px = estimation::blur_diameter_from_variances(e.lsf_variance_px2, e0.lsf_variance_px2, estimation::kRendererKernelVariancePx2);
  } catch (const std::invalid_argument&) {
    // No rim to measure in this frame (the ball off the image or without contrast): NaN.
  }
  return m;
}

std::unique_ptr<Experiment> make_oike2007_zoom_focus_experiment(const ConfigNode& root) {
  return std::make_unique<ZoomFocusExperiment>(root);
}

}  // namespace saccade::systems::oike2007

namespace saccade::systems::oike2007 {
namespace {

/// The paper's pre-experiment: sweep the focus mechanism at each listed distance and write the
/// best focus position per distance as the `focus_table:` block a config stores.
class FocusCalibrationExperiment final : public Experiment {
 public:
  explicit FocusCalibrationExperiment(const ConfigNode& root)
      : focus_(model::plants::FocusMechanismParams::from_yaml(root.child("focus"))),
        focal_length_(root.get<double>("focal_length")),
        f_number_(root.get<double>("f_number")),
        distances_(root.get_list<double>("distances")),
        samples_(root.get_or("sweep_samples", 101)) {}

  void run(const std::filesystem::path& out) const override {
    // A sweep of the focus model, no simulated time: the real-time factor is reported as 0.
    SimulationTimer clock;
    const auto table = clock.time(0.0, [&] {
      return controllers::calibrate_focus_table(focus_, focal_length_, f_number_, distances_, samples_);
    });
    std::string d, p;
    for (size_t i = 0; i < table.distances().size(); ++i) {
      d += fmt::format("{}{:.4g}", i ? ", " : "", table.distances()[i]);
      p += fmt::format("{}{:.6f}", i ? ", " : "", table.positions()[i]);
    }
    write_file_atomically(out / "focus_table.yaml",
                          fmt::format("# calibrate_focus_table: f = {} m, F = {}, {} sweep samples\nfocus_table:\n"
                                      "  distances: [{}]\n  positions: [{}]\n",
                                      focal_length_, f_number_, samples_, d, p));
    Summary summary;
    summary.title = "Focus calibration (Oike et al. Sec. 5 pre-experiment)";
    record_real_time_factor(summary, clock);
    summary.figures["distances_m"] = table.distances();
    summary.figures["positions"] = table.positions();
    summary.notes.push_back("Copy focus_table.yaml's block into a config's zoom_focus: section.");
    write_summary(summary, out);
  }

 private:
  model::plants::FocusMechanismParams focus_;
  double focal_length_, f_number_;
  std::vector<double> distances_;
  int samples_;
};

}  // namespace

std::unique_ptr<Experiment> make_oike2007_focus_calibration_experiment(const ConfigNode& root) {
  return std::make_unique<FocusCalibrationExperiment>(root);
}

}  // namespace saccade::systems::oike2007
