// Every key is taken out of the query map as it is used; whatever is left is an unknown key
// and is reported, so a typo never silently falls back to a default.
#include "hw/camera/camera_uri.hpp"

#include <charconv>
#include <map>
#include <stdexcept>
#include <string>

#include "hw/camera/aravis_source.hpp"
#include "hw/camera/file_source.hpp"
#include "hw/camera/v4l2_source.hpp"
#include "hw/sim/sim_frame_source.hpp"

namespace saccade::hw::camera {
namespace {

class Query {
 public:
  Query(std::string_view uri, std::string_view query) : uri_(uri) {
    while (!query.empty()) {
      const auto amp = query.find('&');
      const std::string_view kv = query.substr(0, amp);
      const auto eq = kv.find('=');
      if (eq == std::string_view::npos || eq == 0) bad("query item '" + std::string(kv) + "' is not key=value");
      const std::string key(kv.substr(0, eq));
      if (items_.count(key) != 0) bad("key '" + key + "' given twice");
      items_[key] = std::string(kv.substr(eq + 1));
      query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    }
  }

  [[noreturn]] void bad(const std::string& what) const {
    throw std::invalid_argument("camera URI '" + std::string(uri_) + "': " + what);
  }

  std::string text(const std::string& key, std::string fallback = {}) {
    const auto it = items_.find(key);
    if (it == items_.end()) return fallback;
    std::string v = it->second;
    items_.erase(it);
    return v;
  }
  int integer(const std::string& key, int fallback) {
    const std::string v = text(key);
    if (v.empty()) return fallback;
    int out = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
    if (r.ec != std::errc() || r.ptr != v.data() + v.size()) bad("'" + key + "' is not an integer: '" + v + "'");
    return out;
  }
  double number(const std::string& key, double fallback) {
    const std::string v = text(key);
    if (v.empty()) return fallback;
    size_t used = 0;
    double out = 0.0;
    try {
      out = std::stod(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size()) bad("'" + key + "' is not a number: '" + v + "'");
    return out;
  }
  bool flag(const std::string& key, bool fallback) {
    const std::string v = text(key);
    if (v.empty()) return fallback;
    if (v == "1" || v == "true") return true;
    if (v == "0" || v == "false") return false;
    bad("'" + key + "' must be 0/1/true/false, got '" + v + "'");
  }
  void finish() const {
    if (!items_.empty()) bad("unknown key '" + items_.begin()->first + "'");
  }

 private:
  std::string_view uri_;
  std::map<std::string, std::string> items_;
};

}  // namespace

CameraUriConfig parse_camera_uri(std::string_view uri) {
  const auto colon = uri.find(':');
  const auto qm = uri.find('?');
  if (colon == std::string_view::npos || (qm != std::string_view::npos && qm < colon))
    throw std::invalid_argument("camera URI '" + std::string(uri) + "': missing scheme (v4l2:, aravis:, file:, images:, sim:)");
  const std::string scheme(uri.substr(0, colon));
  const std::string_view target = uri.substr(colon + 1, qm == std::string_view::npos ? std::string_view::npos : qm - colon - 1);
  Query q(uri, qm == std::string_view::npos ? std::string_view{} : uri.substr(qm + 1));
  if (target.empty()) q.bad("missing device, id or path after '" + scheme + ":'");

  if (scheme == "v4l2") {
    V4l2Config c;
    c.device = std::string(target);
    c.width = q.integer("width", 0);
    c.height = q.integer("height", 0);
    c.fps = q.number("fps", 0.0);
    c.fourcc = q.text("fourcc");
    c.buffers = q.integer("buffers", 0);
    q.finish();
    if (!c.fourcc.empty() && c.fourcc.size() != 4) q.bad("'fourcc' must be four characters, got '" + c.fourcc + "'");
    if (c.width < 0 || c.height < 0 || c.fps < 0.0 || c.buffers < 0) q.bad("sizes, fps and buffers must be >= 0");
    return c;
  }
  if (scheme == "aravis") {
    AravisConfig c;
    c.device_id = std::string(target);
    c.x = q.integer("x", 0);
    c.y = q.integer("y", 0);
    c.width = q.integer("width", 0);
    c.height = q.integer("height", 0);
    c.fps = q.number("fps", 0.0);
    c.exposure_s = q.number("exposure_us", 0.0) * 1e-6;  // us in the URI, as GenICam's ExposureTime
    c.pixel_format = q.text("pixel_format");
    c.buffers = q.integer("buffers", 8);
    q.finish();
    if (c.x < 0 || c.y < 0 || c.width < 0 || c.height < 0 || c.fps < 0.0 || c.exposure_s < 0.0)
      q.bad("region, fps and exposure_us must be >= 0");
    if (c.buffers < 2) q.bad("'buffers' must be >= 2");
    return c;
  }
  if (scheme == "file" || scheme == "images") {
    FileSourceConfig c;
    c.kind = scheme == "file" ? FileKind::kVideo : FileKind::kImages;
    c.path = std::string(target);
    c.fps = q.number("fps", 0.0);
    c.loop = q.flag("loop", false);
    const std::string color = q.text("color", "bgr");
    if (color == "bgr") {
      c.color = FileColor::kBgr;
    } else if (color == "gray") {
      c.color = FileColor::kGray;
    } else {
      q.bad("'color' must be bgr or gray, got '" + color + "'");
    }
    c.width = q.integer("width", 0);
    c.height = q.integer("height", 0);
    c.lookahead = q.integer("lookahead", 4);
    q.finish();
    if (c.fps < 0.0) q.bad("'fps' must be >= 0");
    if (c.kind == FileKind::kImages && c.fps <= 0.0) q.bad("'fps' is required for images:");
    if (c.width < 0 || c.height < 0 || (c.width > 0) != (c.height > 0)) q.bad("give both 'width' and 'height' (> 0) or neither");
    if (c.lookahead < 1) q.bad("'lookahead' must be >= 1");
    return c;
  }
  if (scheme == "sim") {
    q.finish();
    return SimSourceConfig{std::string(target)};
  }
  q.bad("unknown scheme '" + scheme + "' (v4l2:, aravis:, file:, images:, sim:)");
}

std::unique_ptr<FrameSource> make_frame_source(std::string_view uri, const TimeSource& clock, std::string_view name,
                                               std::shared_ptr<const sim::SimulatedWorld> world) {
  const CameraUriConfig config = parse_camera_uri(uri);
  if (const auto* s = std::get_if<SimSourceConfig>(&config)) {
    if (!world) {
      throw std::invalid_argument("camera URI '" + std::string(uri) + "': sim: cameras need a simulated world (a `world:` section)");
    }
    return std::make_unique<sim::SimFrameSource>(std::string(name), std::move(world), s->camera, clock);
  }
  if (const auto* v = std::get_if<V4l2Config>(&config)) return std::make_unique<V4l2Source>(std::string(name), *v, clock);
  if (const auto* a = std::get_if<AravisConfig>(&config)) return std::make_unique<AravisSource>(std::string(name), *a, clock);
  return std::make_unique<FileSource>(std::string(name), std::get<FileSourceConfig>(config), clock);
}

}  // namespace saccade::hw::camera
