// The shared discrete stepper; see discrete_stepper.hpp.
#include "model/discrete_stepper.hpp"

#include <algorithm>
#include <cstddef>

namespace saccade::model {

namespace {
std::vector<Period> schedule_periods(const Diagram& d, std::vector<Period> extra) {
  std::vector<Period> periods;
  for (int b : d.sampled_blocks()) periods.push_back(*d.block(b).period());
  periods.insert(periods.end(), extra.begin(), extra.end());
  return periods;
}
}  // namespace

DiscreteStepper::DiscreteStepper(const Diagram& diagram, std::vector<Period> extra)
    : diagram_(&diagram),
      schedule_(schedule_periods(diagram, std::move(extra))),
      num_blocks_(diagram.sampled_blocks().size()),
      due_(static_cast<size_t>(schedule_.size()), 0),
      block_due_(num_blocks_, 0),
      updates_(num_blocks_, 0) {}

void DiscreteStepper::start(double t0, DiagramContext& ctx) {
  schedule_.start_at(t0);
  diagram_->initialize_outputs(t0, ctx);
}

bool DiscreteStepper::pending_before(double t) const {
  const double pending = schedule_.next_time();
  return pending < t && !SampleSchedule::same_instant(pending, t);
}

long long DiscreteStepper::resume_at(double t) {
  if (!pending_before(t)) return 0;
  long long before = 0, after = 0;
  for (int i = 0; i < schedule_.size(); ++i) before += schedule_.count(i);
  schedule_.start_at(t);
  for (int i = 0; i < schedule_.size(); ++i) after += schedule_.count(i);
  return after - before;
}

bool DiscreteStepper::begin(double t) { return schedule_.pop_due(t, due_); }

void DiscreteStepper::sample(double t, DiagramContext& ctx, const std::vector<char>& fresh) {
  std::copy(due_.begin(), due_.begin() + static_cast<std::ptrdiff_t>(num_blocks_), block_due_.begin());
  for (size_t i = 0; i < num_blocks_; ++i) updates_[i] += block_due_[i];
  diagram_->set_due(ctx, block_due_);
  diagram_->sample(t, ctx, fresh);
}

bool DiscreteStepper::step(double t, DiagramContext& ctx, const std::vector<char>& fresh) {
  const bool any = begin(t);
  sample(t, ctx, fresh);
  return any;
}

}  // namespace saccade::model
