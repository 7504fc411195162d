// One scheme family today; the dispatch is here so a second lens driver adds a branch.
#include "hw/zoom_focus_uri.hpp"

#include <stdexcept>
#include <string>

#include "hw/visca/visca_uri.hpp"

namespace saccade::hw {

std::unique_ptr<ZoomFocusDevice> make_zoom_focus(std::string_view uri, std::string_view name, const model::optics::LensMap& map,
                                                 const DriverDefaults& defaults) {
  if (visca::is_visca_uri(uri)) return visca::make_visca_zoom_focus(uri, name, map, defaults);
  throw std::invalid_argument("device URI '" + std::string(uri) +
                              "': unknown zoom-focus scheme (visca:, visca-ip:, devsim+visca:, devsim+visca-ip:)");
}

}  // namespace saccade::hw
