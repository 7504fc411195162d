// Closed-loop tests of Zhao et al.'s four-camera head with rendered images in the loop, on
// shortened versions of the two shipped experiments (configs/zhao2011/*.yaml): after
// acquisition the object never leaves the selected camera's view and the selected camera is
// eq. (7)'s on the true depth in at least 95 % of the frames (issue 3). Plus the config's
// strictness, the initial aim and the size-normalised crop.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "model/config/yaml_config.hpp"
#include "systems/zhao2011/zhao2011_metrics.hpp"
#include "systems/zhao2011/zhao2011_strips.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::systems::zhao2011 {
namespace {

Zhao2011Config shipped(const std::string& name, double duration) {
  auto doc = model::config::ConfigDocument::load_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/" + name);
  (void)doc.root().get<std::string>("experiment");
  Zhao2011Config c = parse_zhao2011_config(doc.root());
  doc.check_all_used();
  c.duration = duration;
  return c;
}

Zhao2011Metrics expect_tracks(const Zhao2011Config& c, bool prediction) {
  const Zhao2011Run run = run_zhao2011(c, prediction, false, "test");
  const Zhao2011Metrics m = compute_metrics(c, run);
  // 0.5 s at 500 fps: rows t = 0, 0.002, ..., 0.5; after acquisition (0.02 s) 241 of them.
  EXPECT_EQ(m.frames, 241);
  EXPECT_EQ(m.selected_view_lost_frames, 0) << "prediction " << prediction;
  EXPECT_GE(m.well_focused_correct_fraction, 0.95) << "prediction " << prediction;
  ::testing::Test::RecordProperty(prediction ? "correct_fraction_with_predictor" : "correct_fraction_without_predictor",
                 std::to_string(m.well_focused_correct_fraction));
  ::testing::Test::RecordProperty(prediction ? "centroid_rms_px_with_predictor" : "centroid_rms_px_without_predictor",
                 std::to_string(m.centroid_error_rms_px));
  return m;
}

// Issue 14's bounds (docs/zhao2011.md, section 9), on the shipped controller with the predictor.
TEST(Zhao2011ClosedLoop, BackAndForthKeepsTheObjectInTheSelectedView) {
  const Zhao2011Config c = shipped("back_and_forth.yaml", 0.5);  // one full 200 -> 1200 -> 200 mm cycle
  const Zhao2011Metrics m = expect_tracks(c, true);
  EXPECT_LE(m.centroid_error_rms_px_steady, 6.0);  // outside the 40 ms after each camera switch
  EXPECT_EQ(m.tracking_losses, 0);
}

TEST(Zhao2011ClosedLoop, RotationKeepsTheObjectInTheSelectedView) {
  const Zhao2011Config c = shipped("rotation.yaml", 0.5);  // 2.5 revolutions
  const Zhao2011Metrics m = expect_tracks(c, true);
  EXPECT_LE(m.centroid_error_rms_px, 8.0);
  EXPECT_LE(m.centroid_error_max_px, 30.0);
  EXPECT_EQ(m.tracking_losses, 0);
  EXPECT_GE(m.well_focused_correct_fraction, 0.99);
}

TEST(Zhao2011Config, UnknownKeyNamesFileAndKey) {
  const auto dir = saccade::test_support::scratch_root() / "saccade_zhao2011_config_test";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/camera_head.yaml", dir / "camera_head.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/rotation.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text += "predictor_typo: 1\n";
  const auto file = dir / "bad.yaml";
  std::ofstream(file) << text;
  auto doc = model::config::ConfigDocument::load_file(file.string());
  (void)parse_zhao2011_config(doc.root());
  try {
    doc.check_all_used();
    FAIL() << "no throw";
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("predictor_typo"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(Zhao2011Strips, SizeNormalisedCropCentresAndScalesTheObject) {
  // A white disc of radius 10 px at (300, 200): M0 ~ pi 100, equivalent diameter 20 px; in a
  // 200 px crop it becomes 35 % = 70 px wide, centred at (99.5, 99.5).
  cv::Mat img(512, 512, CV_8UC3, cv::Scalar::all(0));
  cv::circle(img, {300, 200}, 10, cv::Scalar::all(255), cv::FILLED);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  const double mass = cv::countNonZero(grey);
  const cv::Mat crop = size_normalised_crop(img, {300.0, 200.0}, mass, 200);
  cv::Mat g, bin;
  cv::cvtColor(crop, g, cv::COLOR_BGR2GRAY);
  cv::threshold(g, bin, 127, 255, cv::THRESH_BINARY);
  const cv::Moments mo = cv::moments(bin, true);
  EXPECT_NEAR(mo.m10 / mo.m00, 99.5, 0.5);
  EXPECT_NEAR(mo.m01 / mo.m00, 99.5, 0.5);
  EXPECT_NEAR(2.0 * std::sqrt(mo.m00 / std::numbers::pi), 70.0, 2.0);
}

}  // namespace
}  // namespace saccade::systems::zhao2011
