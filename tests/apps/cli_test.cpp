// End-to-end tests of the `saccade` command line: bad configs give a non-zero exit and a
// message naming the file and the key; --help works on every subcommand.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_runner.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include "tests/support/scratch_dir.hpp"

namespace {

using ::testing::HasSubstr;

using saccade::apps::testing::CommandResult;
using saccade::apps::testing::run;

std::string write_config(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = saccade::test_support::scratch_root() / "saccade_cli_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

// A valid step config with the axis inline (so the test does not depend on relative paths).
std::string step_config(const std::string& replace_from = "", const std::string& replace_to = "") {
  std::string text = R"(experiment: step_response
duration_s: 0.02
record_period_s: 0.001
axis:
  resistance: 4.0
servo:
  pid:
    kp: 200.0
    kd: 0.6
reference:
  initial_rad: 0.0
  final_rad: 0.1
  step_time_s: 0.0
)";
  if (!replace_from.empty()) {
    const auto at = text.find(replace_from);
    EXPECT_NE(at, std::string::npos);
    text.replace(at, replace_from.size(), replace_to);
  }
  return text;
}

TEST(Cli, ValidConfigRunsAndWritesTheSummary) {
  const auto config = write_config("ok.yaml", step_config());
  const auto out = saccade::test_support::scratch_root() / "saccade_cli_ok";
  const CommandResult r = run("simulate " + config + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "log.csv"));
}

TEST(Cli, MissingKeyNamesKeyAndFile) {
  const auto config = write_config("missing.yaml", step_config("  final_rad: 0.1\n", ""));
  const CommandResult r = run("simulate " + config);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr(config + ": reference.final_rad: is missing"));
}

TEST(Cli, WrongTypeNamesKeyAndFile) {
  const auto config = write_config("type.yaml", step_config("duration_s: 0.02", "duration_s: long"));
  const CommandResult r = run("simulate " + config);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr(config + ": duration_s: must be a number, got 'long'"));
}

TEST(Cli, UnknownKeyNamesKeyAndFile) {
  const auto config = write_config("unknown.yaml", step_config("servo:\n", "servo:\n  gain_schedule: on\n"));
  const CommandResult r = run("simulate " + config);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr(config + ": servo.gain_schedule: unknown key"));
}

TEST(Cli, MissingConfigFileIsNamed) {
  const CommandResult r = run("simulate /nonexistent/config.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/config.yaml"));
}

// A wall-clock smoke run of the fixed-rate loop against the simulated motor: only loose
// properties (it ends, writes its files), never timing.
TEST(Cli, RunWritesLogStatsAndSummary) {
  const auto out = saccade::test_support::scratch_root() / "saccade_cli_run";
  const CommandResult r = run("run " + std::string(SACCADE_SOURCE_DIR) + "/configs/run/pan_step_sim.yaml --duration 0.2 --out " +
                              out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* file : {"log.csv", "loop_stats.json", "summary.json", "summary.md"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
}

// The replayed voltage equals the voltage the loop commanded: the servo is deterministic and
// replay feeds it the same angles at the same instants.
// A run that safe-stops keeps what it wrote: the guard trips at once (trip mode, the sine's
// peak rate 0.4 rad x 2 pi 0.2 Hz = 0.50 rad/s at t = 0 against a 0.3 rad/s limit, a simulated
// PTU), `saccade run` fails naming the stop, and the output folder holds run.log, log.csv,
// loop_stats.json and summary.json with the stop reason (the record of what happened).
TEST(Cli, SafeStoppedRunKeepsItsOutputs) {
  const std::string config = write_config("safe_stop.yaml", R"(run: pan_tilt_velocity
duration_s: 1.0
device: "devsim+ptu:?timeout_ms=1000"
status_line: false
loop:
  period: 0.03333333333333333
  watchdog: {timeout: 5.0}
pattern: {shape: sine, amplitude_rad: [0.4, 0.2], frequency_hz: [0.2, 0.3]}
safety:
  limit_action: trip
  stale_timeout_s: 0.5
  pan: {min_rad: -0.5, max_rad: 0.5, max_velocity_rad_s: 0.3, max_acceleration_rad_s2: 100.0}
  tilt: {min_rad: -0.3, max_rad: 0.3, max_velocity_rad_s: 0.3, max_acceleration_rad_s2: 100.0}
)");
  const auto out = saccade::test_support::scratch_root() / "saccade_cli_test" / "safe_stop_out";
  std::filesystem::remove_all(out);
  const CommandResult r = run("run " + config + " --out " + out.string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("safe-stopped (guard)"));
  for (const char* file : {"run.log", "log.csv", "loop_stats.json", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file << "\n" << r.output;
  }
  std::ifstream summary(out / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("\"stop_reason\": \"guard\""));
}

TEST(Cli, ReplayReproducesTheLoggedCommands) {
  const auto out = saccade::test_support::scratch_root() / "saccade_cli_replay";
  const std::string config = std::string(SACCADE_SOURCE_DIR) + "/configs/run/pan_step_sim.yaml";
  // In lockstep: the run is a function of its config, not of the machine's load (on the wall
  // clock under ASan on a loaded machine it once exited 2).
  const CommandResult ran = run("run " + config + " --clock lockstep --duration 0.3 --out " + out.string());
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  const auto replayed = out / "replay.csv";
  const CommandResult r = run("replay " + (out / "run.log").string() + " --config " + config + " --out " + replayed.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto read_csv = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::string header, line;
    std::getline(in, header);
    std::vector<std::string> names;
    std::stringstream hs(header);
    for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      std::vector<double> row;
      for (std::string v; std::getline(ls, v, ',');) row.push_back(std::stod(v));
      rows.push_back(row);
    }
    return std::pair{names, rows};
  };
  const auto [names, rows] = read_csv(replayed);
  const auto voltage = std::find(names.begin(), names.end(), "voltage") - names.begin();
  ASSERT_LT(static_cast<size_t>(voltage), names.size());
  const auto [log_names, log_rows] = read_csv(out / "log.csv");  // t, reference.y, motor.angle, ..., servo.voltage, ...
  const auto logged = std::find(log_names.begin(), log_names.end(), "servo.voltage") - log_names.begin();
  ASSERT_LT(static_cast<size_t>(logged), log_names.size());
  ASSERT_EQ(rows.size(), log_rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_NEAR(rows[k][static_cast<size_t>(voltage)], log_rows[k][static_cast<size_t>(logged)], 1e-6) << k;
  }
}

// --clock lockstep runs simulated devices only: a config naming a real unit is refused before
// anything opens, with exit code 2 and a message naming the file, the key and the device.
TEST(Cli, LockstepRefusesARealDevice) {
  const std::string config = std::string(SACCADE_SOURCE_DIR) + "/configs/hw/ptu_sine.yaml";
  const CommandResult r = run("run " + config + " --clock lockstep --out " +
                              (saccade::test_support::scratch_root() / "saccade_cli_lockstep_refused").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ptu_sine.yaml"));
  EXPECT_THAT(r.output, HasSubstr("device"));
  EXPECT_THAT(r.output, HasSubstr("names the real device 'ptu:/dev/ttyUSB0?baud=38400'"));
  EXPECT_EQ(run("run " + config + " --clock sundial").exit_code, 2) << "an unknown clock is a usage error";
}

// loop_stats.json names the clock the loop ran on.
TEST(Cli, LoopStatsNameTheClock) {
  const std::string config = std::string(SACCADE_SOURCE_DIR) + "/configs/run/pan_step_sim.yaml";
  for (const std::string clock : {"wall", "lockstep"}) {
    const auto out = saccade::test_support::scratch_root() / ("saccade_cli_clock_" + clock);
    ASSERT_EQ(run("run " + config + " --duration 0.05 --clock " + clock + " --out " + out.string()).exit_code, 0);
    std::ifstream in(out / "loop_stats.json");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_THAT(text.str(), HasSubstr("\"clock\": \"" + clock + "\"")) << clock;
  }
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"simulate", "lens", "run", "replay"}) {
    const CommandResult r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_THAT(r.output, HasSubstr("Usage")) << sub;
  }
}

}  // namespace
