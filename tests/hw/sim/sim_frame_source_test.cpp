// The `sim:` frame source on a FakeClock: a still platform renders a bright sphere where the
// pinhole model puts it (by hand: p_C = R_y(pan)^T p_W, u = fx x/z + cx, v = fy y/z + cy);
// the frame follows a devsim Dynamixel servo moved through the real driver (devsim+dynamixel);
// frames are paced by the clock with newest-frame semantics and stamped t0 + n / fps; a
// missing camera is named; start/stop joins the render thread (run under ASan by the lead); a
// frame latency (world.imperfections) delivers in lockstep the frame exposed L earlier.
#include "hw/sim/sim_frame_source.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "hw/camera/camera_set_device.hpp"
#include "hw/camera/camera_uri.hpp"
#include "hw/devsim/devsim_pan_tilt.hpp"
#include "hw/lockstep_clock.hpp"
#include "hw/pan_tilt_uri.hpp"

namespace saccade::hw::sim {
namespace {

using namespace std::chrono_literals;
namespace scene = model::scene;
namespace optics = model::optics;

constexpr int kWidth = 160, kHeight = 120;
constexpr double kFx = 200.0, kCx = 80.0, kCy = 60.0;
constexpr double kPitch = 1e-5;          // m; f = fx * pitch = 2 mm
constexpr double kFps = 100.0;
const Eigen::Vector3d kTarget(0.1, 0.05, 1.0);  // m, in W

std::shared_ptr<const scene::SceneRenderer> sphere_renderer() {
  auto sc = std::make_shared<scene::Scene>();
  // A white, self-lit sphere of radius 2 cm standing still on a black background.
  sc->targets.push_back({scene::EllipsoidTarget({0.02, 0.02, 0.02}, scene::TargetPattern::kSolid, {0, 0, 1}, 1.0),
                         std::make_shared<scene::LinearTrajectory>(kTarget, Eigen::Vector3d::Zero())});
  scene::RenderSettings rs;
  rs.defocus = false;
  rs.motion_blur = false;
  return std::make_shared<scene::SceneRenderer>(sc, rs);
}

std::shared_ptr<const optics::CameraHead> one_camera_head() {
  const optics::CameraIntrinsics K(kFx, kFx, kCx, kCy, kWidth, kHeight);
  const optics::ThinLens lens(kFx * kPitch, 2.0, 1.0);
  return std::make_shared<optics::CameraHead>(std::vector<optics::HeadCamera>{{1, Eigen::Vector3d::Zero(), lens, K}},
                                              optics::PanTiltMount{});
}

scene::CameraRenderSettings render_settings() {
  scene::CameraRenderSettings s;
  s.camera_number = 1;
  s.frame_period = 1.0 / kFps;
  s.exposure = 0.001;
  s.pixel_pitch = kPitch;
  s.sensor.width = kWidth;
  s.sensor.height = kHeight;
  s.sensor.output = scene::SensorOutput::kBgr;
  s.sensor.noise = false;
  s.sensor.reference_exposure = 0.001;
  return s;
}

std::shared_ptr<const SimulatedWorld> world_with(std::shared_ptr<const PanTiltAngleProvider> platform) {
  return std::make_shared<SimulatedWorld>(sphere_renderer(),
                                          std::vector<SimCamera>{{"cam1", one_camera_head(), render_settings(), std::move(platform)}});
}

// Where the pinhole model puts the target for a camera at the W origin turned by R_y(pan).
Eigen::Vector2d expected_pixel(double pan) {
  const double c = std::cos(pan), s = std::sin(pan);
  const double x = c * kTarget.x() - s * kTarget.z(), y = kTarget.y(), z = s * kTarget.x() + c * kTarget.z();
  return {kFx * x / z + kCx, kFx * y / z + kCy};
}

Eigen::Vector2d centroid(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(grey, false);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

// Waits (wall time, bounded) until the source has rendered frame `sequence`.
bool wait_rendered(const SimFrameSource& s, long long sequence) {
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (s.last_sequence() < sequence) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(SimFrameSource, StillPlatformRendersTheTargetWhereThePinholeModelPutsIt) {
  FakeClock clock;
  auto platform = std::make_shared<FixedAngles>(PlatformAngles{0.1, 0.0, 0.0, 0.0});
  SimFrameSource src("cam1", world_with(platform), "cam1", clock);
  ASSERT_TRUE(src.configure().ok());
  EXPECT_EQ(src.format(), (model::FrameFormat{kHeight, kWidth, CV_8UC3}));
  EXPECT_DOUBLE_EQ(src.settings().fps, kFps);
  ASSERT_TRUE(src.activate().ok());
  ASSERT_TRUE(wait_rendered(src, 0));
  camera::Frame f;
  ASSERT_TRUE(src.read(f).ok());
  const Eigen::Vector2d c = centroid(f.image), e = expected_pixel(0.1);  // (79.93, 69.95) px
  EXPECT_NEAR(c.x(), e.x(), 0.1);
  EXPECT_NEAR(c.y(), e.y(), 0.1);
  EXPECT_TRUE(src.deactivate().ok());
}

TEST(SimFrameSource, NewestFrameOnlyStampedAtItsDueTime) {
  FakeClock clock(5s);
  auto platform = std::make_shared<FixedAngles>();
  SimFrameSource src("cam1", world_with(platform), "cam1", clock);
  ASSERT_TRUE(src.configure().ok());
  ASSERT_TRUE(src.activate().ok());  // t0 = 5 s
  ASSERT_TRUE(wait_rendered(src, 0));
  camera::Frame f;
  ASSERT_TRUE(src.read(f).ok());
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(f.time, Nanoseconds{5'000'000'000});
  // Nothing newer until the clock reaches t0 + 1 / fps.
  EXPECT_TRUE(camera::is_no_new_frame(src.read(f)));
  // Jump 35 ms: frames 1..3 are due; only the newest (3, due at 30 ms) is rendered and handed out.
  clock.advance(35ms);
  ASSERT_TRUE(wait_rendered(src, 3));
  ASSERT_TRUE(src.read(f).ok());
  EXPECT_EQ(f.sequence, 3u);
  EXPECT_EQ(f.time, Nanoseconds{5'030'000'000});
  EXPECT_EQ(f.device_time, Nanoseconds{30'000'000});
  EXPECT_EQ(src.frames_rendered(), 2u);
  // Rendering the two frames cost the render thread CPU time, and no more than the whole
  // process has used (its thread CPU clock, summary.json's rendering.cpu_s).
  timespec process{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &process);
  EXPECT_GT(src.render_cpu_seconds(), 0.0);
  EXPECT_LE(src.render_cpu_seconds(), static_cast<double>(process.tv_sec) + 1e-9 * static_cast<double>(process.tv_nsec));
  EXPECT_TRUE(camera::is_no_new_frame(src.read(f)));
  EXPECT_TRUE(src.deactivate().ok());
  EXPECT_TRUE(src.cleanup().ok());
}

// A restart after a safe stop is deactivate() then activate(): the same render thread serves
// the second activation (its per-thread buffers are kept, docs/soak.md), paced from the new t0.
TEST(SimFrameSource, ReactivationReusesTheRenderThreadAndRestartsThePacing) {
  FakeClock clock(5s);
  auto platform = std::make_shared<FixedAngles>();
  SimFrameSource src("cam1", world_with(platform), "cam1", clock);
  ASSERT_TRUE(src.configure().ok());
  EXPECT_EQ(src.render_thread_id(), std::thread::id{});
  ASSERT_TRUE(src.activate().ok());
  const std::thread::id first = src.render_thread_id();
  EXPECT_NE(first, std::thread::id{});
  ASSERT_TRUE(wait_rendered(src, 0));
  EXPECT_TRUE(src.deactivate().ok());
  const std::uint64_t rendered_while_active = src.frames_rendered();
  clock.advance(1s);
  EXPECT_EQ(src.frames_rendered(), rendered_while_active);  // parked: nothing renders
  ASSERT_TRUE(src.activate().ok());  // t0 = 6 s
  EXPECT_EQ(src.render_thread_id(), first);
  ASSERT_TRUE(wait_rendered(src, 0));
  camera::Frame f;
  ASSERT_TRUE(src.read(f).ok());
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(f.time, Nanoseconds{6'000'000'000});
  EXPECT_TRUE(src.deactivate().ok());
  EXPECT_TRUE(src.cleanup().ok());
}

TEST(SimFrameSource, FrameFollowsADevsimServoMovedThroughTheRealDriver) {
  FakeClock clock;
  auto unit = make_pan_tilt("devsim+dynamixel:?ids=1,2&mode=position&watchdog_ms=2540&timeout_ms=500", "head");
  auto* devsim_unit = dynamic_cast<devsim::DevsimPanTilt*>(unit.get());
  ASSERT_NE(devsim_unit, nullptr);
  SimFrameSource src("cam1", world_with(devsim_unit->true_angles()), "cam1", clock);
  // The frame at pan = 0 first: the simulated servos start at the zero count, active or not.
  ASSERT_TRUE(src.configure().ok());
  ASSERT_TRUE(src.activate().ok());
  ASSERT_TRUE(wait_rendered(src, 0));
  camera::Frame f;
  ASSERT_TRUE(src.read(f).ok());
  const Eigen::Vector2d c0 = centroid(f.image), e0 = expected_pixel(0.0);  // (100, 70) px
  EXPECT_NEAR(c0.x(), e0.x(), 0.1);
  EXPECT_NEAR(c0.y(), e0.y(), 0.1);

  // Command pan = 0.1 rad over the pty; the servo quantises it to whole counts: 0.1 rad =
  // 65.2 counts -> 65 counts. Wait (reading back through the driver, which also keeps the bus
  // watchdog fed) until the read-back is that count and the servo model has settled on it.
  // A loaded machine may hold this thread longer than the bus watchdog (100 ms) between two
  // transactions; the driver then reports the trip by name and the unit is brought back the
  // only way there is: the explicit reset, configure, activate, and the goal again.
  const double goal = 0.1;
  const double pan = std::round(goal * 4096.0 / (2.0 * M_PI)) * 2.0 * M_PI / 4096.0;
  auto start_unit = [&] {
    if (unit->state() == DeviceState::kFault) {
      ASSERT_TRUE(unit->reset().ok());
    }
    ASSERT_TRUE(unit->configure().ok());
    ASSERT_TRUE(unit->activate().ok());
    ASSERT_TRUE(unit->write_position(goal, 0.0).ok());
  };
  start_unit();
  PanTiltState st;
  int restarts = 0;
  const auto give_up = std::chrono::steady_clock::now() + 120s;  // a limit for a hung test only
  for (;;) {
    const Status s = unit->read(st);
    if (s.code == StatusCode::kDeactivate) {
      ASSERT_NE(std::string(s.message).find("bus watchdog tripped"), std::string::npos) << s.message;
      unit->latch_fault();  // what the loop does with a kDeactivate
      ++restarts;
      start_unit();
      continue;
    }
    ASSERT_TRUE(s.ok()) << s.message;
    if (std::abs(st.pan - pan) <= 1e-9 && std::abs(devsim_unit->true_angles()->angles().pan - pan) <= 1e-4) break;
    ASSERT_LT(std::chrono::steady_clock::now(), give_up) << "the servo never settled on its goal";
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_NEAR(st.pan, pan, 1e-9);
  if (restarts > 0) std::printf("note: the bus watchdog tripped %d time(s) under load; reset and resumed\n", restarts);

  clock.advance(10ms);  // frame 1
  ASSERT_TRUE(wait_rendered(src, 1));
  ASSERT_TRUE(src.read(f).ok());
  const Eigen::Vector2d c1 = centroid(f.image), e1 = expected_pixel(pan);
  EXPECT_NEAR(c1.x(), e1.x(), 0.15);
  EXPECT_NEAR(c1.y(), e1.y(), 0.15);
  EXPECT_GT(c0.x() - c1.x(), 15.0);  // the target moved left by about 20 px
  EXPECT_TRUE(src.deactivate().ok());
  EXPECT_TRUE(unit->deactivate().ok());
}

// Lockstep (hw/lockstep_clock.hpp): a devsim servo turning at a constant commanded rate and a
// camera on it, both participants of a LockstepClock. After each sleep_until(t_k) the frame due
// at t_k is already there (read succeeds at once: no polling), it is frame k, and it shows the
// target through the servo's true angle at t_k; that angle does not move in wall time, only
// when the clock does.
TEST(SimFrameSource, LockstepHandsOutEveryFrameSeenFromTheUnitsAngleAtItsInstant) {
  LockstepClock clock;
  auto unit = make_pan_tilt("devsim+dynamixel:?ids=1,2&watchdog_ms=2540&timeout_ms=500", "head");
  auto* devsim_unit = dynamic_cast<devsim::DevsimPanTilt*>(unit.get());
  ASSERT_NE(devsim_unit, nullptr);
  SimFrameSource src("cam1", world_with(devsim_unit->true_angles()), "cam1", clock);
  ASSERT_TRUE(unit->configure().ok());
  ASSERT_TRUE(unit->activate().ok());
  devsim_unit->lockstep_start(clock.now());
  clock.add_participant(*devsim_unit);
  clock.add_participant(src);
  ASSERT_TRUE(src.configure().ok());
  ASSERT_TRUE(src.activate().ok());
  ASSERT_TRUE(unit->write_velocity(1.0, 0.0).ok());
  PanTiltState st;
  double previous_pan = -1.0;
  for (int k = 0; k <= 6; ++k) {
    clock.sleep_until(Nanoseconds{k * 10'000'000LL});  // 1 / kFps
    camera::Frame f;
    ASSERT_TRUE(src.read(f).ok()) << "frame " << k << " is ready when the clock returns";
    EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(k));
    EXPECT_EQ(f.time, Nanoseconds{k * 10'000'000LL});
    const double pan = devsim_unit->true_angles()->angles().pan;
    std::this_thread::sleep_for(5ms);
    EXPECT_EQ(devsim_unit->true_angles()->angles().pan, pan) << "wall time does not move the unit";
    const Eigen::Vector2d c = centroid(f.image), e = expected_pixel(pan);
    EXPECT_NEAR(c.x(), e.x(), 0.15) << k;
    EXPECT_NEAR(c.y(), e.y(), 0.15) << k;
    if (k > 0) {
      EXPECT_GT(pan, previous_pan) << "the world moved the unit between the instants";
    }
    previous_pan = pan;
    ASSERT_TRUE(unit->read(st).ok());  // keeps the bus watchdog fed, as the loop's read does
  }
  EXPECT_EQ(src.frames_rendered(), 7u);
  EXPECT_TRUE(src.deactivate().ok());
  EXPECT_TRUE(unit->deactivate().ok());
}

// A platform whose pan is a known function of the clock's time, pan(t) = kPan0 + kPanRate t,
// reported with zero rate (so the render block holds the pose over the exposure).
class ClockDrivenPan final : public PanTiltAngleProvider {
 public:
  static constexpr double kPan0 = 0.05, kPanRate = 1.0;  // rad, rad/s
  explicit ClockDrivenPan(const TimeSource& clock) : clock_(clock) {}
  [[nodiscard]] PlatformAngles angles() const override { return {pan_at(clock_.now()), 0.0, 0.0, 0.0}; }
  [[nodiscard]] static double pan_at(Nanoseconds t) { return kPan0 + kPanRate * to_seconds(t); }

 private:
  const TimeSource& clock_;
};

// world.imperfections.camera_timing.frame_latency on a sim: camera, in lockstep: with
// L = 2 frame periods the frame delivered at t_k (stamped t_k, sequence k) shows the target
// through the platform's pan at t_{max(k - 2, 0)} (the unit stood still before the run), i.e.
// 2 px per frame behind the pan at t_k (fx 200 px x 0.01 rad per frame); without it, at t_k.
// Expected pixels by hand: expected_pixel(pan) (the pinhole model, file comment).
TEST(SimFrameSource, FrameLatencyDeliversTheFrameExposedLEarlierInLockstep) {
  for (const int latency_frames : {0, 2}) {
    LockstepClock clock;
    auto platform = std::make_shared<ClockDrivenPan>(clock);
    scene::CameraRenderSettings settings = render_settings();
    settings.latency = latency_frames / kFps;
    auto world = std::make_shared<SimulatedWorld>(sphere_renderer(), std::vector<SimCamera>{{"cam1", one_camera_head(), settings, platform}});
    SimFrameSource src("cam1", world, "cam1", clock);
    clock.add_participant(src);
    ASSERT_TRUE(src.configure().ok());
    ASSERT_TRUE(src.activate().ok());
    for (int k = 0; k <= 5; ++k) {
      const Nanoseconds t_k{k * 10'000'000LL};  // 1 / kFps
      clock.sleep_until(t_k);
      camera::Frame f;
      ASSERT_TRUE(src.read(f).ok()) << "frame " << k;
      EXPECT_EQ(f.sequence, static_cast<std::uint64_t>(k));
      EXPECT_EQ(f.time, t_k) << "stamped when it is delivered";
      const Nanoseconds exposed{std::max(k - latency_frames, 0) * 10'000'000LL};
      const Eigen::Vector2d c = centroid(f.image), e = expected_pixel(ClockDrivenPan::pan_at(exposed));
      EXPECT_NEAR(c.x(), e.x(), 0.15) << "latency " << latency_frames << ", frame " << k;
      EXPECT_NEAR(c.y(), e.y(), 0.15) << "latency " << latency_frames << ", frame " << k;
      if (latency_frames > 0 && k >= latency_frames) {
        EXPECT_GT(std::abs(c.x() - expected_pixel(ClockDrivenPan::pan_at(t_k)).x()), 3.0) << "not the frame of t_k";
      }
    }
    EXPECT_TRUE(src.deactivate().ok());
  }
}

TEST(SimulatedWorld, AGainsInputNeedsTheCamerasAutoExposure) {
  scene::CameraRenderSettings settings = render_settings();
  settings.gains_input = true;
  auto platform = std::make_shared<FixedAngles>();
  EXPECT_THROW(SimulatedWorld(sphere_renderer(), {{"cam1", one_camera_head(), settings, platform}}), std::invalid_argument);
  model::imperfections::CameraAutoExposureParams ae;
  ae.period = 1.0 / kFps;
  ae.width = kWidth;
  ae.height = kHeight;
  ae.exposure_time_constant = 0.1;
  EXPECT_NO_THROW(SimulatedWorld(sphere_renderer(), {{"cam1", one_camera_head(), settings, platform, nullptr, ae}}));
  EXPECT_THROW(SimulatedWorld(sphere_renderer(), {{"cam1", one_camera_head(), render_settings(), platform, nullptr, ae}}),
               std::invalid_argument);
}

// A world built not started stands at scene time 0 until its epoch, whatever the clock shows:
// a sphere moving at 0.2 m/s in x (40 px/s at 1 m through fx 200 px) renders at its start
// position at clock time 10 s, and after set_epoch(10 s) at the position of 0.5 s of motion
// at clock time 10.5 s (20 px to the right).
TEST(SimulatedWorld, AWorldNotStartedShowsTheScenesStartUntilItsEpoch) {
  auto sc = std::make_shared<scene::Scene>();
  sc->targets.push_back({scene::EllipsoidTarget({0.02, 0.02, 0.02}, scene::TargetPattern::kSolid, {0, 0, 1}, 1.0),
                         std::make_shared<scene::LinearTrajectory>(kTarget, Eigen::Vector3d(0.2, 0.0, 0.0))});
  scene::RenderSettings rs;
  rs.defocus = false;
  rs.motion_blur = false;
  auto world = std::make_shared<SimulatedWorld>(std::make_shared<scene::SceneRenderer>(sc, rs),
                                                std::vector<SimCamera>{{"cam1", one_camera_head(), render_settings(),
                                                                        std::make_shared<FixedAngles>()}},
                                                SimulatedWorld::kNotStarted);
  EXPECT_EQ(world->scene_time(Nanoseconds{0}), 0.0);
  EXPECT_EQ(world->scene_time(10s), 0.0);
  FakeClock clock(10s);
  SimFrameSource src("cam1", world, "cam1", clock);
  ASSERT_TRUE(src.configure().ok());
  ASSERT_TRUE(src.activate().ok());
  ASSERT_TRUE(wait_rendered(src, 0));
  camera::Frame f;
  ASSERT_TRUE(src.read(f).ok());
  EXPECT_NEAR(centroid(f.image).x(), expected_pixel(0.0).x(), 0.1) << "the sphere at its start, not 10 s on";
  world->set_epoch(10s);
  EXPECT_EQ(world->scene_time(9s), 0.0) << "before the epoch: the start";
  EXPECT_DOUBLE_EQ(world->scene_time(10'500ms), 0.5);
  clock.advance(500ms);
  ASSERT_TRUE(wait_rendered(src, 50));
  ASSERT_TRUE(src.read(f).ok());
  EXPECT_EQ(f.sequence, 50u);
  EXPECT_NEAR(centroid(f.image).x(), expected_pixel(0.0).x() + 200.0 * 0.2 * 0.5, 0.3);
  EXPECT_TRUE(src.deactivate().ok());
}

TEST(SimFrameSource, UnknownCameraIsNamedAtConfigure) {
  FakeClock clock;
  SimFrameSource src("cam9", world_with(std::make_shared<FixedAngles>()), "cam9", clock);
  const Status s = src.configure();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(std::string(s.message), "sim:cam9: no camera 'cam9' in the simulated world (has: cam1)");
}

TEST(SimFrameSource, SimUriNeedsAWorld) {
  FakeClock clock;
  EXPECT_THROW((void)camera::make_frame_source("sim:cam1", clock, "cam1"), std::invalid_argument);
  auto src = camera::make_frame_source("sim:cam1", clock, "cam1", world_with(std::make_shared<FixedAngles>()));
  EXPECT_NE(dynamic_cast<SimFrameSource*>(src.get()), nullptr);
  EXPECT_THROW((void)camera::parse_camera_uri("sim:cam1?fps=30"), std::invalid_argument);
}

TEST(SimFrameSource, CameraSetOfSimCamerasStartsAndStopsCleanly) {
  FakeClock clock;
  auto world = world_with(std::make_shared<FixedAngles>());
  // Two set members render the same world camera; each has its own thread and buffers.
  auto set = camera::CameraSetDevice::from_uris("cameras", {{"a", "sim:cam1"}, {"b", "sim:cam1"}}, clock, {}, world);
  for (int round = 0; round < 3; ++round) {
    ASSERT_TRUE(set->configure().ok());
    ASSERT_TRUE(set->activate().ok());  // waits for the first complete set
    clock.advance(10ms);
    ASSERT_TRUE(set->deactivate().ok());
    ASSERT_TRUE(set->cleanup().ok());
  }
  // Destroying an active set joins its render threads.
  ASSERT_TRUE(set->configure().ok());
  ASSERT_TRUE(set->activate().ok());
  set.reset();
  SUCCEED();
}

}  // namespace
}  // namespace saccade::hw::sim
