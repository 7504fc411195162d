// The `world:` section: worlds built from the shipped paper configs (configs/zhao2011/
// rotation.yaml, configs/oike2007/pendulum.yaml) carry the cameras, frame rates, formats and
// head geometry those files state; a camera or platform the run does not have is named; the
// world's own keys go through the strict reader; a Zhao world renders through a sim: source.
#include "systems/runs/simulated_world_config.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "hw/sim/sim_frame_source.hpp"

namespace saccade::systems {
namespace {

using namespace std::chrono_literals;

const std::string kConfigs = std::string(SACCADE_SOURCE_DIR) + "/configs/";

WorldConfig world_of(const std::string& text) {
  auto doc = model::config::ConfigDocument::load_string(text, "run.yaml");
  WorldConfig w = WorldConfig::from_yaml(doc.root().child("world"));
  doc.check_all_used();
  return w;
}

PlatformAngleMap still(const std::vector<std::string>& names) {
  PlatformAngleMap m;
  for (const auto& n : names) m[n] = std::make_shared<hw::sim::FixedAngles>();
  return m;
}

TEST(SimulatedWorldConfig, ZhaoWorldHasTheFourCamerasOfTheConfig) {
  const WorldConfig w = world_of("world:\n  scene: " + kConfigs + "zhao2011/rotation.yaml\n  cameras:\n"
                                 "    - {name: cam1, camera: 1, platform: pan_tilt}\n"
                                 "    - {name: cam2, camera: 2, platform: pan_tilt}\n"
                                 "    - {name: cam3, camera: 3, platform: pan_tilt}\n"
                                 "    - {name: cam4, camera: 4, platform: pan_tilt}\n");
  const auto world = build_simulated_world(w, still({"pan_tilt"}), 1.0, hw::Nanoseconds{0});
  ASSERT_EQ(world->cameras().size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const hw::sim::SimCamera& c = world->cameras()[static_cast<size_t>(i)];
    EXPECT_EQ(c.name, "cam" + std::to_string(i + 1));
    EXPECT_EQ(c.render.camera_number, i + 1);
    EXPECT_DOUBLE_EQ(c.render.frame_period, 1.0 / 500.0);  // camera.frame_rate: 500
    EXPECT_DOUBLE_EQ(c.render.exposure, 0.001);            // camera.exposure_s
    EXPECT_EQ(c.render.sensor.width, 512);                 // camera_head.yaml sensor
    EXPECT_EQ(c.render.sensor.height, 512);
  }
  // The 3.5 / 6 / 12 / 12 mm lenses of camera_head.yaml.
  EXPECT_DOUBLE_EQ(world->cameras()[0].head->camera(1).lens.focal_length(), 0.0035);
  EXPECT_DOUBLE_EQ(world->cameras()[3].head->camera(4).lens.focal_length(), 0.012);

  // A frame renders through a sim: source: 512 x 512 Bayer (one channel).
  hw::FakeClock clock;
  hw::sim::SimFrameSource src("cam2", world, "cam2", clock);
  ASSERT_TRUE(src.configure().ok());
  EXPECT_EQ(src.format(), (model::FrameFormat{512, 512, CV_8UC1}));
  ASSERT_TRUE(src.activate().ok());
  hw::camera::Frame f;
  hw::Status s = src.read(f);
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (hw::camera::is_no_new_frame(s) && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(2ms);
    s = src.read(f);
  }
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(f.image.rows, 512);
  EXPECT_GT(cv::mean(f.image)[0], 1.0);  // the lit background, not a black frame
  EXPECT_TRUE(src.deactivate().ok());
}

TEST(SimulatedWorldConfig, OikeWorldHasTwoFvPtzHeadsOnTheBaseline) {
  const WorldConfig w = world_of("world:\n  scene: " + kConfigs + "oike2007/pendulum.yaml\n  cameras:\n"
                                 "    - {name: left, camera: left, platform: ptu_left}\n"
                                 "    - {name: right, camera: right, platform: ptu_right}\n");
  const auto world = build_simulated_world(w, still({"ptu_left", "ptu_right"}), 4.0, hw::Nanoseconds{0});
  ASSERT_EQ(world->cameras().size(), 2u);
  const hw::sim::SimCamera& l = world->cameras()[0];
  const hw::sim::SimCamera& r = world->cameras()[1];
  EXPECT_DOUBLE_EQ(l.render.frame_period, 1.0 / 30.0);  // frame_rate: 30
  EXPECT_EQ(l.render.sensor.width, 640);                // camera: 640 x 480
  EXPECT_EQ(l.render.sensor.height, 480);
  EXPECT_FALSE(l.render.zoom_focus_inputs);
  // baseline: 0.30 m -> pan axes at x = -0.15 and +0.15 m.
  EXPECT_DOUBLE_EQ(l.head->mount().base_offset.x(), -0.15);
  EXPECT_DOUBLE_EQ(r.head->mount().base_offset.x(), 0.15);
  EXPECT_NE(l.platform, r.platform);
}

TEST(SimulatedWorldConfig, UnknownCameraOrPlatformIsNamed) {
  const std::string head = "world:\n  scene: " + kConfigs + "zhao2011/rotation.yaml\n  cameras:\n";
  try {
    (void)build_simulated_world(world_of(head + "    - {name: cam5, camera: 5, platform: pan_tilt}\n"), still({"pan_tilt"}),
                                1.0, hw::Nanoseconds{0});
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("world camera 'cam5': camera '5' is not one of 1..4"), std::string::npos) << e.what();
  }
  try {
    (void)build_simulated_world(world_of(head + "    - {name: cam1, camera: 1, platform: head}\n"), still({"pan_tilt"}), 1.0,
                                hw::Nanoseconds{0});
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "world camera 'cam1': platform 'head' is not a pan-tilt device of this run (has: pan_tilt)");
  }
}

TEST(SimulatedWorldConfig, WorldKeysAreStrict) {
  EXPECT_THROW((void)world_of("world:\n  scene: x.yaml\n  cameras:\n    - {name: a, camera: 1, platform: p, fps: 3}\n"),
               model::config::ConfigError);
  EXPECT_THROW((void)world_of("world:\n  cameras:\n    - {name: a, camera: 1, platform: p}\n"), model::config::ConfigError);
}

}  // namespace
}  // namespace saccade::systems
