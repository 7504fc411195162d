// Motor log CSV reading and writing; see motor_log.hpp for the format.
#include "identification/motor/motor_log.hpp"

#include <algorithm>

#include "identification/column_log.hpp"

namespace saccade::identification::motor {

namespace {

// Exactly one input column, voltage or current_command.
std::string input_column_problem(const std::vector<std::string>& header) {
  const bool voltage = std::find(header.begin(), header.end(), "voltage") != header.end();
  const bool command = std::find(header.begin(), header.end(), "current_command") != header.end();
  if (voltage && command) return "has both 'voltage' and 'current_command'; give exactly one input column";
  if (!voltage && !command) return "column voltage or current_command: is missing";
  return {};
}

const ColumnLogFormat& motor_log_format() {
  static const ColumnLogFormat format{{"t", "voltage", "current_command", "angle", "current", "velocity"}, {"t", "angle"},
                                      MotorLog::kMinRows, input_column_problem};
  return format;
}

// The log's columns in their canonical order, for the shared check and writer.
std::vector<NamedColumn> named_columns(const MotorLog& log) {
  return {{to_string(log.input_kind), &log.input}, {"angle", &log.angle}, {"current", &log.current, true},
          {"velocity", &log.velocity, true}};
}

}  // namespace

const char* to_string(MotorInputKind kind) {
  return kind == MotorInputKind::kVoltage ? "voltage" : "current_command";
}

void MotorLog::validate() const { check_log_columns(source.empty() ? "motor log" : source, t, named_columns(*this), kMinRows); }

MotorLog load_motor_log(const std::filesystem::path& file) {
  const ColumnLog columns = read_column_log(file, motor_log_format());
  MotorLog log;
  log.source = columns.source;
  log.input_kind = columns.has("voltage") ? MotorInputKind::kVoltage : MotorInputKind::kCurrentCommand;
  log.t = columns.column("t");
  log.input = columns.column(to_string(log.input_kind));
  log.angle = columns.column("angle");
  log.current = columns.column("current");
  log.velocity = columns.column("velocity");
  return log;
}

std::string motor_log_csv(const MotorLog& log) {
  log.validate();
  return column_log_csv(log.t, named_columns(log));
}

}  // namespace saccade::identification::motor
