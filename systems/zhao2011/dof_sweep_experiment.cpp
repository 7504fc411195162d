// Reporting of the depth-of-field sweep; see dof_sweep_experiment.hpp.
#include "systems/zhao2011/dof_sweep_experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "model/io/gnuplot.hpp"
#include "model/optics/switching_points.hpp"
#include "systems/summary.hpp"
#include "systems/zhao2011/dof_sweep.hpp"

namespace saccade::systems {

namespace {

using namespace zhao2011;

std::string csv_text(const std::vector<std::vector<DofCell>>& cells) {
  std::string s = "depth_m,camera,measured,protrudes,blob_diameter_px,sharp_diameter_px,blob_growth_px,blur_px,centroid_rms_px,"
                  "centroid_bias_px,centroid_scatter_px,image_error_px,error_m,centroid_error_m,model_blur_px,model_error_m\n";
  for (const auto& at : cells) {
    for (const DofCell& c : at) {
      s += fmt::format("{:.4f},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.6e},{:.6e},{:.4f},{:.6e}\n", c.depth,
                       c.camera, c.measured ? 1 : 0, c.protrudes ? 1 : 0, c.blob_diameter_px, c.sharp_diameter_px,
                       c.blob_growth_px, c.blur_px, c.centroid_rms_px, c.centroid_bias_px, c.centroid_scatter_px,
                       c.image_error_px, c.error_m, c.centroid_error_m, c.model_blur_px, c.model_error_m);
    }
  }
  return s;
}

// Eq. (6) on one measured error along the sweep, against the model's eq. (6): the measured
// camera per depth (0: none measured), the agreement, the changes, z_{k,k+1} measured (the
// first change from k to k+1; null if none) and, per interval of eq. (7) with the model's
// switching points, how often the measured camera is the model's.
nlohmann::json selection_json(const std::vector<std::vector<DofCell>>& cells, const std::vector<int>& model_camera,
                              const std::vector<double>& model_points, double DofCell::*error, std::vector<int>& camera) {
  nlohmann::json j;
  camera.clear();
  int agree = 0;
  for (size_t k = 0; k < cells.size(); ++k) {
    camera.push_back(measured_well_focused_camera(cells[k], error).value_or(0));
    if (camera.back() == model_camera[k]) ++agree;
  }
  j["well_focused_camera"] = camera;
  j["agreement_fraction"] = cells.empty() ? 0.0 : static_cast<double>(agree) / static_cast<double>(cells.size());
  const std::vector<DofTransition> transitions = measured_transitions(cells, error);
  nlohmann::json tr = nlohmann::json::array();
  for (const DofTransition& t : transitions) tr.push_back({{"z_m", t.z}, {"from", t.from}, {"to", t.to}, {"interpolated", t.interpolated}});
  j["transitions"] = tr;
  nlohmann::json points = nlohmann::json::array();
  for (int k = 1; k < 4; ++k) {
    nlohmann::json z = nullptr;
    for (const DofTransition& t : transitions) {
      if (t.from == k && t.to == k + 1) {
        z = t.z;
        break;
      }
    }
    points.push_back(z);
  }
  j["switching_points_m"] = points;
  nlohmann::json intervals = nlohmann::json::array();
  for (int k = 1; k <= 4; ++k) {
    const double lo = k == 1 ? 0.0 : model_points[static_cast<size_t>(k - 2)];
    const double hi = k == 4 ? INFINITY : model_points[static_cast<size_t>(k - 1)];
    int n = 0, same = 0;
    std::array<int, 5> counts{};
    for (size_t m = 0; m < cells.size(); ++m) {
      const double z = cells[m].front().depth;
      if (!(z > lo && z <= hi)) continue;
      ++n;
      if (camera[m] == k) ++same;
      ++counts[static_cast<size_t>(camera[m])];
    }
    intervals.push_back({{"model_camera", k},
                         {"from_m", lo},
                         {"to_m", std::isfinite(hi) ? nlohmann::json(hi) : nlohmann::json(nullptr)},
                         {"depths", n},
                         {"agreeing_depths", same},
                         {"measured_camera_counts", {{"none", counts[0]}, {"1", counts[1]}, {"2", counts[2]}, {"3", counts[3]}, {"4", counts[4]}}}});
  }
  j["intervals"] = intervals;
  return j;
}

// Figures over every measured cell (docs/zhao2011.md section 10 quotes them): the centroid's
// scatter and bias, the measured blur against eq. (1)'s where that is at least 1.5 px and
// where it is below 1 px, E_meas / E_i(z), the front end's blob growth, and the cells not
// measured ([z, camera]).
nlohmann::json overall_json(const std::vector<std::vector<DofCell>>& cells) {
  std::vector<double> scatter, bias, blur_diff, small_blur, ratio, growth;
  nlohmann::json unmeasured = nlohmann::json::array();
  for (const auto& at : cells) {
    for (const DofCell& c : at) {
      if (!c.measured) {
        unmeasured.push_back({c.depth, c.camera});
        continue;
      }
      scatter.push_back(c.centroid_scatter_px);
      bias.push_back(c.centroid_bias_px);
      if (c.model_blur_px >= 1.5) blur_diff.push_back(c.blur_px - c.model_blur_px);
      if (c.model_blur_px < 1.0) small_blur.push_back(c.blur_px);
      ratio.push_back(c.error_m / c.model_error_m);
      growth.push_back(c.blob_growth_px);
    }
  }
  const auto range = [](std::vector<double> v) {
    if (v.empty()) return nlohmann::json(nullptr);
    std::sort(v.begin(), v.end());
    return nlohmann::json{{"min", v.front()}, {"median", v[v.size() / 2]}, {"max", v.back()}, {"cells", v.size()}};
  };
  return {{"centroid_scatter_px", range(scatter)},
          {"centroid_bias_px", range(bias)},
          {"blur_minus_model_px_where_model_at_least_1_5px", range(blur_diff)},
          {"blur_px_where_model_below_1px", range(small_blur)},
          {"error_over_model", range(ratio)},
          {"blob_growth_px", range(growth)},
          {"unmeasured_depth_camera", unmeasured}};
}

class DofSweepExperiment final : public Experiment {
 public:
  explicit DofSweepExperiment(const model::config::ConfigNode& root) : config_(parse_dof_sweep_config(root)) {}

  void run(const std::filesystem::path& out) const override {
    const Zhao2011Config& c = config_.system;
    SimulationTimer clock;
    const DofSweepRun run = clock.time(c.duration, [&] { return run_dof_sweep(config_); });
    const auto cells = dof_cells(config_, run);
    const model::optics::MeasurementErrorModel model = c.head->error_model();
    const std::vector<double> model_points = model.switching_points();

    Summary summary;
    summary.title = fmt::format("Zhao et al. 2011: the depth of field measured in rendered images ({})", c.name);
    record_real_time_factor(summary, clock);
    nlohmann::json dof;
    dof["depths_m"] = run.depths;
    dof["frames_per_depth"] = config_.frames_per_depth;
    dof["model_switching_points_m"] = model_points;
    dof["switching_points_in_force_m"] = c.switching_points;
    std::vector<int> model_camera;
    for (double z : run.depths) model_camera.push_back(model.well_focused_camera(z).value_or(0));
    dof["model_well_focused_camera"] = model_camera;
    std::vector<int> measured_camera;
    dof["measured"] = selection_json(cells, model_camera, model_points, &DofCell::error_m, measured_camera);
    std::vector<int> centroid_camera;
    dof["centroid_only"] = selection_json(cells, model_camera, model_points, &DofCell::centroid_error_m, centroid_camera);
    for (int i = 1; i <= 4; ++i) {
      std::optional<size_t> best;
      for (size_t j = 0; j < cells.size(); ++j) {
        const DofCell& cell = cells[j][static_cast<size_t>(i - 1)];
        if (cell.measured && (!best || cell.error_m < cells[*best][static_cast<size_t>(i - 1)].error_m)) best = j;
      }
      nlohmann::json cam = {{"vertex_a_m", model.lens(i).focus_distance()}};
      if (best) {
        const DofCell& b = cells[*best][static_cast<size_t>(i - 1)];
        cam["min_error_m"] = b.error_m;
        cam["min_error_depth_m"] = b.depth;
        cam["model_error_at_that_depth_m"] = b.model_error_m;
      }
      int measured = 0;
      for (const auto& at : cells) measured += at[static_cast<size_t>(i - 1)].measured ? 1 : 0;
      cam["measured_depths"] = measured;
      dof[fmt::format("camera_{}", i)] = cam;
    }
    dof["overall"] = overall_json(cells);
    summary.figures["dof"] = dof;
    summary.figures["render_quality"] = c.render.quality == model::scene::RenderQuality::kFast ? "fast" : "reference";
    summary.notes.push_back(fmt::format(
        "The flower {}; {} frames per depth (noise seeds and sub-pixel offsets). Measured (dof.measured): eps_meas = d_blur + 2 e_c, d_blur "
        "from the flower's intensity variance against the same frame rendered without lens blur, s_c the scatter of the "
        "centroid's error about the true projection over frames at sub-pixel offsets; E_meas = eps_meas delta z / b. "
        "dof.centroid_only: the centroid term alone, E_c = 2 s_c delta z / b. The model: E_i(z) of eq. (3). Well-focused camera = arg min over the cameras that see "
        "the flower without protrusion.",
        c.trajectory_description, config_.frames_per_depth));
    write_file_atomically(out / "dof_measured.csv", csv_text(cells));
    plot(out, cells, measured_camera, centroid_camera, model_camera, summary);
    write_summary(summary, out);
  }

 private:
  void plot(const std::filesystem::path& out, const std::vector<std::vector<DofCell>>& cells, const std::vector<int>& measured,
            const std::vector<int>& centroid_only, const std::vector<int>& model_camera, Summary& summary) const {
    using model::io::Figure;
    using model::io::PlotPanel;
    const model::optics::MeasurementErrorModel model = config_.system.head->error_model();
    Figure f;
    f.title = "Measurement error against depth: eq. (3) (lines) and measured in rendered frames (points)";
    PlotPanel e{"E(z)", "z [mm]", "E [mm]", {}, false, true, ""};
    const char* colours[4] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
    std::vector<double> zs;
    for (double z = 0.1; z <= 1.4001; z += 0.005) zs.push_back(z * 1e3);
    for (int i = 1; i <= 4; ++i) {
      std::vector<double> ez;
      for (double z : zs) ez.push_back(model.error(i, z * 1e-3) * 1e3);
      e.series.push_back({zs, ez, fmt::format("E_{} (eq. 3)", i), fmt::format("lines lc rgb '{}'", colours[i - 1])});
      std::vector<double> x, y;
      for (const auto& at : cells) {
        const DofCell& c = at[static_cast<size_t>(i - 1)];
        if (!c.measured) continue;
        x.push_back(c.depth * 1e3);
        y.push_back(c.error_m * 1e3);
      }
      e.series.push_back({x, y, fmt::format("camera {} measured", i), fmt::format("points pt 7 ps 0.8 lc rgb '{}'", colours[i - 1])});
    }
    f.panels.push_back(e);
    std::vector<double> depth_mm, meas, cen, mod;
    for (size_t j = 0; j < cells.size(); ++j) {
      depth_mm.push_back(cells[j].front().depth * 1e3);
      meas.push_back(measured[j]);
      cen.push_back(centroid_only[j] - 0.15);  // drawn just below, so both stay visible
      mod.push_back(model_camera[j]);
    }
    f.panels.push_back({"well-focused camera", "z [mm]", "camera",
                        {{depth_mm, mod, "eq. (6) on E_i(z)", "steps lw 2"},
                         {depth_mm, meas, "arg min of E_meas", "points pt 7"},
                         {depth_mm, cen, "arg min of the centroid term E_c (drawn 0.15 lower)", "points pt 6"}},
                        false, false, "set yrange [-0.5:4.5]"});
    std::string error;
    if (model::io::save_png(f, (out / "dof_measured.png").string(), &error)) summary.plots.push_back("dof_measured.png");
    else summary.notes.push_back("Plot dof_measured.png not written: " + error);
  }

  DofSweepConfig config_;
};

}  // namespace

std::unique_ptr<Experiment> make_zhao2011_dof_sweep_experiment(const model::config::ConfigNode& root) {
  return std::make_unique<DofSweepExperiment>(root);
}

}  // namespace saccade::systems
