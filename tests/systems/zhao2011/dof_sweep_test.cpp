// The depth-of-field sweep (issue 13 item 4): the measured error of one camera at one depth
// and the transitions between sweep depths against hand calculations, and a short sweep of
// the shipped config (two depths, four frames each) against the thin lens's blur disc, the
// pinhole projection computed by hand and eq. (6).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/config/yaml_config.hpp"
#include "systems/experiment.hpp"
#include "systems/zhao2011/dof_sweep.hpp"
#include "systems/zhao2011/dof_sweep_metrics.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::systems::zhao2011 {
namespace {

TEST(DofSweepMetrics, CellOfTwoFramesByHand) {
  // Camera with f = 6 mm, F = 6, a = 400 mm at z = 500 mm, delta = 10 um. Two frames: blob
  // areas 100 px with the lens blur, 144 px without; centroid errors (+0.3, +0.4) and
  // (-0.3, -0.4) px about the truth; intensity variances 6 and 2 px^2 (sharp).
  //   d_blob = 2 sqrt(100 / pi) = 11.2838, d_sharp = 2 sqrt(144 / pi) = 13.5406, growth 2.2568
  //   d_blur = 4 sqrt(6 - 2 - 1/12) = 7.9162
  //   bias 0, scatter = rms = 0.5, eps = 7.9162 + 1.0 = 8.9162 px
  //   Z = 0.5 (1/0.006 - 1/0.4) = 82.0833, E = 8.9162e-5 m * 82.0833 = 7.3187 mm
  //   eq. (1) blur term f^2 / F |1/a - 1/z| / delta = 6e-6 * 0.5 / 1e-5 = 0.3 px
  const model::optics::ThinLens lens(0.006, 6.0, 0.4);
  std::vector<DofFrame> frames(2);
  const Eigen::Vector2d truth(100.0, 200.0);
  for (int k = 0; k < 2; ++k) {
    frames[k].mass = 100.0;
    frames[k].sharp_mass = 144.0;
    frames[k].truth = truth;
    frames[k].centroid = truth + (k == 0 ? 1.0 : -1.0) * Eigen::Vector2d(0.3, 0.4);
    frames[k].variance = 6.0;
    frames[k].sharp_variance = 2.0;
  }
  const DofCell c = measure_dof_cell(2, 0.5, frames, lens, 10e-6, 1.0, 1.23e-3);
  EXPECT_TRUE(c.measured);
  EXPECT_FALSE(c.protrudes);
  EXPECT_NEAR(c.blob_diameter_px, 11.28379, 1e-5);
  EXPECT_NEAR(c.sharp_diameter_px, 13.54055, 1e-5);
  EXPECT_NEAR(c.blob_growth_px, 2.25676, 1e-5);
  EXPECT_NEAR(c.blur_px, 7.91623, 1e-5);
  EXPECT_NEAR(c.centroid_bias_px, 0.0, 1e-12);
  EXPECT_NEAR(c.centroid_scatter_px, 0.5, 1e-12);
  EXPECT_NEAR(c.centroid_rms_px, 0.5, 1e-12);
  EXPECT_NEAR(c.image_error_px, 8.91623, 1e-5);
  EXPECT_NEAR(c.error_m, 8.91623e-5 * 82.08333, 1e-8);
  EXPECT_NEAR(c.centroid_error_m, 1e-5 * 82.08333, 1e-10);
  EXPECT_NEAR(c.model_blur_px, 0.3, 1e-9);
  EXPECT_DOUBLE_EQ(c.model_error_m, 1.23e-3);

  frames[1].border = 1.0;  // the blob touches the image border in one frame: eq. (5) fails
  EXPECT_FALSE(measure_dof_cell(2, 0.5, frames, lens, 10e-6, 1.0, 0.0).measured);
  frames[1].border = 0.0;
  frames[1].mass = 0.0;  // not seen in one frame
  frames[1].centroid = Eigen::Vector2d::Constant(std::nan(""));
  EXPECT_FALSE(measure_dof_cell(2, 0.5, frames, lens, 10e-6, 1.0, 0.0).measured);
}

DofCell cell(int camera, double z, double error, bool measured = true) {
  DofCell c;
  c.camera = camera;
  c.depth = z;
  c.error_m = error;
  c.measured = measured;
  return c;
}

TEST(DofSweepMetrics, TransitionsInterpolateTheCrossing) {
  // z = 0.2: E_1 = 1, E_2 = 3 (camera 1); z = 0.3: E_1 = 3, E_2 = 1 (camera 2):
  // D = E_1 - E_2 goes -2 -> +2, its root at 0.25. Then camera 3 wins at z = 0.4 where camera 2
  // was not measured at 0.4: the midpoint 0.35.
  const std::vector<std::vector<DofCell>> cells = {
      {cell(1, 0.2, 1.0), cell(2, 0.2, 3.0), cell(3, 0.2, 5.0)},
      {cell(1, 0.3, 3.0), cell(2, 0.3, 1.0), cell(3, 0.3, 2.0)},
      {cell(1, 0.4, 4.0), cell(2, 0.4, 0.1, false), cell(3, 0.4, 0.5)},
  };
  EXPECT_EQ(measured_well_focused_camera(cells[2]), 3);
  const auto t = measured_transitions(cells);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].from, 1);
  EXPECT_EQ(t[0].to, 2);
  EXPECT_NEAR(t[0].z, 0.25, 1e-12);
  EXPECT_TRUE(t[0].interpolated);
  EXPECT_EQ(t[1].from, 2);
  EXPECT_EQ(t[1].to, 3);
  EXPECT_NEAR(t[1].z, 0.35, 1e-12);
  EXPECT_FALSE(t[1].interpolated);
  EXPECT_FALSE(measured_well_focused_camera({cell(1, 0.2, 1.0, false)}).has_value());
}

// The shipped dof_sweep.yaml with `edits` applied (each from -> to), written as `name` next to a
// copy of camera_head.yaml.
std::filesystem::path edited_config(const std::vector<std::pair<std::string, std::string>>& edits, const std::string& name) {
  const auto dir = saccade::test_support::scratch_root() / "zhao2011_dof_sweep";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/camera_head.yaml", dir / "camera_head.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/dof_sweep.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) ADD_FAILURE() << "'" << from << "' is not in dof_sweep.yaml";
    else text.replace(at, from.size(), to);
  }
  std::ofstream(dir / name) << text;
  return dir / name;
}

// The shipped dof_sweep.yaml shortened to the depths 150 and 900 mm with four frames each.
std::filesystem::path short_config() {
  return edited_config({{"far_m: 1.30", "far_m: 0.90"}, {"step_m: 0.025", "step_m: 0.75"}, {"frames_per_depth: 16", "frames_per_depth: 4"}},
                       "dof_short.yaml");
}

TEST(DofSweep, BadSweepKeysNameFileAndKey) {
  for (const auto& [from, to, message] :
       {std::tuple<std::string, std::string, std::string>{"step_m: 0.025", "step_m: 0", "sweep.step_m: must be > 0"},
        {"far_m: 1.30", "far_m: 0.1", "sweep.far_m: must be >= near_m"},
        {"frames_per_depth: 16", "frames_per_depth: 0", "sweep.frames_per_depth: must be in 1..1000"}}) {
    const auto file = edited_config({{from, to}}, "dof_bad.yaml").string();
    try {
      auto doc = model::config::ConfigDocument::load_file(file);
      (void)parse_dof_sweep_config(doc.root());
      ADD_FAILURE() << "no error for " << to;
    } catch (const model::config::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), file + ": " + message);
    }
  }
}

TEST(DofSweep, ShortSweepMeasuresTheThinLensBlurAndTheProjection) {
  auto doc = model::config::ConfigDocument::load_file(short_config().string());
  const DofSweepConfig config = parse_dof_sweep_config(doc.root());
  ASSERT_EQ(config.depths.size(), 2u);
  const DofSweepRun run = run_dof_sweep(config);
  const auto cells = dof_cells(config, run);
  const auto& head = config.system.head->head;
  // Blur: camera 4 (f = 12 mm, F = 6, a = 870 mm) at 150 mm: c = D b |1/a - 1/z| with D = 2 mm,
  // b = 1 / (1/12 - 1/870) mm = 12.1678 mm: 2 * 12.1678 * |1/870 - 1/150| = 0.13426 mm = 13.43 px.
  EXPECT_NEAR(cells[0][3].blur_px, 13.43, 0.1 * 13.43 + 0.3);
  // Camera 2 (f = 6 mm, a = 400 mm) at 150 mm: D = 1 mm, b = 6.0927 mm: 6.0927 * |1/400 - 1/150|
  // = 25.39 um = 2.54 px.
  EXPECT_NEAR(cells[0][1].blur_px, 2.54, 0.1 * 2.54 + 0.3);
  // Camera 1 (a = 165 mm) at 150 mm: 0.126 px, under a pixel: the renderer does not blur it.
  EXPECT_NEAR(cells[0][0].blur_px, 0.0, 0.3);
  // Projection: camera 4 at 900 mm sees the flower (within a pixel of camera 1 of its axis) at
  // u = cx + fx (x_f - x_4) / z, v = cy + fy (y_f - y_4) / z; the mean over the four frames of
  // the sub-pixel offsets is (0, frac-sum), within 1/2 px of camera 1 = 1.7 px of camera 4.
  const auto& cam4 = head.camera(4);
  const double u = cam4.intrinsics.cx() + cam4.intrinsics.fx() * (0.0 - cam4.position_H.x()) / 0.9;
  const double v = cam4.intrinsics.cy() + cam4.intrinsics.fy() * (0.0 - cam4.position_H.y()) / 0.9;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const DofFrame& f : run.frames[3][1]) mean += f.centroid / 4.0;
  EXPECT_NEAR(mean.x(), u, 1.7 + 1.0);
  EXPECT_NEAR(mean.y(), v, 1.7 + 1.0);
  // Eq. (6) of the model picks camera 1 at 150 mm (E_1 = 0.53 mm, the others above 0.89 mm);
  // the measurement agrees.
  EXPECT_EQ(config.system.head->error_model().well_focused_camera(0.15), 1);
  EXPECT_EQ(measured_well_focused_camera(cells[0]), 1);
}

TEST(DofSweep, ExperimentWritesItsFiguresAndSummary) {
  const auto out = saccade::test_support::scratch_root() / "zhao2011_dof_sweep" / "out";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  load_experiment(short_config().string())->run(out);
  EXPECT_TRUE(std::filesystem::exists(out / "dof_measured.csv"));
  std::ifstream s(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(s);
  const auto& dof = j.at("dof");
  EXPECT_EQ(dof.at("depths_m").size(), 2u);
  EXPECT_EQ(dof.at("measured").at("well_focused_camera").size(), 2u);
  EXPECT_EQ(dof.at("model_well_focused_camera")[0], 1);
  EXPECT_EQ(dof.at("model_switching_points_m").size(), 3u);
  EXPECT_TRUE(dof.at("centroid_only").contains("intervals"));
}

}  // namespace
}  // namespace saccade::systems::zhao2011
