// Reporting of the Zhao et al. experiments; see zhao2011_experiment.hpp.
#include "systems/zhao2011/zhao2011_experiment.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>

#include "model/io/gnuplot.hpp"
#include "model/optics/switching_points.hpp"
#include "systems/summary.hpp"
#include "systems/zhao2011/zhao2011_fringes.hpp"
#include "systems/zhao2011/zhao2011_imperfections.hpp"
#include "systems/zhao2011/zhao2011_metrics.hpp"
#include "systems/zhao2011/zhao2011_strips.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"
#include "view/simulation_view.hpp"

namespace saccade::systems {

namespace {

using namespace zhao2011;

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v);
  for (double& x : out) x *= k;
  return out;
}

void write_log(const std::string& path, const Zhao2011Run& run, const Zhao2011Metrics& m) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "t";
  for (const auto& c : run.columns) f << "," << c;
  f << ",truth.head[0],truth.head[1],truth.head[2],truth.camera,selected_camera\n";
  for (size_t k = 0; k < run.t.size(); ++k) {
    f << fmt::format("{:.6f}", run.t[k]);
    for (const auto& c : run.columns) f << fmt::format(",{:.10g}", run.log.at(c)[k]);
    f << fmt::format(",{:.10g},{:.10g},{:.10g},{},{}\n", m.true_head[k].x(), m.true_head[k].y(), m.true_head[k].z(),
                     m.true_camera[k], m.selected_camera[k]);
  }
  if (!f) throw std::runtime_error("cannot write " + path);
}

nlohmann::json metrics_json(const Zhao2011Metrics& m) {
  return {{"frames", m.frames},
          {"tracked_frames", m.tracked_frames},
          {"well_focused_correct_fraction", m.well_focused_correct_fraction},
          {"position_error_rms_m", m.position_error_rms_m},
          {"position_error_max_m", m.position_error_max_m},
          {"centroid_error_rms_px", m.centroid_error_rms_px},
          {"centroid_error_max_px", m.centroid_error_max_px},
          {"centroid_error_rms_px_steady", m.centroid_error_rms_px_steady},
          {"tracking_losses", m.tracking_losses},
          {"selected_view_lost_frames", m.selected_view_lost_frames},
          {"selected_border_frames", m.selected_border_frames}};
}

// Centroid error of the selected camera per row (NaN where not seen).
std::vector<double> centroid_error_series(const Zhao2011Config& c, const Zhao2011Run& run, const Zhao2011Metrics& m) {
  std::vector<double> e(run.t.size(), std::nan(""));
  for (size_t k = 0; k < run.t.size(); ++k) {
    const int s = m.selected_camera[k];
    if (s < 1 || run.column(fmt::format("vision.mass[{}]", s - 1))[k] < 1.0) continue;
    const Eigen::Vector2d cxy(run.column(fmt::format("vision.centroids[{}]", 2 * (s - 1)))[k],
                              run.column(fmt::format("vision.centroids[{}]", 2 * (s - 1) + 1))[k]);
    e[k] = (cxy - image_centre(c, s)).norm();
  }
  return e;
}

class Zhao2011Experiment final : public Experiment {
 public:
  explicit Zhao2011Experiment(const model::config::ConfigNode& root) : config_(parse_zhao2011_config(root)) {}
  [[nodiscard]] bool has_live_view() const override { return true; }

  void run(const std::filesystem::path& out) const override {
    const Zhao2011Config& c = config_;
    const bool main_prediction = c.filter.mode == estimation::TargetFilterMode::kKalman;
    SimulationTimer clock;
    std::optional<view::SimulationView> live;  // --view: both passes publish, one after the other
    if (const auto v = live_view()) live.emplace(*v, fmt::format("Zhao et al. 2011: four-camera head, {} (saccade simulate)", c.name));
    view::SimulationView* const view = live ? &*live : nullptr;
    const Zhao2011Run run = clock.time(
        c.duration, [&] { return run_zhao2011(c, main_prediction, true, fmt::format("simulate {}", c.name), view); });
    const Zhao2011Metrics m = compute_metrics(c, run);
    std::optional<Zhao2011Run> other;
    std::optional<Zhao2011Metrics> other_m;
    if (c.compare_predictor) {
      other = clock.time(c.duration, [&] {
        return run_zhao2011(c, !main_prediction, false,
                            fmt::format("simulate {} ({} predictor)", c.name, main_prediction ? "without" : "with"), view);
      });
      other_m = compute_metrics(c, *other);
    }
    write_log((out / "log.csv").string(), run, m);

    Summary summary;
    summary.title = fmt::format("Zhao et al. 2011 four-camera head: {} ({})", c.name, c.trajectory_description);
    summary.figures = metrics_json(m);
    summary.figures["predictor_enabled"] = main_prediction;
    nlohmann::json with = main_prediction ? metrics_json(m) : (other_m ? metrics_json(*other_m) : nlohmann::json());
    nlohmann::json without = !main_prediction ? metrics_json(m) : (other_m ? metrics_json(*other_m) : nlohmann::json());
    if (!with.is_null()) summary.figures["with_predictor"] = {{"centroid_error_rms_px", with["centroid_error_rms_px"]},
                                                             {"centroid_error_rms_px_steady", with["centroid_error_rms_px_steady"]},
                                                             {"centroid_error_max_px", with["centroid_error_max_px"]},
                                                             {"well_focused_correct_fraction", with["well_focused_correct_fraction"]},
                                                             {"tracking_losses", with["tracking_losses"]}};
    if (!without.is_null()) summary.figures["without_predictor"] = {{"centroid_error_rms_px", without["centroid_error_rms_px"]},
                                                             {"centroid_error_rms_px_steady", without["centroid_error_rms_px_steady"]},
                                                                   {"centroid_error_max_px", without["centroid_error_max_px"]},
                                                                   {"well_focused_correct_fraction", without["well_focused_correct_fraction"]},
                                                                   {"tracking_losses", without["tracking_losses"]}};
    summary.figures["switching_points_m"] = c.switching_points;
    summary.figures["switching_points_source"] = std::string(model::optics::to_string(c.head->switching_points.source));
    summary.figures["weight_breakpoints_m"] = c.breakpoints;
    summary.figures["frame_rate_hz"] = 1.0 / c.frame_period;
    summary.figures["exposure_s"] = c.exposure;
    summary.figures["rendered_frames"] = 4 * static_cast<long long>(run.t.size());
    summary.figures["render_quality"] = c.render.quality == model::scene::RenderQuality::kFast ? "fast" : "reference";
    if (const auto cal = calibration_figures(c); !cal.is_null()) summary.figures["calibration"] = cal;
    // eq. (8)'s pixels on the background alone (the demosaic fringes; with the scene's light and
    // the optics of world.imperfections), cameras 1-4, at the start pose.
    if (c.background) summary.figures["background_fringe_pixels"] = background_fringe_pixels(c);
    write_chessboard_calibration(c, out);
    record_real_time_factor(summary, clock);
    summary.figures["background_cache_hits"] = run.background_hits;
    summary.notes.push_back(fmt::format(
        "Trajectory: {}. {} frames per camera at {:g} fps, exposure {:g} ms, one frame of processing latency. "
        "Metrics after t = {:g} s (acquisition: {}). Selected camera = eq. (7) on the triangulated depth; "
        "truth = the target at mid-exposure in the head frame at the frame's platform angles.",
        c.trajectory_description, run.t.size(), 1.0 / c.frame_period, c.exposure * 1e3, c.acquisition,
        c.point_at_target ? "platform starts aimed at the target" : "platform starts at home"));
    if (other_m) {
      summary.notes.push_back(fmt::format("Centroid error of the selected camera: {:.2f} px RMS with the target predictor, "
                                          "{:.2f} px without.",
                                          with["centroid_error_rms_px"].get<double>(), without["centroid_error_rms_px"].get<double>()));
    }
    plot(out, c, run, m, other, other_m, summary);
    if (!run.strips.empty()) {
      const cv::Mat strips = compose_strips(run.strips, annotate_strips(c, run, m));
      if (cv::imwrite((out / "strips.png").string(), strips)) summary.plots.push_back("strips.png");
      else summary.notes.push_back("strips.png could not be written");
    }
    write_summary(summary, out);
  }

 private:
  void plot(const std::filesystem::path& out, const Zhao2011Config& c, const Zhao2011Run& run, const Zhao2011Metrics& m,
            const std::optional<Zhao2011Run>& other, const std::optional<Zhao2011Metrics>& other_m, Summary& summary) const {
    using model::io::Figure;
    using model::io::PlotPanel;
    using model::io::PlotSeries;
    const auto& t = run.t;
    const double mm = 1e3, deg = 180.0 / std::numbers::pi;
    auto save = [&](const Figure& fig, const std::string& name) {
      std::string error;
      if (model::io::save_png(fig, (out / name).string(), &error)) summary.plots.push_back(name);
      else summary.notes.push_back("Plot " + name + " not written: " + error);
    };
    std::vector<double> tx(t.size()), ty(t.size()), tz(t.size()), true_cam(t.size()), sel_cam(t.size());
    for (size_t k = 0; k < t.size(); ++k) {
      tx[k] = m.true_head[k].x() * mm;
      ty[k] = m.true_head[k].y() * mm;
      tz[k] = m.true_head[k].z() * mm;
      true_cam[k] = m.true_camera[k];
      sel_cam[k] = m.selected_camera[k];
    }
    {
      Figure f;
      f.title = "(a) 3-D position in the head frame and the well-focused camera";
      f.panels.push_back({"x, y (head frame)", "t [s]", "[mm]",
                          {{t, scaled(run.column("stereo.position_head[0]"), mm), "x (stereo)", "lines"},
                           {t, scaled(run.column("stereo.position_head[1]"), mm), "y (stereo)", "lines"},
                           {t, tx, "x (truth)", "lines dt 2"},
                           {t, ty, "y (truth)", "lines dt 2"}},
                          false, false, ""});
      f.panels.push_back({"z (depth)", "t [s]", "[mm]",
                          {{t, scaled(run.column("stereo.position_head[2]"), mm), "z (stereo)", "lines"},
                           {t, tz, "z (truth)", "lines dt 2"}},
                          false, false, ""});
      f.panels.push_back({"well-focused camera", "t [s]", "camera",
                          {{t, sel_cam, "selected (eq. 7 on stereo depth)", "steps lw 2"},
                           {t, true_cam, "eq. 7 on true depth", "steps dt 2"}},
                          false, false, "set yrange [0.5:4.5]"});
      save(f, "position.png");
    }
    {
      Figure f;
      f.title = "(c) image centroids (thick: selected camera)";
      for (int axis = 0; axis < 2; ++axis) {
        PlotPanel p{axis == 0 ? "X" : "Y", "t [s]", "[px]", {}, false, false, "set yrange [0:511]"};
        for (int i = 0; i < 4; ++i) {
          p.series.push_back({t, run.column(fmt::format("vision.centroids[{}]", 2 * i + axis)), fmt::format("camera {}", i + 1), "lines"});
        }
        std::vector<double> sel(t.size(), std::nan(""));
        for (size_t k = 0; k < t.size(); ++k) {
          const int s = m.selected_camera[k];
          if (s >= 1) sel[k] = run.column(fmt::format("vision.centroids[{}]", 2 * (s - 1) + axis))[k];
        }
        p.series.push_back({t, sel, "selected", "lines lw 4 lc rgb 'black'"});
        f.panels.push_back(p);
      }
      save(f, "centroids.png");
    }
    {
      Figure f;
      f.title = "(d) pan and tilt angles of the platform";
      f.panels.push_back({"pan", "t [s]", "[deg]",
                          {{t, scaled(run.column("platform.angles[0]"), deg), "pan", "lines"},
                           {t, scaled(run.column("controller.reference[0]"), deg), "reference", "steps dt 2"}},
                          false, false, ""});
      f.panels.push_back({"tilt", "t [s]", "[deg]",
                          {{t, scaled(run.column("platform.angles[1]"), deg), "tilt", "lines"},
                           {t, scaled(run.column("controller.reference[1]"), deg), "reference", "steps dt 2"}},
                          false, false, ""});
      save(f, "angles.png");
    }
    if (other && other_m) {
      Figure f;
      f.title = "centroid error of the selected camera from the image centre";
      const bool main_pred = run.use_prediction;
      f.panels.push_back({"", "t [s]", "[px]",
                          {{t, centroid_error_series(c, run, m), main_pred ? "with predictor" : "without predictor", "lines"},
                           {other->t, centroid_error_series(c, *other, *other_m), main_pred ? "without predictor" : "with predictor", "lines"}},
                          false, false, ""});
      save(f, "predictor.png");
    }
  }

  Zhao2011Config config_;
};

}  // namespace

std::unique_ptr<Experiment> make_zhao2011_experiment(const model::config::ConfigNode& root) {
  return std::make_unique<Zhao2011Experiment>(root);
}

}  // namespace saccade::systems
