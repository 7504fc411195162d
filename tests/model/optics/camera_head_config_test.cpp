// Tests of the YAML head configuration: the shipped Zhao config, options, and error messages
// that name the file and the key.
#include "model/optics/camera_head_config.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "tests/support/scratch_dir.hpp"

namespace saccade::model::optics {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kZhaoConfig = std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/camera_head.yaml";

constexpr const char* kMinimal = R"(
sensor: {width_px: 512, height_px: 512, pixel_pitch: 10.0e-6}
object_width_m: 0.007
switching_points: computed
cameras:
  - {number: 1, focal_length_m: 0.0035, f_number: 6, focus_distance_m: 0.165}
  - {number: 2, focal_length_m: 0.006, f_number: 6, focus_distance_m: 0.400}
  - {number: 3, focal_length_m: 0.012, f_number: 6, focus_distance_m: 0.630}
  - {number: 4, focal_length_m: 0.012, f_number: 6, focus_distance_m: 0.870}
)";

CameraHeadConfig parse(const std::string& text) {
  const auto doc = config::ConfigDocument::load_string(text, "test.yaml");
  CameraHeadConfig c = parse_camera_head_config(doc.root());
  doc.check_all_used();
  return c;
}

// Replaces the first occurrence of `from` in kMinimal.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(CameraHeadConfig, LoadsTheShippedZhaoHead) {
  const CameraHeadConfig c = load_camera_head_config(kZhaoConfig);
  ASSERT_EQ(c.head.camera_count(), 4);
  EXPECT_DOUBLE_EQ(c.pixel_pitch, 10e-6);
  EXPECT_EQ(c.pixels_across, 512);
  EXPECT_EQ(c.switching_points.source, SwitchingPointSource::kComputed);
  EXPECT_DOUBLE_EQ(c.head.camera(1).intrinsics.fx(), 350.0);  // 3.5 mm / 10 um
  EXPECT_DOUBLE_EQ(c.head.camera(2).intrinsics.cx(), 255.5);
  EXPECT_DOUBLE_EQ(c.head.camera(4).lens.focus_distance(), 0.870);
  // Default positions: camera 3 upper right.
  EXPECT_LT((c.head.camera(3).position_H - Eigen::Vector3d(0.0115, -0.0115, 0)).norm(), 1e-15);
  EXPECT_EQ(c.error_model().switching_points().size(), 3u);
}

TEST(CameraHeadConfig, OptionalKeys) {
  const CameraHeadConfig c = parse(std::string(kMinimal) + R"(
pinhole_distance: image_distance
mount: {base_offset_m: [0.15, 0, -0.01], tilt_axis_offset_m: [0, -0.05, 0.02], head_offset_m: [0, 0, 0.03]}
)");
  // b = 1/(1/3.5 - 1/165) mm = 3.5758514 mm -> 357.58514 px.
  EXPECT_NEAR(c.head.camera(1).intrinsics.fx(), 357.58514, 1e-5);
  EXPECT_DOUBLE_EQ(c.head.mount().tilt_axis_offset.y(), -0.05);
  EXPECT_DOUBLE_EQ(c.head.mount().head_offset.z(), 0.03);
  EXPECT_DOUBLE_EQ(c.head.mount().base_offset.x(), 0.15);
  EXPECT_DOUBLE_EQ(c.head.mount().base_offset.z(), -0.01);
  EXPECT_EQ(parse(kMinimal).head.mount().base_offset, Eigen::Vector3d::Zero());

  const CameraHeadConfig paper =
      parse(edited("switching_points: computed", "switching_points: [0.215, 0.453, 0.732]"));
  EXPECT_EQ(paper.switching_points.source, SwitchingPointSource::kConfigured);
  EXPECT_EQ(paper.switching_points.configured, (std::vector<double>{0.215, 0.453, 0.732}));

  const CameraHeadConfig calibrated = parse(edited(
      "focus_distance_m: 0.400}",
      "focus_distance_m: 0.400, position_m: [-0.012, -0.011, 0.001],"
      " intrinsics: {fx: 601, fy: 602, cx: 250, cy: 260}, distortion: [-0.1, 0.01, 0, 0, 0]}"));
  const HeadCamera& cam2 = calibrated.head.camera(2);
  EXPECT_DOUBLE_EQ(cam2.intrinsics.fy(), 602.0);
  EXPECT_DOUBLE_EQ(cam2.intrinsics.cy(), 260.0);
  EXPECT_DOUBLE_EQ(cam2.intrinsics.distortion().k1, -0.1);
  EXPECT_DOUBLE_EQ(cam2.position_H.z(), 0.001);
}

TEST(CameraHeadConfig, UnknownKeyIsAnErrorNamingFileAndKey) {
  EXPECT_THAT([] { (void)parse(edited("f_number: 6, focus_distance_m: 0.400",
                                      "f_nmber: 6, focus_distance_m: 0.400")); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("test.yaml"), HasSubstr("cameras[1].f_nmber"),
                        HasSubstr("unknown key"))));
  EXPECT_THAT([] { (void)parse(std::string(kMinimal) + "exposure_s: 0.001\n"); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("exposure_s: unknown key")));
}

TEST(CameraHeadConfig, BadValuesNameTheirKey) {
  EXPECT_THAT([] { (void)parse(edited("focus_distance_m: 0.165", "focus_distance_m: 0.002")); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("test.yaml: cameras[0].focus_distance_m:"), HasSubstr("focus_distance"))));
  EXPECT_THAT([] { (void)parse(edited("pixel_pitch: 10.0e-6", "pixel_pitch: ten")); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("sensor.pixel_pitch"), HasSubstr("'ten'"))));
  EXPECT_THAT([] { (void)parse(edited("object_width_m: 0.007\n", "")); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("object_width_m: is missing")));
  EXPECT_THAT([] { (void)parse(edited("switching_points: computed", "switching_points: [0.2, 0.4]")); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  HasSubstr("switching_points: must have 3 elements")));
  EXPECT_THAT([] { (void)parse(edited("switching_points: computed", "switching_points: [0.4, 0.2, 0.7]")); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("ascending")));
  EXPECT_THAT([] { (void)parse(edited("{number: 2,", "{number: 3,")); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("cameras[1].number")));
  EXPECT_THAT([] { (void)parse(edited("switching_points: computed", "switching_points: paper")); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("'paper'")));
}

TEST(CameraHeadConfig, UnreadableFileIsNamed) {
  EXPECT_THAT([] { (void)load_camera_head_config("/nonexistent/head.yaml"); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("/nonexistent/head.yaml")));
  const std::filesystem::path bad = saccade::test_support::scratch_root() / "bad_head.yaml";
  std::ofstream(bad) << "sensor: [unclosed\n";
  EXPECT_THAT([&] { (void)load_camera_head_config(bad.string()); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(bad.string()), HasSubstr("malformed YAML"))));
}

}  // namespace
}  // namespace saccade::model::optics
