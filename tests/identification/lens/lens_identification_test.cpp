// Lens identification round trip: datasets rendered by the scene renderer for the four Zhao
// et al. cameras (truth: III-A's f, F, a) -> measured blur circles and image sizes -> Ceres
// fit; and the bad-input errors (unreadable image, missing column, too few depths) that must
// name the file and write nothing.
#include "identification/lens/identify_lens.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "identification/lens/blur_measurement.hpp"
#include "identification/lens/lens_dataset.hpp"
#include "model/optics/camera_head_config.hpp"

namespace saccade::identification::lens {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string scratch(const std::string& name) {
  const fs::path p = fs::path(SACCADE_BINARY_DIR) / "lens_id_test" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p.string();
}

// The Zhao head with the pinhole at the image distance b, so images magnify by b/z (eq. (2)).
model::optics::CameraHead zhao_head() {
  return model::optics::zhao2011_camera_head(model::optics::kZhao2011PixelPitch, {},
                                             model::optics::PinholeDistance::kImageDistance);
}

TEST(PixelDiscSecondMoment, ClosedFormsAtPixelCentre) {
  // A large disc: d^2/8 + 1/6 (continuous disc plus pixel box) within 1 %.
  EXPECT_NEAR(pixel_disc_second_moment(20.0, 0.0, 0.0), 400.0 / 8.0 + 1.0 / 6.0, 0.01 * 50.0);
  // Smaller than a pixel, centred on it: all in one pixel.
  EXPECT_NEAR(pixel_disc_second_moment(0.8, 0.0, 0.0), 0.0, 1e-12);
  // Smaller than a pixel, on a pixel corner: four equal pixels at distance sqrt(0.5).
  EXPECT_NEAR(pixel_disc_second_moment(0.4, 0.5, 0.5), 0.5, 1e-12);
}

TEST(LensIdentification, RoundTripOnRenderedImagesRecoversFAndAWithinTwoPercent) {
  const std::string dir = scratch("zhao");
  generate_lens_dataset(zhao_head(), model::optics::kZhao2011PixelPitch, LensDatasetGeneration{}, dir);
  const std::string out = dir + "/lens.yaml";
  const LensIdentification id = run_identify_lens(dir, out);
  ASSERT_EQ(id.cameras.size(), 4u);
  // Zhao et al. III-A: f = 3.5, 6, 12, 12 mm; F = 6; a = 165, 400, 630, 870 mm.
  const double f[] = {0.0035, 0.006, 0.012, 0.012};
  const double a[] = {0.165, 0.400, 0.630, 0.870};
  for (int k = 0; k < 4; ++k) {
    const LensFitResult& c = id.cameras[static_cast<size_t>(k)];
    EXPECT_EQ(c.camera, k + 1);
    EXPECT_NEAR(c.lens.focal_length(), f[k], 0.02 * f[k]) << "camera " << k + 1;
    EXPECT_NEAR(c.lens.focus_distance(), a[k], 0.02 * a[k]) << "camera " << k + 1;
    EXPECT_NEAR(c.lens.f_number(), 6.0, 0.05 * 6.0) << "camera " << k + 1;
    EXPECT_GT(c.sd_focal_length, 0.0);
    EXPECT_GT(c.sd_focus_distance, 0.0);
    EXPECT_EQ(c.blur_used + c.blur_unresolved, 10);
    EXPECT_EQ(c.size_used, 10);
  }
  // Switching points of eq. (7) from the identified lenses: within 2 % of the model's values
  // for the true lenses at delta = 10 um (215.3, 452.9, 731.8 mm, docs/optics.md).
  ASSERT_EQ(id.switching_points.size(), 3u);
  const double z[] = {0.21533, 0.45291, 0.73178};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(id.switching_points[static_cast<size_t>(k)], z[k], 0.02 * z[k]);

  // The written cameras entries load as camera_head.yaml's camera entries.
  YAML::Node written = YAML::LoadFile(out);
  YAML::Node config = YAML::LoadFile(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/camera_head.yaml");
  config["cameras"] = written["cameras"];
  YAML::Emitter emitter;
  emitter << config;
  const auto doc = model::config::ConfigDocument::load_string(emitter.c_str(), out);
  const auto loaded = model::optics::parse_camera_head_config(doc.root());
  doc.check_all_used();
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(loaded.head.camera(k + 1).lens.focal_length(), id.cameras[static_cast<size_t>(k)].lens.focal_length(), 1e-11 * f[k]);
  }
  EXPECT_FALSE(fs::exists(out + ".tmp"));
}

// A small valid dataset (camera 2 only) to break in the bad-input tests.
std::string small_dataset(const std::string& name) {
  const std::string dir = scratch(name);
  const model::optics::CameraHead full = zhao_head();
  LensDatasetGeneration g;
  g.depths = {{0.08, 0.1, 0.13, 0.18, 0.6}};
  // CameraHead numbers its cameras 1..I: this single camera is number 2 of the Zhao head.
  generate_lens_dataset(model::optics::CameraHead({model::optics::HeadCamera{1, Eigen::Vector3d::Zero(), full.camera(2).lens,
                                                                             full.camera(2).intrinsics}},
                                                  {}),
                        model::optics::kZhao2011PixelPitch, g, dir);
  return dir;
}

void expect_failure_without_output(const std::string& dir, const std::string& message) {
  const std::string out = dir + "/lens.yaml";
  try {
    (void)run_identify_lens(dir, out);
    ADD_FAILURE() << "no error; expected " << message;
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(message));
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".tmp"));
}

TEST(LensIdentification, SmallDatasetFitsOneCamera) {
  const std::string dir = small_dataset("small_ok");
  const LensIdentification id = run_identify_lens(dir, dir + "/lens.yaml");
  ASSERT_EQ(id.cameras.size(), 1u);
  EXPECT_NEAR(id.cameras[0].lens.focal_length(), 0.006, 0.02 * 0.006);
  EXPECT_NEAR(id.cameras[0].lens.focus_distance(), 0.4, 0.02 * 0.4);
  EXPECT_TRUE(id.switching_points.empty());
}

TEST(LensIdentification, UnreadableImageIsNamed) {
  const std::string dir = small_dataset("bad_image");
  std::ofstream(dir + "/cam1_point_02.png") << "not a png";
  expect_failure_without_output(dir, dir + "/index.csv: line 6: column image: cannot read " + dir + "/cam1_point_02.png");
}

TEST(LensIdentification, MissingColumnIsNamed) {
  const std::string dir = small_dataset("bad_column");
  std::ofstream(dir + "/index.csv") << "camera,image,kind\n1,cam1_point_00.png,point\n";
  expect_failure_without_output(dir, dir + "/index.csv: line 1: column depth_m: is missing");
}

TEST(LensIdentification, TooFewDepthsAreReported) {
  const std::string dir = small_dataset("few_depths");
  // Keep the header and the rows of the first two depths only (point and disc each).
  std::ifstream in(dir + "/index.csv");
  std::string header, line, kept;
  std::getline(in, header);
  for (int i = 0; i < 4 && std::getline(in, line); ++i) kept += line + "\n";
  in.close();
  std::ofstream(dir + "/index.csv") << header << "\n" << kept;
  expect_failure_without_output(dir, "index.csv: camera 1: resolved blur circles at 2 distinct depths");
}

TEST(LensIdentification, MalformedRowsAndMissingDatasetYaml) {
  const std::string dir = small_dataset("bad_rows");
  std::ofstream(dir + "/index.csv") << "camera,depth_m,image,kind,size_m\n1,0.1,cam1_point_00.png,point,\n1,far,x.png,point,\n";
  expect_failure_without_output(dir, dir + "/index.csv: line 3: column depth_m: must be a number, got 'far'");
  std::ofstream(dir + "/index.csv") << "camera,depth_m,image,kind,size_m\n1,0.1,cam1_disc_00.png,disc,\n";
  expect_failure_without_output(dir, dir + "/index.csv: line 2: column size_m: is empty; a disc needs its diameter");
  std::ofstream(dir + "/index.csv") << "camera,depth_m,image,kind,colour\n";
  expect_failure_without_output(dir, dir + "/index.csv: line 1: column colour: unknown column");
  fs::remove(dir + "/dataset.yaml");
  expect_failure_without_output(dir, dir + "/dataset.yaml: missing");
}

TEST(LensIdentification, ACameraNumberOutsideItsBoundIsNamed) {
  // The fuzzer's finding (docs/fuzzing.md): a camera number of 87 digits overflowed the cast to
  // int (undefined behaviour) instead of being refused.
  const std::string dir = small_dataset("bad_camera");
  const std::string huge(86, '9');
  std::ofstream(dir + "/index.csv") << "camera,depth_m,image,kind\n" << huge << "0,0.4,a.png,point\n";
  expect_failure_without_output(dir, dir + "/index.csv: line 2: column camera: must be a camera number in [1, 1000], got '" + huge + "0'");
  std::ofstream(dir + "/index.csv") << "camera,depth_m,image,kind\n1001,0.4,a.png,point\n";
  expect_failure_without_output(dir, dir + "/index.csv: line 2: column camera: must be a camera number in [1, 1000], got '1001'");
  std::ofstream(dir + "/index.csv") << "camera,depth_m,image,kind\n0,0.4,a.png,point\n";
  expect_failure_without_output(dir, dir + "/index.csv: line 2: column camera: must be a camera number in [1, 1000], got '0'");
}

}  // namespace
}  // namespace saccade::identification::lens
