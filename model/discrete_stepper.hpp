// The one discrete stepper of saccade: which sampled blocks of a Diagram fire at an instant, and
// what happens to instants an executor does not run. The Simulator (between its integration
// stops), the hardware FixedRateLoop (one instant per executed slot) and replay (one per log
// record, or every instant) all step a diagram's discrete part through it, so the three cannot
// disagree on the schedule or on the skip rule.
//
//   start(t0):     the schedule starts at t0 (instants before it never run) and every block's
//                  output is evaluated once: the initial held values
//   step(t):       the instants of every period due at t (model::SampleSchedule: t_k = offset
//                  + k T from integer k, coinciding instants one event) run as one instant:
//                  the due blocks' outputs and updates (Diagram::sample), then the outputs the
//                  caller wants fresh; with nothing due, only those outputs
//   resume_at(t):  the skip/resume rule: every pending instant before t is dropped (it never
//                  runs; the diagram's state is kept, so the blocks see their next instant as
//                  if the dropped ones had not existed) and the schedule continues at t. A
//                  fixed-rate loop after an overrun with `skip` or a resume after a safe stop,
//                  and the replay of such a loop's log, use it.
//
// Extra periods (the Simulator's monitors) are scheduled with the blocks' but update nothing;
// begin()/extra_due() tell the caller which fired before it chooses the outputs to refresh.
// After the first instant nothing here allocates (the due masks keep their size).
#pragma once

#include <vector>

#include "model/diagram.hpp"
#include "model/sample_schedule.hpp"

namespace saccade::model {

class DiscreteStepper {
 public:
  DiscreteStepper() = default;
  /// The schedule of `diagram`'s sampled blocks (in Diagram::sampled_blocks() order), followed by
  /// the `extra` periods. The diagram must outlive the stepper.
  explicit DiscreteStepper(const Diagram& diagram, std::vector<Period> extra = {});

  /// Starts the schedule at t0 and evaluates every output once (Diagram::initialize_outputs).
  /// Set the context's exported inputs first.
  void start(double t0, DiagramContext& ctx);
  /// The earliest pending instant (+inf when there are no periods).
  [[nodiscard]] double next_instant() const { return schedule_.next_time(); }
  /// Whether an instant is pending strictly before t (to the schedule's tolerance).
  [[nodiscard]] bool pending_before(double t) const;
  /// The skip/resume rule (file comment). Returns the number of instants dropped, summed over
  /// the periods.
  long long resume_at(double t);

  /// Takes the periods due at t off the schedule (they advance to their next instant). Returns
  /// whether any was due. Call sample() next.
  bool begin(double t);
  /// Whether extra period i (0-based, after the blocks') was due at the last begin().
  [[nodiscard]] bool extra_due(int i) const { return due_[num_blocks_ + static_cast<size_t>(i)] != 0; }
  /// Runs the instant begun at t: the due blocks' outputs and updates, then the outputs of the
  /// blocks marked in `fresh` (a mask over the diagram's blocks, or empty).
  void sample(double t, DiagramContext& ctx, const std::vector<char>& fresh);
  /// begin(t) and sample(t). Returns whether any period was due.
  bool step(double t, DiagramContext& ctx, const std::vector<char>& fresh);

  /// Updates sampled block i (Diagram::sampled_blocks()[i]) has made since construction.
  [[nodiscard]] long long update_count(int sampled_index) const { return updates_[static_cast<size_t>(sampled_index)]; }
  [[nodiscard]] int num_sampled_blocks() const { return static_cast<int>(num_blocks_); }

 private:
  const Diagram* diagram_ = nullptr;
  SampleSchedule schedule_;
  size_t num_blocks_ = 0;
  std::vector<char> due_;        // per period: due at the instant begun last
  std::vector<char> block_due_;  // the blocks' part of due_, as Diagram::set_due takes it
  std::vector<long long> updates_;
};

}  // namespace saccade::model
