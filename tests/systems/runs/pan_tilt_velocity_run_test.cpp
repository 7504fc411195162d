// `saccade run` kind pan_tilt_velocity end to end against the PTU and Dynamixel simulators on
// pseudo-terminals (the configs' URIs pointing at the pty slave), for about a second of wall
// time each. Loose properties only: the run ends and writes its results, every supervised
// command is within v_max, the measured angles stay inside the limits (with a tolerance for the
// unit's lag on a loaded machine), and the unit is halted at the end. Also: the shipped configs
// load, and a bad URI is reported naming the key before anything opens.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "hw/devsim/dynamixel_simulator.hpp"
#include "hw/devsim/ptu_simulator.hpp"
#include "model/config/yaml_config.hpp"
#include "systems/runs/loop_run.hpp"
#include "run_test_support.hpp"

namespace saccade::systems {
namespace {

using namespace std::chrono_literals;
namespace devsim = hw::devsim;

bool eventually(const std::function<bool()>& f, std::chrono::milliseconds bound = 3000ms) {
  const auto until = std::chrono::steady_clock::now() + bound;
  while (std::chrono::steady_clock::now() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return f();
}

std::filesystem::path scratch(const std::string& name) { return testing::scratch_dir(name); }

std::string config_text(const std::string& uri, double period, double pan_limit, double tilt_limit, double v_max, double a_max,
                        double amplitude, double frequency, const std::string& action = "clamp") {
  std::ostringstream s;
  s << "run: pan_tilt_velocity\n"
    << "duration_s: 1.0\n"
    << "device: \"" << uri << "\"\n"
    << "loop:\n  period: " << period << "\n  watchdog:\n    timeout: 0.5\n"
    << "pattern:\n  shape: sine\n  amplitude_rad: [" << amplitude << ", " << amplitude << "]\n"
    << "  frequency_hz: [" << frequency << ", " << frequency << "]\n"
    << "safety:\n  limit_action: " << action << "\n  stale_timeout_s: 0.5\n"
    << "  pan: {min_rad: " << -pan_limit << ", max_rad: " << pan_limit << ", max_velocity_rad_s: " << v_max
    << ", max_acceleration_rad_s2: " << a_max << "}\n"
    << "  tilt: {min_rad: " << -tilt_limit << ", max_rad: " << tilt_limit << ", max_velocity_rad_s: " << v_max
    << ", max_acceleration_rad_s2: " << a_max << "}\n";
  return s.str();
}

struct LogRow {
  double t, request_pan, request_tilt, command_pan, command_tilt, angle_pan, angle_tilt;
};

std::vector<LogRow> read_log(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,request_pan,request_tilt,command_pan,command_tilt,angle_pan,angle_tilt", 0), 0u) << line;
  std::vector<LogRow> rows;
  while (std::getline(in, line)) {
    LogRow r{};
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream f(line);
    f >> r.t >> r.request_pan >> r.request_tilt >> r.command_pan >> r.command_tilt >> r.angle_pan >> r.angle_tilt;
    rows.push_back(r);
  }
  return rows;
}

/// The longest the unit coasted on one command beyond the period the supervisor's braking
/// distance allows for: the run's worst wake-up latency plus its worst execution time, from
/// loop_stats.json. On a loaded machine (or under a sanitizer) a cycle can stall for 100+ ms
/// while the unit keeps moving at the last commanded rate, so the limit holds only up to
/// v_max times this; asserting a fixed margin would be a timing assertion.
double worst_extra_coast(const std::filesystem::path& out) {
  std::ifstream in(out / "loop_stats.json");
  const auto stats = nlohmann::json::parse(in);
  return stats.at("wake_latency_s").at("max").get<double>() + stats.at("execution_time_s").at("max").get<double>();
}

void check_run(const std::filesystem::path& out, double pan_limit, double tilt_limit, double v_max, double tolerance) {
  ASSERT_TRUE(std::filesystem::exists(out / "loop_stats.json"));
  ASSERT_TRUE(std::filesystem::exists(out / "summary.json"));
  const auto rows = read_log(out / "log.csv");
  ASSERT_GT(rows.size(), 10u);
  {
    // run.log (crash-safe) holds every executed cycle, one per log.csv row.
    std::ifstream in(out / "summary.json");
    const auto summary = nlohmann::json::parse(in);
    EXPECT_TRUE(std::filesystem::exists(out / "run.log"));
    EXPECT_EQ(summary.at("run_log_records").get<long long>(), static_cast<long long>(rows.size()));
  }
  const double margin = tolerance + v_max * worst_extra_coast(out);
  bool limited = false;
  for (const LogRow& r : rows) {
    EXPECT_LE(std::abs(r.command_pan), v_max + 1e-9) << "t = " << r.t;
    EXPECT_LE(std::abs(r.command_tilt), v_max + 1e-9) << "t = " << r.t;
    EXPECT_LE(std::abs(r.angle_pan), pan_limit + margin) << "t = " << r.t;
    EXPECT_LE(std::abs(r.angle_tilt), tilt_limit + margin) << "t = " << r.t;
    limited = limited || std::abs(r.command_pan - r.request_pan) > 1e-6;
  }
  EXPECT_TRUE(limited) << "the pattern asks for more than the limits allow, so the supervisor must have acted";
}

TEST(PanTiltVelocityRun, PtuSimulatorSineEndsHaltedInsideTheLimits) {
  // Limits +-0.15 / +-0.1 rad, a pattern of amplitude 0.3 rad at 0.5 Hz (peak 0.94 rad/s above
  // v_max 0.8): braking and clamping are both needed. a_max 1.5 rad/s^2 is below the simulated
  // unit's 2000 positions/s^2 = 1.8 rad/s^2.
  devsim::PtuSimulator sim;
  const auto dir = scratch("ptu_run");
  std::ofstream(dir / "ptu.yaml") << config_text("ptu:" + sim.port(), 0.02, 0.15, 0.1, 0.8, 1.5, 0.3, 0.5);
  const auto run = load_loop_run((dir / "ptu.yaml").string());
  run->run(dir, 1.0);
  check_run(dir, 0.15, 0.1, 0.8, 0.03);
  EXPECT_GE(sim.halts(), 1);
  EXPECT_TRUE(eventually([&] { return sim.pan_speed() == 0.0 && sim.tilt_speed() == 0.0; })) << "halted at the end";
  std::filesystem::remove_all(dir);
}

TEST(PanTiltVelocityRun, DynamixelSimulatorSineEndsHaltedInsideTheLimits) {
  devsim::DynamixelSimulator sim;
  const auto dir = scratch("dxl_run");
  std::ofstream(dir / "dxl.yaml") << config_text("dynamixel:" + sim.port() + "?baud=57600&ids=1,2&watchdog_ms=2540&timeout_ms=500", 0.005, 0.3,
                                                 0.2, 2.0, 10.0, 0.6, 1.0);
  const auto run = load_loop_run((dir / "dxl.yaml").string());
  run->run(dir, 1.0);
  check_run(dir, 0.3, 0.2, 2.0, 0.03);
  EXPECT_EQ(sim.table_u32(1, 104), 0u) << "goal velocity 0 at the end";
  EXPECT_EQ(sim.table_u32(2, 104), 0u);
  EXPECT_TRUE(eventually([&] { return sim.velocity(1) == 0.0 && sim.velocity(2) == 0.0; })) << "halted at the end";
  std::filesystem::remove_all(dir);
}

TEST(PanTiltVelocityRun, SupervisorTripIsASafeStopReportedAsALatchedFault) {
  // Trip mode, a pattern peaking at 0.94 rad/s against v_max 0.8 rad/s: the run trips when the
  // request first exceeds 0.8 rad/s, halts the unit, still writes its results, and fails with
  // the supervisor's message; summary.json records the latched fault.
  devsim::PtuSimulator sim;
  const auto dir = scratch("ptu_trip");
  std::ofstream(dir / "trip.yaml") << config_text("ptu:" + sim.port(), 0.02, 0.5, 0.5, 0.8, 100.0, 0.3, 0.5, "trip");
  const auto run = load_loop_run((dir / "trip.yaml").string());
  try {
    run->run(dir, 1.0);
    FAIL() << "must throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("safe-stopped (guard)"), std::string::npos) << m;
    EXPECT_NE(m.find("velocity command above 0.8 rad/s"), std::string::npos) << m;
  }
  std::ifstream summary(dir / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("FAULT (latched)"), std::string::npos) << text;
  EXPECT_GE(sim.halts(), 1);
  EXPECT_TRUE(eventually([&] { return sim.pan_speed() == 0.0 && sim.tilt_speed() == 0.0; }));
  std::filesystem::remove_all(dir);
}

TEST(PanTiltVelocityRun, MissingDeviceIsNamedAndNothingMoves) {
  const auto dir = scratch("missing");
  std::ofstream(dir / "missing.yaml") << config_text("ptu:/dev/saccade-no-such-port?baud=38400", 0.02, 0.15, 0.1, 0.8, 1.5, 0.3, 0.5);
  const auto run = load_loop_run((dir / "missing.yaml").string());
  try {
    run->run(dir, 1.0);
    FAIL() << "must throw";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cannot start ptu:/dev/saccade-no-such-port?baud=38400"), std::string::npos) << m;
    EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
    EXPECT_NE(m.find("nothing was moved"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "log.csv")) << "no run took place";
  EXPECT_FALSE(std::filesystem::exists(dir / "run.log")) << "no cycle ran";
  std::filesystem::remove_all(dir);
}

TEST(PanTiltVelocityRun, ShippedConfigsLoad) {
  for (const char* name : {"ptu_sine.yaml", "dynamixel_sine.yaml"}) {
    EXPECT_NO_THROW(load_loop_run(std::string(SACCADE_SOURCE_DIR) + "/configs/hw/" + name)) << name;
  }
}

TEST(PanTiltVelocityRun, BadUriIsReportedBeforeAnythingOpens) {
  const auto dir = scratch("bad_uri");
  std::ofstream(dir / "bad.yaml") << config_text("ptu:/dev/ttyUSB0?baud=38400&speed=3", 0.02, 0.15, 0.1, 0.8, 1.5, 0.3, 0.5);
  try {
    load_loop_run((dir / "bad.yaml").string());
    FAIL() << "must throw";
  } catch (const model::config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(": device: "), std::string::npos) << m;
    EXPECT_NE(m.find("unknown key 'speed'"), std::string::npos) << m;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
