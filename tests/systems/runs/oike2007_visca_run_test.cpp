// `saccade run` kind oike2007 against two simulated VISCA cameras (configs/hw/
// oike2007_visca_sim.yaml): the whole Oike system with zoom and focus driven through the real
// VISCA driver path, in lockstep (and once on the wall clock). The assertions are Fig. 12's,
// with numbers from the scene by hand: the ball moves away from 2 m at 1.2 m/s, so without zoom
// control (left) its image shrinks as 2 m / distance; with zoom control (right) it keeps its
// size; the right camera's focus control cancels the initial defocus (the lens starts in focus
// at 8 m).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>

#include "model/config/yaml_config.hpp"
#include "systems/runs/loop_run.hpp"
#include "run_test_support.hpp"

namespace saccade::systems {
namespace {

const std::string kSrc = std::string(SACCADE_SOURCE_DIR);

TEST(Oike2007ViscaRun, ShippedConfigsLoad) {
  for (const char* name : {"oike2007_visca_sim.yaml", "oike2007_visca.yaml"}) {
    EXPECT_NO_THROW(load_loop_run(kSrc + "/configs/hw/" + name)) << name;
  }
}

// configs/hw/oike2007_visca_sim.yaml as shipped (its scene configs/oike2007/zoom_focus.yaml at
// 640 x 480 with the shipped rendering: lockstep waits for every frame, however long it takes),
// written to `dir`, on the pty (`ip` false) or VISCA over IP. On the wall clock the watchdog and
// the reply timeouts are made generous: a loaded machine must not turn into a fault there.
std::filesystem::path visca_sim_config(const std::filesystem::path& dir, bool ip, hw::RunClock clock) {
  std::string text = testing::shipped_hw_config("oike2007_visca_sim.yaml");
  if (clock == hw::RunClock::kWall) {
    text = std::regex_replace(text, std::regex("timeout: 0\\.5\n"), "timeout: 5.0\n");
    text = std::regex_replace(text, std::regex("timeout_ms=500"), "timeout_ms=2000");
    EXPECT_EQ(text.find("timeout_ms=500"), std::string::npos);
    // And the stalled-axis rule's window 5 s instead of its default 0.5 s: under a parallel
    // build the left unit was once taken for stalled (moved < 12.5 mrad in 0.5 s of commands;
    // issue 16, not diagnosed: late or dropped VISCA drive commands under load?).
    text = std::regex_replace(text, std::regex("  stale_timeout_s: 0\\.5\n"), "  stale_timeout_s: 0.5\n  stall_time_s: 5.0\n");
    EXPECT_NE(text.find("stall_time_s: 5.0"), std::string::npos);
  }
  if (ip) text = std::regex_replace(text, std::regex("devsim\\+visca:"), "devsim+visca-ip:");
  EXPECT_EQ(text.find("devsim+visca:") == std::string::npos, ip);
  const auto path = dir / "run.yaml";
  std::ofstream(path) << text;
  return path;
}

// Runs the config of visca_sim_config for `seconds` on `clock` into `dir` and returns summary.json.
nlohmann::json run_visca_sim(const std::filesystem::path& dir, hw::RunClock clock, bool ip = false, double seconds = 2.0) {
  const auto run = load_loop_run(visca_sim_config(dir, ip, clock).string(), clock);
  EXPECT_NO_THROW(run->run(dir, seconds));
  const auto summary = nlohmann::json::parse(testing::read_text(dir / "summary.json"));
  EXPECT_EQ(summary["stop_reason"], "completed") << summary.dump();
  EXPECT_EQ(summary["clock"], std::string(to_string(clock)));
  return summary;
}

// Lockstep runs simulated devices only: a real lens is refused when the config is read, naming
// the key and the device (the pan-tilt units and cameras stay simulated).
TEST(Oike2007ViscaRun, LockstepRefusesARealZoomFocusUnit) {
  const auto dir = testing::scratch_dir("oike2007_visca_refused");
  std::string text = std::regex_replace(testing::shipped_hw_config("oike2007_visca_sim.yaml"),
                                        std::regex("(zoom_focus:[^\\n]*\\n  left: [^\\n]*\\n  right: )\"[^\"]*\""),
                                        "$1\"visca-ip:192.0.2.1:52381\"");
  ASSERT_NE(text.find("right: \"visca-ip:192.0.2.1:52381\""), std::string::npos);
  std::ofstream(dir / "run.yaml") << text;
  std::string what;
  try {
    (void)load_loop_run((dir / "run.yaml").string(), hw::RunClock::kLockstep);
  } catch (const model::config::ConfigError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("run.yaml"), std::string::npos) << what;
  EXPECT_NE(what.find("zoom_focus.right"), std::string::npos) << what;
  EXPECT_NE(what.find("names the real device 'visca-ip:192.0.2.1:52381'"), std::string::npos) << what;
  EXPECT_NO_THROW((void)load_loop_run((dir / "run.yaml").string(), hw::RunClock::kWall));
  std::filesystem::remove_all(dir);
}

// Lockstep: the cameras' motion models move on the world clock, so the run is a function of its
// config. The assertions use numbers from the scene by hand: the ball moves away from 2 m at
// 1.2 m/s (2 m -> 4.4 m in 2 s).
TEST(Oike2007ViscaRun, SimulatedCamerasDriveTheirLensesThroughTheDriver) {
  const auto dir = testing::scratch_dir("oike2007_visca_lenses");
  const auto f = run_visca_sim(dir, hw::RunClock::kLockstep);
  ASSERT_TRUE(f.contains("size_px")) << f.dump();
  const auto& lens = f["lens_truth"];
  const double d0 = lens["distance_m"]["left"]["first"].get<double>(), d1 = lens["distance_m"]["left"]["last"].get<double>();
  // 1.2 m/s over the 59 cycle periods between the first and the last cycle, and the ball's
  // 0.1 m/s sideways drift (|(0.1, 0, 1.2)| = 1.204 m/s); the distance is from the camera's
  // optical centre, 0.15 m to the side of the line the ball starts on.
  EXPECT_NEAR(d1 - d0, 1.204 * 59.0 / 30.0, 0.05) << "the ball moved away";
  // Left, no zoom control: the lens holds 12 mm (the controller's f_ref through the host's
  // identified map and the camera's zoom counts), so the ball's size goes as 1 / distance.
  EXPECT_NEAR(lens["focal_length_m"]["left"]["last"].get<double>(), 0.012, 0.012 * 2e-3);
  const double left_ratio = f["size_px"]["left"]["last"].get<double>() / f["size_px"]["left"]["first"].get<double>();
  EXPECT_NEAR(left_ratio, d0 / d1, 0.02);
  // Right, zoom control: to keep the ball's size the focal length must grow with the distance,
  // f_last / f_first = d1 / d0 (about 2.2); the commands reached the lens if it moved at least
  // half of that.
  const double right_zoom = lens["focal_length_m"]["right"]["last"].get<double>() / lens["focal_length_m"]["right"]["first"].get<double>();
  EXPECT_GT(right_zoom, 1.0 + 0.5 * (d1 / d0 - 1.0)) << lens.dump();
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// Fig. 12's claims on the right camera: the size kept, the defocus cancelled.
TEST(Oike2007ViscaRun, SimulatedCamerasZoomAndFocusAsInFig12) {
  const auto dir = testing::scratch_dir("oike2007_visca_fig12");
  const auto f = run_visca_sim(dir, hw::RunClock::kLockstep);
  ASSERT_TRUE(f.contains("size_px")) << f.dump();
  // Right, zoom control: the size stays within 15 % of the first frame's.
  const double right_ratio = f["size_px"]["right"]["last"].get<double>() / f["size_px"]["right"]["first"].get<double>();
  EXPECT_NEAR(right_ratio, 1.0, 0.15) << f.dump();
  // Right, focus control: the blur circle at the ball ends a third of its first value or less.
  EXPECT_LT(f["blur_px"]["right"]["last"].get<double>(), f["blur_px"]["right"]["first"].get<double>() / 3.0) << f.dump();
  // Left, neither: the lens stays in focus at 8 m, so the ball, moving from 2 m towards it,
  // blurs less as it goes but never sharpens as much as the right camera's.
  EXPECT_GT(f["blur_px"]["left"]["last"].get<double>(), f["blur_px"]["right"]["last"].get<double>()) << f.dump();
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// The same lockstep run twice writes the same log.csv, log_fig12.csv and summary figures; and
// VISCA over IP drives the cameras exactly as RS-232 framing does (the same commands reach the
// same motion models at the same world instants).
TEST(Oike2007ViscaRun, LockstepRunIsAFunctionOfItsConfigOnBothTransports) {
  const auto dir = testing::scratch_dir("oike2007_visca_lockstep");
  std::map<std::string, nlohmann::json> summary;
  for (const char* out : {"pty_a", "pty_b", "ip"}) {
    std::filesystem::create_directories(dir / out);
    summary[out] = run_visca_sim(dir / out, hw::RunClock::kLockstep, std::string(out) == "ip", 1.0);
  }
  for (const char* file : {"log.csv", "log_fig12.csv"}) {
    const std::string a = testing::read_text(dir / "pty_a" / file);
    ASSERT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, testing::read_text(dir / "pty_b" / file)) << file;
    EXPECT_EQ(a, testing::read_text(dir / "ip" / file)) << file << ": VISCA over IP";
  }
  EXPECT_EQ(summary["pty_a"]["cycles"], 30);
  for (const char* key : {"size_px", "blur_px", "lens_truth", "ground_truth", "table1", "table2", "central_third_fraction", "camera_set"}) {
    ASSERT_TRUE(summary["pty_a"].contains(key)) << key;
    EXPECT_EQ(summary["pty_a"][key], summary["pty_b"][key]) << key;
    EXPECT_EQ(summary["pty_a"][key], summary["ip"][key]) << key << ": VISCA over IP";
  }
  EXPECT_EQ(summary["pty_a"]["camera_set"]["reads_with_stale_frames"], 0) << "every frame fresh in lockstep";
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// The wall clock still runs the VISCA system end to end. Only what does not depend on the
// machine's load is asserted: the run completes, it writes Fig. 12's measures under the keys the
// lockstep run (and simulate) writes, and the left lens (no zoom control) holds 12 mm. (The
// values themselves depend on the load: docs/oike-hardware-run.md, "Wall clock".)
TEST(Oike2007ViscaRun, WallClockRunCompletes) {
  const auto dir = testing::scratch_dir("oike2007_visca_wall");
  const auto f = run_visca_sim(dir, hw::RunClock::kWall, false, 1.0);
  ASSERT_TRUE(f.contains("lens_truth")) << f.dump();
  EXPECT_NEAR(f["lens_truth"]["focal_length_m"]["left"]["last"].get<double>(), 0.012, 0.012 * 2e-3);
  for (const char* measure : {"size_px", "blur_px"}) {
    for (const char* side : {"left", "right"}) {
      for (const char* stat : {"first", "last", "min", "max"}) {
        EXPECT_TRUE(f[measure][side][stat].is_number()) << measure << "." << side << "." << stat << " in " << f.dump();
      }
    }
  }
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
