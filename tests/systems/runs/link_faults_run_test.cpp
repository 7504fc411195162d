// Link faults through the real PTU driver in a `saccade run` (kind pan_tilt_velocity, lockstep
// clock so the run's slots and the simulator's clock are deterministic): the devsim+ptu: URI's
// fault schedule (hw/devsim/link_fault_schedule.hpp) drops and corrupts replies and cuts the
// link once, at 1 s of world time; the driver resynchronises after each dropped or garbled
// reply, the disconnect is a logged safe stop, and `safety.recovery` restarts the run, which
// then completes. Checked against the simulator's own counts of what it injected (its ground
// truth) and the loop's slot arithmetic: the cycle whose read failed is the only one missing.
// bench/soak.sh runs the same for minutes on the Oike configuration (docs/soak.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "run_test_support.hpp"
#include "systems/runs/loop_run.hpp"

namespace saccade::systems {
namespace {

constexpr double kPeriod = 0.02, kDuration = 2.0;

std::string config_text(const std::string& uri, long max_restarts) {
  std::ostringstream s;
  s << "run: pan_tilt_velocity\n"
    << "duration_s: " << kDuration << "\n"
    << "device: \"" << uri << "\"\n"
    << "status_line: false\n"
    << "loop:\n  period: " << kPeriod << "\n  watchdog:\n    timeout: 0.5\n"
    << "pattern:\n  shape: sine\n  amplitude_rad: [0.1, 0.05]\n  frequency_hz: [0.5, 0.5]\n"
    << "safety:\n  stale_timeout_s: 0.5\n"
    << "  recovery: {max_restarts: " << max_restarts << ", retry_period_s: 0.05, max_wait_s: 60}\n"
    << "  pan: {min_rad: -1, max_rad: 1, max_velocity_rad_s: 1.0, max_acceleration_rad_s2: 10}\n"
    << "  tilt: {min_rad: -0.5, max_rad: 0.5, max_velocity_rad_s: 1.0, max_acceleration_rad_s2: 10}\n";
  return s.str();
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(LinkFaultsRun, DropsCorruptionsAndADisconnectEndInRecoveryThroughTheRealDriver) {
  const auto dir = testing::scratch_dir("link_faults_run");
  // One drop and one corruption in every 80 replies (4 replies a cycle: ~5 of each in the run),
  // the link cut at t = 1 s and back 0.2 s of wall time later.
  const std::string uri =
      "devsim+ptu:?accel=10&drop_every=80&corrupt_every=80&disconnect_every_s=1.0&reconnect_after_s=0.2&fault_seed=3";
  // One restart allowed: a drop or corruption the driver failed to ride out would be a second
  // link-loss safe stop, which then ends the run.
  std::ofstream(dir / "faults.yaml") << config_text(uri, 1);
  const auto run = load_loop_run((dir / "faults.yaml").string(), hw::RunClock::kLockstep);
  run->run(dir, kDuration);  // throws if a safe stop stands at the end

  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("stop_reason"), "completed");
  const auto& links = summary.at("links").at("pan_tilt");
  const auto& injected = links.at("injected");
  const auto& driver = links.at("driver");
  const long drops = injected.at("drops"), corrupts = injected.at("corrupts");
  EXPECT_GE(drops, 1);
  EXPECT_GE(corrupts, 1);
  EXPECT_EQ(injected.at("disconnects"), 1);
  EXPECT_EQ(injected.at("reconnects"), 1) << "the port came back";
  // Every dropped or garbled reply cost its exchange one timeout (more only if the loaded
  // machine made a reply late), and the driver resynchronised (probe answered) afterwards.
  EXPECT_GE(driver.at("timeouts").get<long>(), drops + corrupts);
  EXPECT_GE(driver.at("noise_lines").get<long>(), corrupts) << "a corrupted reply marker makes the line noise";
  EXPECT_GE(driver.at("resyncs").get<long>(), 1);

  // The disconnect: one logged safe stop naming the unit and the lost link, one restart.
  const auto& recovery = summary.at("supervisor").at("recovery");
  EXPECT_EQ(recovery.at("safe_stops"), 1);
  EXPECT_EQ(recovery.at("restarts"), 1);
  const auto& event = recovery.at("events").at(0);
  EXPECT_EQ(event.at("device"), "pan_tilt");
  EXPECT_NE(event.at("message").get<std::string>().find("link lost"), std::string::npos) << event;
  EXPECT_TRUE(event.at("restarted").get<bool>());
  EXPECT_GE(event.at("t").get<double>(), 1.0 - 1e-9) << "not before the scheduled instant";
  EXPECT_LE(event.at("t").get<double>(), 1.0 + 2 * kPeriod);
  EXPECT_EQ(summary.at("supervisor").at("state"), "ok") << "the restart reset the latched fault";

  // Slots 0..99; the one whose read found the link cut ran no cycle; the loop resumed at the
  // next slot on the same time base (lockstep: the world did not move meanwhile).
  const long long slots = std::llround(kDuration / kPeriod);
  EXPECT_EQ(summary.at("cycles").get<long long>(), slots - 1);
  EXPECT_EQ(summary.at("run_log_records").get<long long>(), slots - 1);
  // log.csv: t first, angle_pan sixth (its last column is text: read_csv_columns does not apply).
  std::vector<double> t, pan;
  {
    std::ifstream in(dir / "log.csv");
    std::string line;
    std::getline(in, line);
    ASSERT_EQ(line.rfind("t,request_pan,request_tilt,command_pan,command_tilt,angle_pan,", 0), 0u) << line;
    while (std::getline(in, line)) {
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream f(line);
      double v[6];
      for (double& x : v) f >> x;
      t.push_back(v[0]);
      pan.push_back(v[5]);
    }
  }
  ASSERT_EQ(t.size(), static_cast<size_t>(slots - 1));
  int gaps = 0;
  double gap_at = 0.0;
  for (size_t k = 1; k < t.size(); ++k) {
    const double step = t[k] - t[k - 1];
    if (step > 1.5 * kPeriod) {
      ++gaps;
      gap_at = t[k - 1];
      EXPECT_NEAR(step, 2 * kPeriod, 1e-6) << "one slot missing at t = " << t[k - 1];
    } else {
      EXPECT_NEAR(step, kPeriod, 1e-6) << "t = " << t[k];
    }
  }
  EXPECT_EQ(gaps, 1);
  EXPECT_NEAR(gap_at + kPeriod, event.at("t").get<double>(), 1e-6) << "the missing slot is the safe stop's";
  // After the restart the unit follows the pattern again: its measured pan moves.
  double moved_after = 0.0;
  for (size_t k = 0; k + 1 < t.size(); ++k) {
    if (t[k] > gap_at + 0.2) moved_after = std::max(moved_after, std::abs(pan[k + 1] - pan[k]));
  }
  EXPECT_GT(moved_after, 0.0) << "the unit moves after the restart";
  std::filesystem::remove_all(dir);
}

TEST(LinkFaultsRun, WithoutRecoveryADisconnectIsASafeStopThatStands) {
  const auto dir = testing::scratch_dir("link_faults_no_recovery");
  std::ofstream(dir / "cut.yaml") << config_text("devsim+ptu:?disconnect_every_s=0.5&reconnect_after_s=0.2", 0);
  const auto run = load_loop_run((dir / "cut.yaml").string(), hw::RunClock::kLockstep);
  try {
    run->run(dir, kDuration);
    FAIL() << "must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("link lost"), std::string::npos) << e.what();
  }
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary.at("stop_reason"), "device fault");
  EXPECT_EQ(summary.at("supervisor").at("state"), "FAULT (latched)");
  EXPECT_EQ(summary.at("supervisor").at("recovery").at("safe_stops"), 0);
  EXPECT_EQ(summary.at("links").at("pan_tilt").at("injected").at("disconnects"), 1);
  std::filesystem::remove_all(dir);
}

TEST(LinkFaultsRun, BadFaultKeysAreNamedInTheUriError) {
  const auto dir = testing::scratch_dir("link_faults_bad_keys");
  for (const auto& [query, expected] : std::vector<std::pair<std::string, std::string>>{
           {"drop_every=1", "'drop_every' must be 0 (off) or >= 2"},
           {"corrupt_every=-3", "'corrupt_every' must be a whole number in [0, 100000000], got -3"},
           {"disconnect_every_s=nan", "'disconnect_every_s' must be a number of seconds in [0, 86400]"},
           {"reconnect_after_s=0", "'reconnect_after_s' must be a number of seconds in (0, 86400]"},
           {"drop_every=ten", "'drop_every'"}}) {
    std::ofstream(dir / "bad.yaml") << config_text("devsim+ptu:?" + query, 0);
    try {
      (void)load_loop_run((dir / "bad.yaml").string(), hw::RunClock::kLockstep);
      ADD_FAILURE() << query << " was accepted";
    } catch (const std::exception& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad.yaml: device: device URI 'devsim+ptu:?" + query + "': "), std::string::npos) << m;
      EXPECT_NE(m.find(expected), std::string::npos) << m;
    }
  }
  // The recovery policy's keys too, with the file and dotted key.
  std::ofstream(dir / "bad.yaml") << config_text("devsim+ptu:", -1);
  try {
    (void)load_loop_run((dir / "bad.yaml").string(), hw::RunClock::kLockstep);
    ADD_FAILURE() << "max_restarts -1 was accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml: safety.recovery.max_restarts: must be in [0, 1e+06], got -1"), std::string::npos) << m;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
