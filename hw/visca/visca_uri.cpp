// Real links are shared through a weak registry keyed by the port ("serial:/dev/ttyUSB0",
// "udp:host:port"): two devices of one camera must not open its serial port twice.
#include "hw/visca/visca_uri.hpp"

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "hw/device_uri.hpp"
#include "hw/devsim/devsim_pan_tilt.hpp"
#include "hw/devsim/visca_devsim.hpp"
#include "hw/transport/serial_transport.hpp"
#include "hw/transport/udp_transport.hpp"
#include "hw/visca/visca_pan_tilt.hpp"
#include "hw/visca/visca_zoom_focus.hpp"

namespace saccade::hw::visca {
namespace {

using internal::uri_error;
[[noreturn]] void bad(std::string_view uri, const std::string& what) { uri_error(uri, what); }
long to_long(std::string_view uri, std::string_view key, std::string_view v) { return internal::uri_long(uri, key, v); }

struct Parsed {
  enum class Kind { kSerial, kIp, kDevsim, kDevsimIp } kind;
  std::string where;  ///< path, host, or simulated camera name
  std::uint16_t port = kDefaultIpPort;
  std::uint32_t baud = 9600;
  int address = 1;
  std::chrono::milliseconds timeout{100};
  std::string mode;
};

Parsed parse(std::string_view uri, const DriverDefaults& defaults = {}) {
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos) bad(uri, "missing scheme");
  const std::string_view scheme = uri.substr(0, colon);
  std::string_view rest = uri.substr(colon + 1);
  Parsed p{};
  if (scheme == "visca") p.kind = Parsed::Kind::kSerial;
  else if (scheme == "visca-ip") p.kind = Parsed::Kind::kIp;
  else if (scheme == "devsim+visca") p.kind = Parsed::Kind::kDevsim;
  else if (scheme == "devsim+visca-ip") p.kind = Parsed::Kind::kDevsimIp;
  else bad(uri, "unknown scheme '" + std::string(scheme) + "' (visca:, visca-ip:, devsim+visca:, devsim+visca-ip:)");
  std::map<std::string, std::string> q = internal::split_uri_query(uri, rest);
  auto take = [&](const char* key) { return internal::take_uri_key(q, key); };
  if (const std::string t = take("timeout_ms"); !t.empty()) p.timeout = internal::uri_timeout_ms(uri, "timeout_ms", t);
  p.timeout = defaults.floored(p.timeout);
  p.mode = take("mode");
  if (!p.mode.empty() && p.mode != "velocity" && p.mode != "position") bad(uri, "'mode' must be velocity or position, got '" + p.mode + "'");
  if (p.kind == Parsed::Kind::kSerial) {
    if (const std::string b = take("baud"); !b.empty()) {
      const long baud = to_long(uri, "baud", b);
      if (baud <= 0) bad(uri, "'baud' must be > 0");
      p.baud = static_cast<std::uint32_t>(baud);
    }
    if (const std::string a = take("address"); !a.empty()) {
      p.address = static_cast<int>(to_long(uri, "address", a));
      if (p.address < 1 || p.address > 7) bad(uri, "'address' must be 1..7");
    }
    if (rest.empty()) bad(uri, "missing serial device path");
    p.where = std::string(rest);
  } else if (p.kind == Parsed::Kind::kIp) {
    if (rest.substr(0, 2) == "//") rest.remove_prefix(2);
    const auto pc = rest.rfind(':');
    if (pc != std::string_view::npos) {
      const long port = to_long(uri, "port", rest.substr(pc + 1));
      if (port <= 0 || port > 65535) bad(uri, "port out of range");
      p.port = static_cast<std::uint16_t>(port);
      rest = rest.substr(0, pc);
    }
    if (rest.empty()) bad(uri, "missing host");
    p.where = std::string(rest);
  } else {
    if (rest.empty()) bad(uri, "a devsim+visca URI names its simulated camera (devsim+visca:left)");
    p.where = std::string(rest);
  }
  if (!q.empty()) bad(uri, "unknown key '" + q.begin()->first + "'");
  return p;
}

std::mutex links_mutex;
std::map<std::string, std::weak_ptr<ViscaLink>>& links() {
  static std::map<std::string, std::weak_ptr<ViscaLink>> m;
  return m;
}

std::shared_ptr<ViscaLink> real_link(std::string_view uri, const Parsed& p) {
  const std::string key = p.kind == Parsed::Kind::kSerial ? "serial:" + p.where : "udp:" + p.where + ":" + std::to_string(p.port);
  const std::lock_guard lock(links_mutex);
  if (auto it = links().find(key); it != links().end()) {
    if (auto l = it->second.lock()) {
      if (l->address() != p.address) bad(uri, "the camera on " + key + " is already open with another address");
      return l;
    }
  }
  ViscaLinkConfig c;
  c.name = key;
  c.address = p.address;
  c.command_timeout = p.timeout;
  std::unique_ptr<Transport> t;
  if (p.kind == Parsed::Kind::kSerial) {
    c.framing = Framing::kSerial;
    t = std::make_unique<SerialTransport>(SerialConfig{p.where, p.baud, false});
  } else {
    c.framing = Framing::kIp;
    t = std::make_unique<UdpTransport>(UdpConfig{p.where, p.port});
  }
  auto l = std::make_shared<ViscaLink>(std::move(t), c);
  links()[key] = l;
  return l;
}

std::shared_ptr<devsim::ViscaDevsimCamera> sim_camera(const Parsed& p) {
  ViscaLinkConfig c;
  c.command_timeout = p.timeout;
  return devsim::visca_devsim_camera(p.where, p.kind == Parsed::Kind::kDevsimIp, {}, c);
}

}  // namespace

bool is_visca_uri(std::string_view uri) {
  const std::string_view s = uri.substr(0, uri.find(':'));
  return s == "visca" || s == "visca-ip" || s == "devsim+visca" || s == "devsim+visca-ip";
}

std::string devsim_camera_name(std::string_view uri) {
  if (!is_visca_uri(uri)) return {};
  const Parsed p = parse(uri);
  return p.kind == Parsed::Kind::kDevsim || p.kind == Parsed::Kind::kDevsimIp ? p.where : std::string();
}

std::unique_ptr<PanTiltDevice> make_visca_pan_tilt(std::string_view uri, std::string_view name, const DriverDefaults& defaults) {
  const Parsed p = parse(uri, defaults);
  const PanTiltMode mode = p.mode == "position" ? PanTiltMode::kPosition : PanTiltMode::kVelocity;
  if (p.kind == Parsed::Kind::kSerial || p.kind == Parsed::Kind::kIp) {
    return std::make_unique<ViscaPanTilt>(std::string(name), real_link(uri, p), ViscaCameraUnits{}, mode);
  }
  auto cam = sim_camera(p);
  auto driver = std::make_unique<ViscaPanTilt>(std::string(name), cam->link(), cam->model().config().units, mode);
  auto angles = std::make_shared<devsim::ViscaSimAngles>(cam->shared_model());
  return std::make_unique<devsim::DevsimPanTilt>(devsim::DevsimPanTilt::SharedSimulator{cam, cam.get()}, std::move(driver), std::move(angles));
}

std::unique_ptr<ZoomFocusDevice> make_visca_zoom_focus(std::string_view uri, std::string_view name, const model::optics::LensMap& map,
                                                       const DriverDefaults& defaults) {
  const Parsed p = parse(uri, defaults);
  if (!p.mode.empty()) bad(uri, "'mode' is a pan-tilt key; a zoom-focus unit takes none");
  if (p.kind == Parsed::Kind::kSerial || p.kind == Parsed::Kind::kIp) {
    return std::make_unique<ViscaZoomFocus>(std::string(name), real_link(uri, p), map);
  }
  auto cam = sim_camera(p);
  return std::make_unique<ViscaZoomFocus>(std::string(name), cam->link(), map, cam->model().config().units, cam, cam.get());
}

}  // namespace saccade::hw::visca
