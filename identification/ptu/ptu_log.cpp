// PTU velocity-step log reading and writing; see ptu_log.hpp for the format.
#include "identification/ptu/ptu_log.hpp"

#include "identification/column_log.hpp"

namespace saccade::identification::ptu {

namespace {

const ColumnLogFormat& ptu_log_format() {
  static const ColumnLogFormat format{{"t", "rate_command", "angle", "rate"}, {"t", "rate_command", "angle"}, PtuLog::kMinRows, {}};
  return format;
}

// The log's columns in their canonical order, for the shared check and writer.
std::vector<NamedColumn> named_columns(const PtuLog& log) {
  return {{"rate_command", &log.rate_command}, {"angle", &log.angle}, {"rate", &log.rate, true}};
}

}  // namespace

void PtuLog::validate() const { check_log_columns(source.empty() ? "PTU log" : source, t, named_columns(*this), kMinRows); }

PtuLog load_ptu_log(const std::filesystem::path& file) {
  const ColumnLog columns = read_column_log(file, ptu_log_format());
  PtuLog log;
  log.source = columns.source;
  log.t = columns.column("t");
  log.rate_command = columns.column("rate_command");
  log.angle = columns.column("angle");
  log.rate = columns.column("rate");
  return log;
}

std::string ptu_log_csv(const PtuLog& log) {
  log.validate();
  return column_log_csv(log.t, named_columns(log));
}

}  // namespace saccade::identification::ptu
