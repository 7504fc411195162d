// The one reader and writer of the identification logs that are named numeric columns over a
// strictly increasing time column `t`: the motor log (motor/motor_log.hpp) and the PTU
// velocity-step log (ptu/ptu_log.hpp). Each log kind states its columns; this file does what
// they share, so their checks and messages are one:
//
//   a header line naming the columns in any order, then one row per sample; lines starting with
//   '#' and blank lines are skipped; an unknown or repeated column, a missing required one, a
//   row of the wrong width, a field that is not one finite number, t not increasing and too few
//   rows are errors "FILE: line N: column C: ..." (or "FILE: ...").
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace saccade::identification {

/// The columns a log kind knows. `known` lists every column in its canonical order ("t" first),
/// `required` those that must be present; the others are optional. `header_problem`, when set,
/// is a check on the header the lists cannot express (e.g. exactly one of two input columns):
/// it returns what is wrong with the header's column names, or "" when nothing is.
struct ColumnLogFormat {
  std::vector<std::string> known;
  std::vector<std::string> required;
  std::size_t min_rows = 10;
  std::function<std::string(const std::vector<std::string>& header)> header_problem;
};

/// A log read by read_column_log: every known column, in `format.known`'s order, empty when the
/// file does not have it.
struct ColumnLog {
  std::string source;                        ///< the file name
  std::vector<std::string> names;            ///< = format.known
  std::vector<std::vector<double>> columns;  ///< parallel to `names`
  std::vector<bool> present;                 ///< parallel to `names`: the file has the column

  /// Whether the file had column `name`.
  [[nodiscard]] bool has(const std::string& name) const;
  /// Column `name`'s samples (empty when absent). @throws std::logic_error for a name the format does not know.
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;

 private:
  [[nodiscard]] std::size_t index_of(const std::string& name) const;
};

/// Reads `file` (a regular file below model::io::kMaxDataFileBytes) as a log of `format`.
/// @throws std::runtime_error naming the file, and the line and column where the problem is.
[[nodiscard]] ColumnLog read_column_log(const std::filesystem::path& file, const ColumnLogFormat& format);

/// One column of a log in memory, for check_log_columns and column_log_csv. An optional column
/// that is not logged has no samples.
struct NamedColumn {
  const char* name;
  const std::vector<double>* samples;
  bool optional = false;

  /// Whether the column is in the log: a required one always is.
  [[nodiscard]] bool logged() const { return !optional || !samples->empty(); }
};

/// The check of a log held in memory (what read_column_log guarantees of a file): `t` and every
/// logged column have the same size, at least `min_rows` samples, all finite, t strictly
/// increasing. @throws std::invalid_argument "<source>: ..." naming the first offending sample.
void check_log_columns(const std::string& source, const std::vector<double>& t, const std::vector<NamedColumn>& columns,
                       std::size_t min_rows);

/// The CSV text of `t` and the logged `columns`, in that order, 17 significant digits so it
/// reloads exactly.
[[nodiscard]] std::string column_log_csv(const std::vector<double>& t, const std::vector<NamedColumn>& columns);

}  // namespace saccade::identification
