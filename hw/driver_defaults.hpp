// What a run gives every unit driver it builds from a URI (pan-tilt and zoom-focus units,
// hw/pan_tilt_uri.hpp, hw/zoom_focus_uri.hpp) where the URI says nothing itself: the
// configuration layer's channel from the run (its clock, hw/run/run_clock.hpp driver_defaults)
// to the drivers' settings. A key the URI sets (timeout_ms=...) always wins; an empty value
// leaves the driver's own default.
#pragma once

#include <chrono>
#include <optional>

namespace saccade::hw {

struct DriverDefaults {
  /// Per-reply timeout of the real-time path; nullopt: the driver's own (DYNAMIXEL 20 ms per
  /// status, PTU and VISCA 100 ms per reply).
  std::optional<std::chrono::milliseconds> reply_timeout;
};

}  // namespace saccade::hw
