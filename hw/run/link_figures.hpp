// The serial links of a run's pan-tilt units for summary.json (`links`): per unit, the PTU
// driver's link counters (timeouts, garbled and rejected replies, resynchronisations,
// reconnects), or a VISCA camera's link counters (timeouts, garbage, stale and rejected replies,
// buffer-full errors, socket cancels, resynchronisations, reconnects: hw/visca/visca_link.hpp), and, for a devsim unit with a fault schedule, the faults its simulator injected
// (drops, corruptions, disconnects, re-plugs; hw/devsim/link_fault_schedule.hpp). What a soak
// run (bench/soak.sh) checks: every injected fault answered by a recovery of the driver or by
// a logged safe stop (supervisor.recovery).
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "hw/loop_device.hpp"

namespace saccade::hw {

/// {<device name>: {driver: {...}, injected: {...}}} for every pan-tilt loop device whose
/// driver is a PTU or a VISCA camera (real or simulated); units of other drivers are left out.
[[nodiscard]] nlohmann::json link_figures(const std::vector<LoopDevice*>& devices);

}  // namespace saccade::hw
