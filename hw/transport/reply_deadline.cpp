// ReplyDeadline: see the header for why a passed deadline still reads what is buffered.
#include "hw/transport/reply_deadline.hpp"

namespace saccade::hw {

IoResult ReplyDeadline::read(Transport& transport, std::span<std::uint8_t> buf) {
  // Before the deadline: wait for bytes. A transport may give up a little early (poll's
  // millisecond rounding, a scripted transport that never waits), so look at the clock again.
  for (auto now = Clock::now(); now < at_; now = Clock::now()) {
    const IoResult r = transport.read_some(buf, at_ - now);
    if (r.code != IoCode::kTimeout) return r;
  }
  if (late_reads_ == kLateReads) return {IoCode::kTimeout, 0};
  ++late_reads_;
  return transport.read_some(buf, Transport::Duration::zero());
}

}  // namespace saccade::hw
