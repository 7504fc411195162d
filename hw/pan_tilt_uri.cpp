// Unknown keys are rejected rather than ignored: a misspelt "baud" would otherwise run the
// unit at the default rate and fail with a confusing timeout.
#include "hw/pan_tilt_uri.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "hw/device_uri.hpp"
#include "hw/devsim/counting_transport.hpp"
#include "hw/devsim/devsim_pan_tilt.hpp"
#include "hw/devsim/dynamixel_simulator.hpp"
#include "hw/devsim/link_fault_schedule.hpp"
#include "hw/devsim/ptu_simulator.hpp"
#include "hw/dynamixel/dynamixel_pan_tilt.hpp"
#include "hw/dynamixel/x_series.hpp"
#include "hw/sim/devsim_angles.hpp"
#include "hw/ptu/ptu_device.hpp"
#include "hw/transport/serial_transport.hpp"
#include "hw/transport/tcp_transport.hpp"
#include "hw/visca/visca_uri.hpp"

namespace saccade::hw {
namespace {

[[noreturn]] void bad(std::string_view uri, const std::string& what) { internal::uri_error(uri, what); }

long to_long(std::string_view uri, std::string_view key, std::string_view v) { return internal::uri_long(uri, key, v); }

double to_positive_double(std::string_view uri, std::string_view key, std::string_view v) {
  double out = 0.0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !std::isfinite(out) || out <= 0.0) {
    std::string what;  // built by append: GCC 12 warns falsely (-Wrestrict) on "'" + string
    what.append("'").append(key).append("' must be a positive number: '").append(v).append("'");
    bad(uri, what);
  }
  return out;
}

PanTiltMode to_mode(std::string_view uri, const std::string& v) {
  if (v == "velocity") return PanTiltMode::kVelocity;
  if (v == "position") return PanTiltMode::kPosition;
  bad(uri, "'mode' must be velocity or position, got '" + v + "'");
}

// What the driver's transport passes through before the driver gets it (identity for real
// units; the devsim forms count the bytes the driver writes, for the lockstep clock).
using TransportWrap = std::function<std::unique_ptr<Transport>(std::unique_ptr<Transport>)>;

std::unique_ptr<PanTiltDevice> make_driver(std::string_view uri, std::string_view name,
                                           const std::optional<PanTiltLimits>& host_limits, const DriverDefaults& defaults,
                                           const TransportWrap& wrap);

// The driver on the simulator's pty, its transport counting into `written`; its URI errors
// are reported against the devsim URI.
std::unique_ptr<PanTiltDevice> inner_driver(std::string_view uri, const std::string& driver_uri, std::string_view name,
                                            const std::optional<PanTiltLimits>& host_limits, const DriverDefaults& defaults,
                                            const std::shared_ptr<std::atomic<std::uint64_t>>& written,
                                            const devsim::PtySimulator& simulator) {
  // The driver is destroyed before its simulator (DevsimPanTilt), so the pointer outlives it.
  const devsim::PtySimulator* sim = &simulator;
  try {
    return make_driver(driver_uri, name, host_limits, defaults, [&written, sim](std::unique_ptr<Transport> t) -> std::unique_ptr<Transport> {
      return std::make_unique<devsim::CountingTransport>(std::move(t), written, [sim] { return sim->bytes_received(); });
    });
  } catch (const std::invalid_argument& e) {
    bad(uri, std::string("driver on the simulator's pty: ") + e.what());
  }
}

// devsim+<scheme>:?<query>: the simulator on a pty and the <scheme>: driver on its slave.
std::unique_ptr<PanTiltDevice> make_devsim(std::string_view uri, const std::string& inner, std::string_view rest,
                                           std::string_view name, const std::optional<PanTiltLimits>& host_limits,
                                           const DriverDefaults& defaults) {
  // The link-fault keys are the simulator's (hw/devsim/link_fault_schedule.hpp); the rest
  // goes to the driver, which rejects what it does not know.
  std::map<std::string, std::string> keys = internal::split_uri_query(uri, rest);
  if (!rest.empty()) bad(uri, "a devsim+ URI takes no device path (the simulator's pty is used)");
  const devsim::LinkFaultSchedule faults = devsim::LinkFaultSchedule::take_from(keys, uri);
  std::string remaining;
  for (const auto& [k, v] : keys) remaining.append(remaining.empty() ? "" : "&").append(k).append("=").append(v);
  const std::string_view query = remaining;
  std::string suffix;  // built by append: GCC 12 warns falsely (-Wrestrict) on "?" + string
  if (!query.empty()) suffix.append("?").append(query);
  const auto with_faults = [&faults](devsim::PtySimulator& sim) {
    if (faults.any()) sim.set_fault_schedule(faults);
  };
  if (inner == "dynamixel") {
    devsim::DynamixelSimConfig c;
    // The driver parses and range-checks 'ids'; the simulator needs the same two IDs.
    std::uint8_t pan_id = 1, tilt_id = 2;
    // The simulator's own keys (its motion model) are taken out; the rest goes to the driver.
    std::string driver_query;
    for (std::string_view q = query; !q.empty();) {
      const auto amp = q.find('&');
      const std::string_view kv = q.substr(0, amp);
      q = amp == std::string_view::npos ? std::string_view{} : q.substr(amp + 1);
      if (kv.substr(0, 17) == "sim_accel_rad_s2=") {
        // rad/s^2 -> velocity units (0.229 rpm) per second
        c.accel = to_positive_double(uri, "sim_accel_rad_s2", kv.substr(17)) / dynamixel::xseries::kRadPerSecPerUnit;
        continue;
      }
      if (kv.substr(0, 18) == "sim_position_gain=") {
        c.position_gain = to_positive_double(uri, "sim_position_gain", kv.substr(18));
        continue;
      }
      if (!driver_query.empty()) driver_query.append("&");
      driver_query.append(kv);
      if (kv.substr(0, 4) == "ids=") {
        const std::string_view ids = kv.substr(4);
        const auto comma = ids.find(',');
        if (comma == std::string_view::npos) bad(uri, "'ids' must be 'pan,tilt', got '" + std::string(ids) + "'");
        const long p = to_long(uri, "ids", ids.substr(0, comma)), t = to_long(uri, "ids", ids.substr(comma + 1));
        if (p < 0 || p > 252 || t < 0 || t > 252) bad(uri, "'ids' must be 0..252");
        pan_id = static_cast<std::uint8_t>(p);
        tilt_id = static_cast<std::uint8_t>(t);
      }
    }
    suffix.clear();
    if (!driver_query.empty()) suffix.append("?").append(driver_query);
    c.ids = {pan_id, tilt_id};
    c.initial_positions = {dynamixel::xseries::kCenterCount, dynamixel::xseries::kCenterCount};
    // Current X430 firmware (v45+ has Fast Sync Read): the driver's default (auto) uses it.
    c.firmware = 46;
    c.fast_sync_read = true;
    auto simulator = std::make_shared<devsim::DynamixelSimulator>(c);
    with_faults(*simulator);
    auto written = std::make_shared<std::atomic<std::uint64_t>>(0);
    auto driver = inner_driver(uri, "dynamixel:" + simulator->port() + suffix, name, host_limits, defaults, written, *simulator);
    auto angles = std::make_shared<sim::DynamixelSimAngles>(simulator, pan_id, tilt_id, dynamixel::xseries::kCenterCount);
    return std::make_unique<devsim::DevsimPanTilt>(std::move(simulator), std::move(driver), std::move(angles), std::move(written));
  }
  if (inner == "ptu") {
    const devsim::PtuSimConfig c;
    auto simulator = std::make_shared<devsim::PtuSimulator>(c);
    with_faults(*simulator);
    auto written = std::make_shared<std::atomic<std::uint64_t>>(0);
    auto driver = inner_driver(uri, "ptu:" + simulator->port() + suffix, name, host_limits, defaults, written, *simulator);
    auto angles = std::make_shared<sim::PtuSimAngles>(simulator, c.pan_resolution, c.tilt_resolution);
    return std::make_unique<devsim::DevsimPanTilt>(std::move(simulator), std::move(driver), std::move(angles), std::move(written));
  }
  bad(uri, "unknown scheme 'devsim+" + inner + "' (devsim+dynamixel:, devsim+ptu:)");
}

std::unique_ptr<PanTiltDevice> make_driver(std::string_view uri, std::string_view name,
                                           const std::optional<PanTiltLimits>& host_limits, const DriverDefaults& defaults,
                                           const TransportWrap& wrap) {
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos) bad(uri, "missing scheme (ptu:, ptu+tcp:, dynamixel:, visca:, visca-ip:, devsim+dynamixel:, devsim+ptu:, devsim+visca:, devsim+visca-ip:)");
  const std::string scheme(uri.substr(0, colon));
  if (scheme.rfind("devsim+", 0) == 0) return make_devsim(uri, scheme.substr(7), uri.substr(colon + 1), name, host_limits, defaults);
  std::string_view rest = uri.substr(colon + 1);
  std::map<std::string, std::string> q = internal::split_uri_query(uri, rest);
  auto take = [&](const std::string& key) { return internal::take_uri_key(q, key); };
  const std::string mode = take("mode");
  const std::string timeout = take("timeout_ms");

  std::unique_ptr<PanTiltDevice> dev;
  if (scheme == "ptu" || scheme == "ptu+tcp") {
    ptu::PtuConfig c;
    c.name = std::string(name);
    if (!mode.empty()) c.mode = to_mode(uri, mode);
    if (!timeout.empty()) c.command_timeout = internal::uri_timeout_ms(uri, "timeout_ms", timeout);
    c.command_timeout = defaults.floored(c.command_timeout);
    const std::string accel = take("accel");
    if (!accel.empty()) c.acceleration_rad_s2 = to_positive_double(uri, "accel", accel);
    std::unique_ptr<Transport> t;
    if (scheme == "ptu") {
      const std::string baud = take("baud");
      if (rest.empty()) bad(uri, "missing serial device path");
      t = std::make_unique<SerialTransport>(SerialConfig{std::string(rest), baud.empty() ? 38400u : static_cast<std::uint32_t>(to_long(uri, "baud", baud)), false});
    } else {
      if (rest.substr(0, 2) == "//") rest.remove_prefix(2);
      const auto pc = rest.rfind(':');
      if (pc == std::string_view::npos) bad(uri, "missing ':port'");
      const long port = to_long(uri, "port", rest.substr(pc + 1));
      if (port <= 0 || port > 65535) bad(uri, "port out of range");
      t = std::make_unique<TcpTransport>(TcpConfig{std::string(rest.substr(0, pc)), static_cast<std::uint16_t>(port), std::chrono::milliseconds(1000)});
    }
    if (!q.empty()) bad(uri, "unknown key '" + q.begin()->first + "'");
    dev = std::make_unique<ptu::PtuDevice>(wrap(std::move(t)), c);
  } else if (scheme == "dynamixel") {
    dynamixel::DynamixelPanTiltConfig c;
    c.name = std::string(name);
    if (host_limits) {
      c.pan_min = host_limits->pan_min;
      c.pan_max = host_limits->pan_max;
      c.tilt_min = host_limits->tilt_min;
      c.tilt_max = host_limits->tilt_max;
      c.rate_limit = std::max(host_limits->pan_rate_max, host_limits->tilt_rate_max);
    }
    if (!mode.empty()) c.mode = to_mode(uri, mode);
    if (!timeout.empty()) c.timeout = internal::uri_timeout_ms(uri, "timeout_ms", timeout);
    c.timeout = defaults.floored(c.timeout);
    const std::string baud = take("baud");
    const std::string ids = take("ids");
    const std::string wd = take("watchdog_ms");
    if (!wd.empty()) c.watchdog = std::chrono::milliseconds(to_long(uri, "watchdog_ms", wd));
    const std::string fast = take("fast_sync_read");
    if (fast == "on") c.fast_sync_read = dynamixel::FastSyncRead::kOn;
    else if (fast == "off") c.fast_sync_read = dynamixel::FastSyncRead::kOff;
    else if (!fast.empty() && fast != "auto") bad(uri, "'fast_sync_read' must be auto, on or off, got '" + fast + "'");
    c.serial_port = std::string(rest);
    if (!ids.empty()) {
      const auto comma = ids.find(',');
      if (comma == std::string::npos) bad(uri, "'ids' must be 'pan,tilt', got '" + ids + "'");
      const long p = to_long(uri, "ids", std::string_view(ids).substr(0, comma));
      const long t = to_long(uri, "ids", std::string_view(ids).substr(comma + 1));
      if (p < 0 || p > 252 || t < 0 || t > 252) bad(uri, "'ids' must be 0..252");
      c.pan_id = static_cast<std::uint8_t>(p);
      c.tilt_id = static_cast<std::uint8_t>(t);
    }
    if (rest.empty()) bad(uri, "missing serial device path");
    if (!q.empty()) bad(uri, "unknown key '" + q.begin()->first + "'");
    auto t = std::make_unique<SerialTransport>(
        SerialConfig{std::string(rest), baud.empty() ? 57600u : static_cast<std::uint32_t>(to_long(uri, "baud", baud)), false});
    dev = std::make_unique<dynamixel::DynamixelPanTilt>(wrap(std::move(t)), c);
  } else {
    bad(uri, "unknown scheme '" + scheme + "' (ptu:, ptu+tcp:, dynamixel:, visca:, visca-ip:, devsim+dynamixel:, devsim+ptu:, devsim+visca:, devsim+visca-ip:)");
  }
  return dev;
}

}  // namespace

std::unique_ptr<PanTiltDevice> make_pan_tilt(std::string_view uri, std::string_view name,
                                             const std::optional<PanTiltLimits>& host_limits, const DriverDefaults& defaults) {
  if (visca::is_visca_uri(uri)) return visca::make_visca_pan_tilt(uri, name, defaults);
  return make_driver(uri, name, host_limits, defaults, [](std::unique_ptr<Transport> t) { return t; });
}

}  // namespace saccade::hw
