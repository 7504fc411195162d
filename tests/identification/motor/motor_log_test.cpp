// Motor log CSV: exact round trip, and every bad file gives an error naming the file, the line
// and the column.
#include "identification/motor/motor_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include "tests/support/scratch_dir.hpp"

namespace saccade::identification::motor {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = saccade::test_support::scratch_root() / "saccade_motor_log_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string rows(int n, const std::string& extra = "") {
  std::string s;
  for (int k = 0; k < n; ++k) s += std::to_string(0.001 * k) + ",1.5," + std::to_string(0.01 * k) + extra + "\n";
  return s;
}

std::string load_error(const fs::path& p) {
  try {
    (void)load_motor_log(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MotorLog, RoundTripIsExact) {
  MotorLog log;
  log.source = "mem";
  for (int k = 0; k < 12; ++k) {
    log.t.push_back(1.0 / 3.0 * k);
    log.input.push_back(0.1 * k - 0.7);
    log.angle.push_back(1e-5 / 7.0 * k * k);
    log.current.push_back(-0.3 + 1.0 / 9.0 * k);
  }
  const auto p = write_temp("round_trip.csv", motor_log_csv(log));
  const auto back = load_motor_log(p);
  EXPECT_EQ(back.input_kind, MotorInputKind::kVoltage);
  EXPECT_EQ(back.t, log.t);
  EXPECT_EQ(back.input, log.input);
  EXPECT_EQ(back.angle, log.angle);
  EXPECT_EQ(back.current, log.current);
  EXPECT_FALSE(back.has_velocity());
  EXPECT_EQ(back.source, p.string());
}

TEST(MotorLog, ColumnsInAnyOrderWithCommentsAndCurrentCommand) {
  std::string text = "# a comment\nangle,t,current_command,velocity\n";
  for (int k = 0; k < 10; ++k) text += std::to_string(0.5 * k) + "," + std::to_string(k) + ",0.25," + std::to_string(-k) + "\n";
  const auto log = load_motor_log(write_temp("order.csv", text));
  EXPECT_EQ(log.input_kind, MotorInputKind::kCurrentCommand);
  EXPECT_EQ(log.t[3], 3.0);
  EXPECT_EQ(log.angle[3], 1.5);
  EXPECT_EQ(log.input[3], 0.25);
  EXPECT_EQ(log.velocity[3], -3.0);
}

TEST(MotorLog, MissingAngleColumnNamesFileLineAndColumn) {
  const auto p = write_temp("no_angle.csv", "t,voltage\n0,1\n");
  EXPECT_THAT(load_error(p), AllOf(HasSubstr(p.string()), HasSubstr("line 1"), HasSubstr("column angle: is missing")));
}

TEST(MotorLog, MissingInputColumnIsNamed) {
  const auto p = write_temp("no_input.csv", "t,angle\n" + rows(0));
  EXPECT_THAT(load_error(p), AllOf(HasSubstr(p.string()), HasSubstr("column voltage or current_command: is missing")));
}

TEST(MotorLog, UnreadableFileIsNamed) {
  const fs::path p = saccade::test_support::scratch_root() / "saccade_motor_log_test" / "does_not_exist.csv";
  EXPECT_THAT(load_error(p), AllOf(HasSubstr(p.string()), HasSubstr("cannot open")));
}

TEST(MotorLog, BadFieldsAreLocated) {
  const auto bad_number = write_temp("bad_number.csv", "t,voltage,angle\n" + rows(3) + "0.5,abc,0.1\n");
  EXPECT_THAT(load_error(bad_number), AllOf(HasSubstr("line 5"), HasSubstr("column voltage: must be a number, got 'abc'"), HasSubstr("'abc'")));
  const auto short_row = write_temp("short_row.csv", "t,voltage,angle\n" + rows(2) + "0.5,1\n");
  EXPECT_THAT(load_error(short_row), AllOf(HasSubstr("line 4"), HasSubstr("has 2 fields, the header has 3")));
  const auto not_increasing = write_temp("time.csv", "t,voltage,angle\n" + rows(3) + "0.001,1,0\n");
  EXPECT_THAT(load_error(not_increasing), AllOf(HasSubstr("line 5"), HasSubstr("does not increase")));
  const auto unknown = write_temp("unknown.csv", "t,voltage,angle,torque\n" + rows(10, ",0"));
  EXPECT_THAT(load_error(unknown), HasSubstr("column torque: unknown column"));
  const auto both = write_temp("both.csv", "t,voltage,current_command,angle\n");
  EXPECT_THAT(load_error(both), HasSubstr("both 'voltage' and 'current_command'"));
  const auto few = write_temp("few.csv", "t,voltage,angle\n" + rows(5));
  EXPECT_THAT(load_error(few), AllOf(HasSubstr("has 5 data rows"), HasSubstr("at least 10")));
  const auto empty = write_temp("empty.csv", "# only a comment\n");
  EXPECT_THAT(load_error(empty), HasSubstr("no header line"));
}

}  // namespace
}  // namespace saccade::identification::motor
