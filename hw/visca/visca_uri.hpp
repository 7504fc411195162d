// Device URIs of VISCA cameras (the forms hw/pan_tilt_uri.hpp and hw/zoom_focus_uri.hpp
// accept):
//   visca:/dev/ttyUSB0?baud=9600&address=1    RS-232 VISCA (defaults: 9600 baud, address 1)
//   visca-ip:192.168.0.100:52381              VISCA over IP (UDP; port default 52381)
//   devsim+visca:left                         the simulated camera `left` on a pty
//   devsim+visca-ip:left                      the simulated camera `left` on loopback UDP
// Optional keys: timeout_ms=<per reply> (default 100; raised to DriverDefaults::min_reply_timeout),
// mode=velocity|position (pan-tilt).
// One camera is one link: a pan-tilt and a zoom-focus device made from URIs naming the same
// port (or the same simulated camera) share it (hw/visca/visca_link.hpp), and keys that
// configure the link must then agree. Unknown keys are errors.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "hw/driver_defaults.hpp"
#include "hw/pan_tilt_device.hpp"
#include "hw/zoom_focus_device.hpp"

namespace saccade::hw::visca {

/// Whether `uri`'s scheme is one of the four above.
[[nodiscard]] bool is_visca_uri(std::string_view uri);
/// The simulated camera's name of a devsim+visca: / devsim+visca-ip: URI (empty otherwise).
[[nodiscard]] std::string devsim_camera_name(std::string_view uri);
/// @throws std::invalid_argument naming the URI and the offending part.
std::unique_ptr<PanTiltDevice> make_visca_pan_tilt(std::string_view uri, std::string_view name, const DriverDefaults& defaults = {});
/// @throws std::invalid_argument naming the URI and the offending part (mode= is refused).
std::unique_ptr<ZoomFocusDevice> make_visca_zoom_focus(std::string_view uri, std::string_view name, const model::optics::LensMap& map,
                                                       const DriverDefaults& defaults = {});

}  // namespace saccade::hw::visca
