// Builds a zoom-focus driver from a device URI (the form configs and `saccade run` use). The
// only zoom-focus units so far are VISCA cameras' lenses (hw/visca/visca_uri.hpp):
//   visca:/dev/ttyUSB0?baud=9600&address=1,  visca-ip:HOST[:PORT],
//   devsim+visca:NAME,  devsim+visca-ip:NAME
// `map` is the lens calibration (model/optics/lens_map.hpp; `saccade identify focus` writes it).
#pragma once

#include <memory>
#include <string_view>

#include "hw/driver_defaults.hpp"
#include "hw/zoom_focus_device.hpp"

namespace saccade::hw {

/// An unconfigured driver for `uri`, with `defaults` where the URI sets no value of its own
/// (hw/driver_defaults.hpp). @throws std::invalid_argument naming the URI.
std::unique_ptr<ZoomFocusDevice> make_zoom_focus(std::string_view uri, std::string_view name, const model::optics::LensMap& map,
                                                 const DriverDefaults& defaults = {});

}  // namespace saccade::hw
