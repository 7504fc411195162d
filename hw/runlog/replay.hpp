// `saccade replay LOG`: runs a run log's recorded inputs back through a diagram's estimation
// blocks offline and writes what they output.
//
// Input mapping: every exported input `u` of the diagram (vector ports only) is fed from the
// log's input columns "u" (size 1) or "u[0]" .. "u[n-1]" (size n), as RunLogSchema::add_vector
// names them. Timing: the log's nominal cycle instants t_r drive the diagram through the
// stepper the Simulator and the fixed-rate loop use (model/discrete_stepper.hpp), without
// continuous states:
//
//   start the schedule of the sampled blocks at t_0; set the inputs of record 0;
//   evaluate every output once at t_0 (initial held values)
//   for each record r:
//     for each sample instant t_e < t_r not yet processed:
//       kAllInstants: run it with the inputs held from record r-1 (set_due + sample);
//       kLoggedCycles: drop it (DiscreteStepper::resume_at), as the fixed-rate loop drops the
//       instants of skipped periods
//       (a loop's run log has one record per executed cycle, so only those instants ran)
//     set the exported inputs from record r
//     run the instant t_r (due blocks: those with an instant at t_r; outputs refreshed)
//     write a CSV row: t_r, every exported output (after the instant, as a Recorder sees it)
//
// A replay is deterministic: the same log and diagram give the same CSV.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "hw/runlog/run_log_reader.hpp"
#include "model/diagram.hpp"

namespace saccade::hw::runlog {

/// Which instants between two records run (see the algorithm above).
enum class ReplayTiming {
  kAllInstants,    ///< every sample instant; records may be sparser than the blocks' rates
  kLoggedCycles,   ///< only the logged instants: exact for fixed-rate-loop logs with overruns
};

struct ReplayResult {
  std::size_t records = 0;   ///< rows written
  std::size_t skipped_records = 0;  ///< corrupt records skipped (replay_run_log_file with CorruptRecords::kSkip)
  std::size_t instants = 0;  ///< sample instants processed (records and in-between instants)
};

/// Replays `log` through `diagram` and writes "t,<output>[k]..." rows to `csv`.
/// @throws std::invalid_argument if the diagram has continuous states, a frame port is
/// exported, an exported input has no matching input columns in the log (the message names
/// the input and the missing column), or the log's times decrease.
ReplayResult replay_run_log(const RunLog& log, const model::Diagram& diagram, std::ostream& csv,
                            ReplayTiming timing = ReplayTiming::kAllInstants);

/// Checks that `log` was written by a loop running `diagram`: its input and output columns
/// are exactly the diagram's run-log columns (make_diagram_log_layout: names, units, order), so
/// a log of another run kind or another config is refused rather than half-replayed.
/// @throws std::invalid_argument naming the first column that differs.
void check_log_matches_diagram(const RunLog& log, const model::Diagram& diagram);

/// `saccade replay LOG`: reads `log_path` (corrupt records: `corrupt`), checks it against the
/// diagram (check_log_matches_diagram), replays it and writes the CSV to `csv_path` atomically
/// (nothing is written on failure).
/// @throws as read_run_log, check_log_matches_diagram and replay_run_log; std::runtime_error
/// naming `csv_path` if it cannot be written.
ReplayResult replay_run_log_file(const std::string& log_path, const model::Diagram& diagram, const std::string& csv_path,
                                 ReplayTiming timing = ReplayTiming::kAllInstants,
                                 CorruptRecords corrupt = CorruptRecords::kStop);

}  // namespace saccade::hw::runlog
