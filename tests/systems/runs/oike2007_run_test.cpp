// `saccade run` kind oike2007: the shipped configs load; a short lockstep run of the
// simulated-hardware config (two sim: cameras, two devsim+ptu units through the real PTU
// driver) starts with both units on the target and keeps it in both images and under both
// trackers (checked against the trajectory's own position projected by hand through the logged
// angles); the same run on the wall clock completes and starts on the target (nothing that
// depends on the machine's load is asserted there); a missing
// camera file and a missing PTU port are named and nothing moves; config errors name the key;
// the simulated diagram and the hardware diagram share the controller wiring.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <typeinfo>

#include "model/config/yaml_config.hpp"
#include "systems/oike2007/oike_system.hpp"
#include "systems/runs/loop_run.hpp"
#include "run_test_support.hpp"

namespace saccade::systems {
namespace {

const std::string kSrc = std::string(SACCADE_SOURCE_DIR);
const std::string kHw = kSrc + "/configs/hw/";

std::filesystem::path scratch(const std::string& name) { return testing::scratch_dir("oike_run_" + name); }

std::string shipped(const std::string& name) { return testing::shipped_hw_config(name); }

std::filesystem::path write_config(const std::filesystem::path& dir, const std::string& text) {
  const auto path = dir / "run.yaml";
  std::ofstream(path) << text;
  return path;
}

std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& p) { return testing::read_csv_columns(p); }

// Pinhole projection of p_W into an FV-PTZ camera at `centre` turned by (pan, tilt):
// R_BC = R_y(pan) R_x(tilt) (x right, y down, z forward; positive pan turns right, positive
// tilt up), p_C = R_BC^T (p_W - centre), u = cx + (f/delta) x/z, v = cy + (f/delta) y/z.
Eigen::Vector2d project(const Eigen::Vector3d& p_W, const Eigen::Vector3d& centre, double pan, double tilt, double f_px,
                        double cx, double cy) {
  const double cp = std::cos(pan), sp = std::sin(pan), ct = std::cos(tilt), st = std::sin(tilt);
  Eigen::Matrix3d ry, rx;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rx << 1, 0, 0, 0, ct, -st, 0, st, ct;
  const Eigen::Vector3d p_C = (ry * rx).transpose() * (p_W - centre);
  return {cx + f_px * p_C.x() / p_C.z(), cy + f_px * p_C.y() / p_C.z()};
}

TEST(Oike2007Run, ShippedConfigsLoad) {
  for (const char* name : {"oike2007_sim.yaml", "oike2007.yaml"}) {
    EXPECT_NO_THROW(load_loop_run(kHw + name)) << name;
  }
}

// The shipped simulated-hardware config, on a copy of pendulum.yaml rendered without motion blur
// and defocus (with them, two 640 x 480 renders per frame period do not keep up on a small
// loaded machine: frames two to nine periods old), run for 2 s on `clock` into `dir`. Scene,
// cameras, tracker and gains are the files'.
void run_simulated(const std::filesystem::path& dir, hw::RunClock clock) {
  std::string world = testing::read_text(kSrc + "/configs/oike2007/pendulum.yaml");
  world = std::regex_replace(world, std::regex("render:\\n(  quality: [^\\n]*\\n)?  max_subsamples: 8\\n  subsample_pixels: 2.0\\n"),
                             "render:\n  max_subsamples: 1\n  motion_blur: false\n  defocus: false\n");
  ASSERT_NE(world.find("motion_blur: false"), std::string::npos);
  std::ofstream(dir / "pendulum.yaml") << world;
  // A 5 s loop watchdog instead of the config's 0.5 s: under a sanitizer or a parallel ctest a
  // single cycle can stall past 0.5 s, and this test is about the run, not the machine.
  std::string text =
      std::regex_replace(shipped("oike2007_sim.yaml"), std::regex(kSrc + "/configs/oike2007/pendulum.yaml"), (dir / "pendulum.yaml").string());
  text = std::regex_replace(text, std::regex("timeout: 0\\.5 "), "timeout: 5.0 ");
  ASSERT_NE(text.find("timeout: 5.0"), std::string::npos);
  // Likewise 1 s instead of the driver's 100 ms for a PTU reply on the wall clock: on a loaded
  // 2-core machine the simulator's thread can be descheduled that long, and a
  // resynchronisation that misses too is a lost link (seen under ctest -j2 beside the
  // renderers). In lockstep the run gives devsim units its settle timeout (hw::driver_defaults).
  if (clock == hw::RunClock::kWall) {
    text = std::regex_replace(text, std::regex("devsim\\+ptu:\\?accel=10\""), "devsim+ptu:?accel=10&timeout_ms=1000\"");
    ASSERT_NE(text.find("timeout_ms=1000"), std::string::npos);
  }
  const auto run = load_loop_run(write_config(dir, text).string(), clock);
  ASSERT_NO_THROW(run->run(dir, 2.0));
}

// On the wall clock only what does not depend on the machine's load is asserted: the run
// completes with one run.log record per cycle, and before the first command both units point
// at the target's t = 0 position (the start is not timed). How many cycles run in the 2 s, and
// how late their frames are, is the machine's: under a parallel build (load 8 on 2 cores) the
// same run made 4 to 42 cycles of the 60 due (13 of 40 runs below 30, 2026-12-21), and the
// tracking properties of the loop are asserted in lockstep, below, where they are the run's.
TEST(Oike2007Run, WallClockSimulatedRunCompletesAndStartsOnTheTarget) {
  const auto dir = scratch("sim_wall");
  run_simulated(dir, hw::RunClock::kWall);
  if (HasFatalFailure()) return;
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  EXPECT_EQ(summary["stop_reason"], "completed") << summary.dump();
  EXPECT_EQ(summary["run_log_records"].get<long long>(), summary["cycles"].get<long long>());
  EXPECT_EQ(summary["camera_set"]["aligned"], true) << "the shipped align_s applies on the wall clock";
  const auto doc = model::config::ConfigDocument::load_file(kSrc + "/configs/oike2007/pendulum.yaml");
  const auto scene = oike2007::OikeScene::from_yaml(doc.root().child("scene"), 5.0);
  const double f_px = 0.012 / 7.4e-6, cx = 319.5, cy = 239.5;
  const Eigen::Vector3d centre[2] = {{-0.15, 0.0, 0.0}, {0.15, 0.0, 0.0}};
  const auto cols = read_csv(dir / "log.csv");
  ASSERT_GE(cols.at("t").size(), 1u);
  for (int i = 0; i < 2; ++i) {
    const std::string c = i == 0 ? "left" : "right";
    const Eigen::Vector2d start = project(scene.trajectory->at(0.0).p_W, centre[i], cols.at("angle_" + c + "_pan")[0],
                                          cols.at("angle_" + c + "_tilt")[0], f_px, cx, cy);
    EXPECT_LT((start - Eigen::Vector2d(cx, cy)).norm(), 3.0) << c;
  }
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// In lockstep the 2 s run is a function of its config (docs/simulated-hardware.md): every due
// cycle runs with a fresh frame, so the loop's own properties are asserted, against the
// trajectory projected by hand through the logged angles.
TEST(Oike2007Run, SimulatedRunStartsOnTheTargetAndKeepsItInViewThroughTheRelease) {
  const auto dir = scratch("sim");
  run_simulated(dir, hw::RunClock::kLockstep);
  if (HasFatalFailure()) return;
  for (const char* f : {"log.csv", "loop_stats.json", "summary.json", "run.log"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  EXPECT_EQ(summary["stop_reason"], "completed") << summary.dump();
  EXPECT_EQ(summary["run_log_records"].get<long long>(), summary["cycles"].get<long long>());
  ASSERT_TRUE(summary.contains("ground_truth")) << summary.dump();
  const double held = summary["ground_truth"]["held_s"].get<double>();
  // Held for the whole run (the world's truth: the doll in both images at every frame).
  EXPECT_EQ(summary["ground_truth"]["kept_in_view"], true) << summary.dump();
  EXPECT_NEAR(held, 2.0, 1.0 / 30.0 + 1e-9) << summary.dump();
  EXPECT_EQ(nlohmann::json::parse(testing::read_text(dir / "loop_stats.json"))["device_errors"], 0);
  EXPECT_EQ(summary["camera_set"]["reads_with_stale_frames"], 0) << "every frame fresh in lockstep";
  // The shipped camera_set.align_s is for the wall clock: in lockstep every frame read is the
  // one due at the cycle's own instant, 0 s old.
  EXPECT_EQ(summary["camera_set"]["align_s"], 0.015);
  EXPECT_EQ(summary["camera_set"]["aligned"], false);
  for (const char* side : {"left", "right"}) {
    EXPECT_EQ(summary["camera_set"]["frame_age_s"][side]["max"].get<double>(), 0.0) << side;
  }

  // The ground truth: the pendulum of configs/oike2007/pendulum.yaml at the logged scene time.
  // Values by hand from that file: baseline 0.30 m, f0 = 12 mm, pitch 7.4 um, 640 x 480.
  const auto doc = model::config::ConfigDocument::load_file(kSrc + "/configs/oike2007/pendulum.yaml");
  const auto scene = oike2007::OikeScene::from_yaml(doc.root().child("scene"), 5.0);
  const double f_px = 0.012 / 7.4e-6, cx = 319.5, cy = 239.5;
  const Eigen::Vector3d centre[2] = {{-0.15, 0.0, 0.0}, {0.15, 0.0, 0.0}};
  const char* side[2] = {"left", "right"};

  const auto cols = read_csv(dir / "log.csv");
  const size_t n = cols.at("t").size();
  ASSERT_EQ(n, 60u) << "2 s at 30 Hz: in lockstep every due cycle runs";
  for (size_t k = 0; k < n; ++k) {
    const double s = cols.at("scene_time")[k];
    ASSERT_TRUE(std::isfinite(s));
    const double t = cols.at("t")[k];
    for (int i = 0; i < 2; ++i) {
      const std::string c = side[i];
      const double pan = cols.at("angle_" + c + "_pan")[k], tilt = cols.at("angle_" + c + "_tilt")[k];
      if (k == 0) {
        // The run pointed the unit at the target's t = 0 position: through the first angles
        // read, it projects onto the image centre (to the PTU's resolution, 185 arc-seconds:
        // 1.5 px per position at f0 / delta = 1622 px).
        const Eigen::Vector2d start = project(scene.trajectory->at(0.0).p_W, centre[i], pan, tilt, f_px, cx, cy);
        EXPECT_LT((start - Eigen::Vector2d(cx, cy)).norm(), 3.0) << c;
        // The run's own ground truth (truth_* columns: the world's target through the units'
        // true angles) agrees with this hand projection while the units are still at rest.
        const Eigen::Vector2d logged(cols.at("truth_" + c + "_u")[k], cols.at("truth_" + c + "_v")[k]);
        const Eigen::Vector2d hand = project(scene.trajectory->at(s).p_W, centre[i], pan, tilt, f_px, cx, cy);
        EXPECT_LT((logged - hand).norm(), 3.0) << c << ": logged " << logged.transpose() << ", by hand " << hand.transpose();
      }
      {
        // Through the release and the swing the units keep the doll's centre in both images.
        const Eigen::Vector2d truth = project(scene.trajectory->at(s).p_W, centre[i], pan, tilt, f_px, cx, cy);
        EXPECT_TRUE(truth.x() > 0 && truth.x() < 640 && truth.y() > 0 && truth.y() < 480)
            << c << " t " << t << ": " << truth.transpose();
      }
      {
        // The trackers start on the target and stay on it: their centre is within 53 px of the
        // target's projection at the instant the frame depicts (scene time minus the frame's
        // age), i.e. on the doll (its box is 57 x 107 px at 4.1 m), through the unit's angles at
        // that instant (linear between the logged reads; before the first read the unit was at
        // rest).
        const double age = cols.at("frame_age_" + c + "_s")[k];
        const double s_frame = std::max(0.0, s - age);
        auto angle_at = [&](const std::string& axis, double when) {
          const auto& ts = cols.at("t");
          const auto& q = cols.at("angle_" + c + "_" + axis);
          if (when <= ts[0]) return q[0];
          size_t j = 1;
          while (j < k + 1 && ts[j] < when) ++j;
          if (j > k) return q[k];
          return q[j - 1] + (q[j] - q[j - 1]) * (when - ts[j - 1]) / (ts[j] - ts[j - 1]);
        };
        const Eigen::Vector2d truth = project(scene.trajectory->at(s_frame).p_W, centre[i], angle_at("pan", t - age),
                                              angle_at("tilt", t - age), f_px, cx, cy);
        const Eigen::Vector2d tracked(cols.at("centre_" + c + "_u")[k], cols.at("centre_" + c + "_v")[k]);
        // 53 px: half the doll's box height, i.e. on the doll.
        EXPECT_LT((tracked - truth).norm(), 53.0) << c << " cycle " << k;
      }
    }
  }
  if (!HasFailure()) std::filesystem::remove_all(dir);  // kept for inspection otherwise
}

TEST(Oike2007Run, MissingCameraFileIsNamedAndNothingMoves) {
  const auto dir = scratch("missing_camera");
  const std::string text = std::regex_replace(shipped("oike2007_sim.yaml"), std::regex("uri: \"sim:left\""),
                                              "uri: \"file:/nonexistent/saccade_left.avi\"");
  const auto run = load_loop_run(write_config(dir, text).string());
  try {
    run->run(dir, 0.5);
    FAIL() << "must throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("camera 'left' (file:/nonexistent/saccade_left.avi)"), std::string::npos) << m;
    EXPECT_NE(m.find("not found"), std::string::npos) << m;
    EXPECT_NE(m.find("nothing was moved"), std::string::npos) << m;
  }
  // No cycle ran, so no command was written: the logs are opened only once every device is active.
  EXPECT_FALSE(std::filesystem::exists(dir / "log.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.log"));
  std::filesystem::remove_all(dir);
}

TEST(Oike2007Run, MissingPtuPortIsNamedAndNothingMoves) {
  const auto dir = scratch("missing_ptu");
  // Cameras that open: two short 640 x 480 MJPG clips.
  for (const char* c : {"left", "right"}) {
    cv::VideoWriter w((dir / (std::string(c) + ".avi")).string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                      cv::Size(640, 480));
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 5; ++k) w.write(cv::Mat(480, 640, CV_8UC3, cv::Scalar(40 * k, 80, 120)));
  }
  std::string text = shipped("oike2007.yaml");
  text = std::regex_replace(text, std::regex("v4l2:/dev/video0\\?width=640&height=480&fps=30"), "file:" + (dir / "left.avi").string());
  text = std::regex_replace(text, std::regex("v4l2:/dev/video2\\?width=640&height=480&fps=30"), "file:" + (dir / "right.avi").string());
  text = std::regex_replace(text, std::regex("ptu:/dev/ttyUSB0\\?baud=38400"), "devsim+ptu:");
  text = std::regex_replace(text, std::regex("ptu:/dev/ttyUSB1"), "ptu:/dev/saccade_no_such_tty");
  text = std::regex_replace(text, std::regex("  realtime:\\n    fifo_priority: 80\\n    lock_memory: true\\n"), "");
  const auto run = load_loop_run(write_config(dir, text).string());
  try {
    run->run(dir, 0.5);
    FAIL() << "must throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ptu_right"), std::string::npos) << m;
    EXPECT_NE(m.find("/dev/saccade_no_such_tty"), std::string::npos) << m;
    EXPECT_NE(m.find("nothing was moved"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "log.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.log"));
  std::filesystem::remove_all(dir);
}

TEST(Oike2007Run, ConfigErrorsNameTheKeyAndFile) {
  const auto dir = scratch("bad");
  auto expect_key = [&](const std::string& text, const std::string& key, const std::string& part) {
    const auto path = write_config(dir, text);
    try {
      (void)load_loop_run(path.string());
      ADD_FAILURE() << "must throw for " << key;
    } catch (const model::config::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(": " + key + ": "), std::string::npos) << m;
      EXPECT_NE(m.find(path.string()), std::string::npos) << m;
      EXPECT_NE(m.find(part), std::string::npos) << m;
    }
  };
  const std::string hw = shipped("oike2007.yaml");
  const std::string sim = shipped("oike2007_sim.yaml");
  expect_key(std::regex_replace(hw, std::regex("initial_boxes:[^\\n]*\\n  left: [^\\n]*\\n  right: [^\\n]*\\n"), ""), "initial_boxes",
             "is required without a `world:` section");
  expect_key(std::regex_replace(hw, std::regex("right: \\[290, 185, 60, 110\\]"), "right: [600, 185, 60, 110]"),
             "initial_boxes.right", "inside the 640 x 480 image");
  expect_key(std::regex_replace(sim, std::regex("method: 3"), "method: 4"), "method", "1, 2 or 3");
  expect_key(std::regex_replace(sim, std::regex("period: 0.03333333333333333"), "period: 0.01"), "loop.period",
             "frame period");
  expect_key(std::regex_replace(sim, std::regex("left: \"devsim\\+ptu:\\?accel=10\""), "left: \"devsim+ptu:?mode=position\""),
             "pan_tilt.left", "velocity-mode unit");
  expect_key(std::regex_replace(sim, std::regex("right: \"devsim\\+ptu:\\?accel=10\""), "right: \"ptu:/dev/ttyUSB1\""), "pan_tilt.right",
             "simulated unit");
  expect_key(std::regex_replace(sim, std::regex("accel=10"), "accel=-1"), "pan_tilt.left", "'accel' must be a positive number");
  expect_key(std::regex_replace(sim, std::regex("name: right, uri"), "name: middle, uri"), "cameras", "exactly left and right");
  // camera_set.align_s lies in [0, the loop period 1/30 s).
  expect_key(std::regex_replace(sim, std::regex("align_s: 0.015"), "align_s: -0.001"), "camera_set.align_s", "must be in [0, 0.0333");
  expect_key(std::regex_replace(sim, std::regex("align_s: 0.015"), "align_s: 0.03333333333333333"), "camera_set.align_s",
             "must be below the loop period 0.0333333 s");
  // A fraction of a nanosecond below the period is the period in the loop's whole nanoseconds.
  expect_key(std::regex_replace(sim, std::regex("align_s: 0.015"), "align_s: 0.0333333333"), "camera_set.align_s",
             "must be below the loop period 0.0333333 s");
  std::filesystem::remove_all(dir);
}

// Every input of the controller blocks, as "block.input <- source": a controller block's
// "block.port", or "boundary" for whatever the diagram's boundary feeds in.
std::set<std::string> controller_wiring(const model::Diagram& d, const std::set<std::string>& controller) {
  std::set<std::string> edges;
  for (int b = 0; b < d.num_blocks(); ++b) {
    if (!controller.count(d.block_name(b))) continue;
    for (int k = 0; k < d.block(b).num_inputs(); ++k) {
      const auto& src = d.source(b, k);
      std::string from = "boundary";
      if (src.exported_input < 0) {
        const std::string name = d.output_name(src.output);
        if (controller.count(name.substr(0, name.find('.')))) from = name;
      }
      edges.insert(d.block_name(b) + "." + d.block(b).input_ports()[static_cast<size_t>(k)].name + " <- " + from);
    }
  }
  return edges;
}

TEST(Oike2007Run, SimulatedAndHardwareDiagramsShareTheControllerWiring) {
  const auto doc = model::config::ConfigDocument::load_file(kSrc + "/configs/oike2007/pendulum.yaml");
  const auto config = oike2007::OikeSystemConfig::from_yaml(doc.root());
  const auto scene = oike2007::OikeScene::from_yaml(doc.root().child("scene"), 1.0);
  const auto sim = oike2007::build_oike_diagram(config, scene, estimation::kmeans::CouplingMethod::kRelativeReliability).diagram;
  const auto hw = load_loop_run(kHw + "oike2007_sim.yaml")->diagram();

  const std::set<std::string> controller = {"tracker",       "angle_left",    "angle_right",    "pid_left_pan", "pid_left_tilt",
                                            "pid_right_pan", "pid_right_tilt", "mux_left",       "mux_right",
                                            "zf_left",       "zf_right",      "lost_target_left", "lost_target_right"};
  // The controller of Oike et al. Fig. 6 / Sec. 5, by hand: the tracker's centre -> pixel to
  // angle -> both axes' PIDs -> the mux; frames, angles, rates and focal lengths from outside.
  std::set<std::string> expected;
  for (const std::string s : {"left", "right"}) {
    for (const char* in : {"frame_", "angles_", "focal_length_"}) expected.insert("tracker." + std::string(in) + s + " <- boundary");
    expected.insert("angle_" + s + ".centre <- tracker.centre_" + s);
    expected.insert("angle_" + s + ".focal_length <- boundary");
    for (const std::string a : {"pan", "tilt"}) {
      expected.insert("pid_" + s + "_" + a + ".s <- angle_" + s + ".s");
      expected.insert("pid_" + s + "_" + a + ".v_cam <- boundary");
    }
    expected.insert("mux_" + s + ".a <- pid_" + s + "_pan.v_u");
    expected.insert("mux_" + s + ".b <- pid_" + s + "_tilt.v_u");
    expected.insert("zf_" + s + ".distance <- tracker.distance");  // Sec. 5: zoom and focus from the stereo distance
    // The lost-target rule between the mux and the unit (docs/safety.md).
    expected.insert("lost_target_" + s + ".command <- mux_" + s + ".y");
    expected.insert("lost_target_" + s + ".angles <- boundary");
    expected.insert("lost_target_" + s + ".status <- tracker.status");
    expected.insert("lost_target_" + s + ".reliability <- tracker.reliability");
  }
  EXPECT_EQ(controller_wiring(*sim, controller), expected);
  EXPECT_EQ(controller_wiring(*hw, controller), expected);
  for (const auto& name : controller) {
    const model::Block& a = sim->block(sim->block_index(name));
    const model::Block& b = hw->block(hw->block_index(name));
    EXPECT_EQ(typeid(a), typeid(b)) << name;
  }
  // Boundary sources: the PTU plants in simulation, the units' states on hardware. v_cam on
  // both: the unit's mean rate between the frames' exposures (ExposureRate, fed by the exposure
  // angles and the frame stamps), not its rate at the read (docs/oike2007.md, "PID gains").
  EXPECT_EQ(sim->output_name(sim->source(sim->block_index("pid_left_pan"), 1).output), "exposure_rate_left.v_cam");
  EXPECT_EQ(hw->output_name(hw->source(hw->block_index("pid_left_pan"), 1).output), "exposure_rate_left.v_cam");
  EXPECT_EQ(hw->exported_output(hw->exported_output_index("rate_command_right")), hw->output_locator("lost_target_right.command"));
}

}  // namespace
}  // namespace saccade::systems
