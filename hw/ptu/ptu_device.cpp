// Commands are formatted into a stack buffer with std::to_chars and every reply is parsed in
// place, so the real-time calls neither allocate nor throw. Commands end in a space, the
// delimiter the manual allows besides CR; the unit answers each command in order, which is
// what lets a batch ("PS10 TS-5 ") be matched reply by reply.
#include "hw/ptu/ptu_device.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace saccade::hw::ptu {
namespace {

constexpr double kArcsecToRad = std::numbers::pi / (180.0 * 3600.0);

/// Small fixed command buffer: "PS-12345 TS678 ".
class CommandText {
 public:
  void add(std::string_view cmd) {
    for (char c : cmd) push(c);
  }
  void add(std::string_view cmd, long value) {
    add(cmd);
    const auto r = std::to_chars(buf_.data() + size_, buf_.data() + buf_.size() - 1, value);
    size_ = static_cast<std::size_t>(r.ptr - buf_.data());
  }
  void end() { push(' '); }
  [[nodiscard]] std::string_view view() const { return {buf_.data(), size_}; }

 private:
  void push(char c) {
    if (size_ < buf_.size()) buf_[size_++] = c;
  }
  std::array<char, 96> buf_{};
  std::size_t size_ = 0;
};

}  // namespace

PtuDevice::PtuDevice(std::unique_ptr<Transport> transport, PtuConfig config)
    : PanTiltDevice(config.name), transport_(std::move(transport)), config_(std::move(config)) {
  if (!transport_) throw std::invalid_argument("ptu '" + config_.name + "': transport is null");
  if (config_.command_timeout.count() <= 0) throw std::invalid_argument("ptu '" + config_.name + "': 'command_timeout' must be > 0");
  if (config_.startup_timeout.count() <= 0) throw std::invalid_argument("ptu '" + config_.name + "': 'startup_timeout' must be > 0");
  if (config_.max_failures <= 0) throw std::invalid_argument("ptu '" + config_.name + "': 'max_failures' must be > 0");
  if (!std::isfinite(config_.acceleration_rad_s2) || config_.acceleration_rad_s2 < 0.0) {
    throw std::invalid_argument("ptu '" + config_.name + "': 'acceleration_rad_s2' must be finite and >= 0");
  }
}

PtuDevice::~PtuDevice() {
  // Last line of defence: a unit in velocity mode keeps moving until told otherwise.
  if (transport_->is_open() && link_.state != LinkState::kLost) (void)halt();
  transport_->close();
}

Status PtuDevice::fail(std::string message) {
  last_error_ = std::move(message);
  return Status::error(last_error_);
}

IoCode PtuDevice::next_line(ReplyDeadline& deadline) {
  for (;;) {
    if (rx_pos_ < rx_len_) {
      rx_pos_ += lines_.feed(std::span<const std::uint8_t>(rx_.data() + rx_pos_, rx_len_ - rx_pos_));
      if (lines_.line_ready()) return IoCode::kOk;
      continue;
    }
    const IoResult r = deadline.read(*transport_, rx_);
    if (!r.ok()) return r.code;
    rx_pos_ = 0;
    rx_len_ = r.bytes;
  }
}

Status PtuDevice::exchange(std::string_view commands, std::size_t expected, std::chrono::milliseconds timeout) {
  if (link_.state == LinkState::kClosed || link_.state == LinkState::kLost) {
    return Status::deactivate("ptu: link lost");
  }
  if (link_.state == LinkState::kResync && !resync()) {
    return link_.state == LinkState::kLost ? Status::deactivate("ptu: link lost (resync failed)")
                                           : Status::error("ptu: resynchronisation failed");
  }
  const auto* data = reinterpret_cast<const std::uint8_t*>(commands.data());
  const IoResult w = transport_->write_all(std::span<const std::uint8_t>(data, commands.size()), timeout);
  if (!w.ok()) {
    if (w.code == IoCode::kTimeout) {
      ++counters_.timeouts;
      on_event(LinkEvent::kMissed);
      return link_.state == LinkState::kLost ? Status::deactivate("ptu: link lost (write timeout)")
                                             : Status::error("ptu: write timeout");
    }
    on_event(LinkEvent::kIoFailure);
    return Status::deactivate("ptu: link lost (write failed)");
  }
  std::size_t got = 0;
  ReplyDeadline deadline = ReplyDeadline::after(timeout);
  while (got < expected) {
    const IoCode c = next_line(deadline);
    if (c == IoCode::kTimeout) {
      ++counters_.timeouts;
      on_event(LinkEvent::kMissed);
      return link_.state == LinkState::kLost ? Status::deactivate("ptu: link lost (reply timeouts)")
                                             : Status::error("ptu: reply timeout");
    }
    if (c != IoCode::kOk) {
      on_event(LinkEvent::kIoFailure);
      return Status::deactivate("ptu: link lost (read failed)");
    }
    const ParsedLine parsed = parse_line(lines_.line());
    lines_.pop();
    if (parsed.noise) ++counters_.noise_lines;
    for (std::size_t i = 0; i < parsed.count; ++i) {
      const Reply& r = parsed.replies[i];
      if (r.kind == ReplyKind::kPanLimit) {
        ++pan_limit_events_;
      } else if (r.kind == ReplyKind::kTiltLimit) {
        ++tilt_limit_events_;
      } else if (got < expected) {
        answers_[got++] = Answer{r.kind, r.has_value, r.value};
        deadline = ReplyDeadline::after(timeout);
      }
    }
  }
  on_event(LinkEvent::kReplyOk);
  for (std::size_t i = 0; i < expected; ++i) {
    if (answers_[i].kind == ReplyKind::kError) {
      ++counters_.rejected;
      return Status::error("ptu: command rejected by the unit ('!')");
    }
  }
  return Status::success();
}

Status PtuDevice::query(std::string_view command, double& value, std::chrono::milliseconds timeout) {
  CommandText t;
  t.add(command);
  t.end();
  const Status s = exchange(t.view(), 1, timeout);
  if (!s.ok()) return s;
  if (!answers_[0].has_value) {
    ++counters_.bad_replies;
    on_event(LinkEvent::kMissed);
    return Status::error("ptu: reply without a value");
  }
  value = answers_[0].value;
  return Status::success();
}

bool PtuDevice::resync() {
  // The probe's answer (the pan resolution, a decimal) cannot be a late position or speed
  // reply, so every line before it is stale and is dropped.
  (void)transport_->flush();
  rx_pos_ = rx_len_ = 0;
  lines_.clear();
  static constexpr std::string_view kProbe = "PR ";
  const IoResult w = transport_->write_all(
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(kProbe.data()), kProbe.size()),
      config_.command_timeout);
  if (!w.ok()) {
    on_event(w.code == IoCode::kTimeout ? LinkEvent::kMissed : LinkEvent::kIoFailure);
    return false;
  }
  ReplyDeadline deadline = ReplyDeadline::after(config_.command_timeout);
  for (;;) {
    const IoCode c = next_line(deadline);
    if (c == IoCode::kTimeout) {
      ++counters_.timeouts;
      on_event(LinkEvent::kMissed);
      return false;
    }
    if (c != IoCode::kOk) {
      on_event(LinkEvent::kIoFailure);
      return false;
    }
    const ParsedLine parsed = parse_line(lines_.line());
    lines_.pop();
    if (parsed.noise) ++counters_.noise_lines;
    for (std::size_t i = 0; i < parsed.count; ++i) {
      const Reply& r = parsed.replies[i];
      if (r.kind == ReplyKind::kPanLimit) ++pan_limit_events_;
      if (r.kind == ReplyKind::kTiltLimit) ++tilt_limit_events_;
      if (r.kind == ReplyKind::kSuccess && r.has_value &&
          std::abs(r.value - params_.pan_resolution_arcsec) <= 1e-9 * std::abs(params_.pan_resolution_arcsec)) {
        ++counters_.resyncs;
        link_ = Link{LinkState::kOnline, 0};
        return true;
      }
    }
  }
}

Status PtuDevice::startup_modes() {
  // ED first: until it is processed the unit may echo, which the parser tolerates.
  for (std::string_view cmd : {std::string_view("ED "), std::string_view("FT ")}) {
    const Status s = exchange(cmd, 1, config_.startup_timeout);
    if (!s.ok()) return fail(std::string("ptu '") + name() + "': start-up command '" + std::string(cmd) + "' failed: " + std::string(s.message));
  }
  const std::string_view mode_cmd = config_.mode == PanTiltMode::kVelocity ? "CV " : "CI ";
  const Status s = exchange(mode_cmd, 1, config_.startup_timeout);
  if (!s.ok()) return fail(std::string("ptu '") + name() + "': start-up command '" + std::string(mode_cmd) + "' failed: " + std::string(s.message));
  return Status::success();
}

Status PtuDevice::program_acceleration() {
  if (!(config_.acceleration_rad_s2 > 0.0)) return Status::success();
  const long pan = std::max(1L, std::lround(config_.acceleration_rad_s2 / pan_step_));
  const long tilt = std::max(1L, std::lround(config_.acceleration_rad_s2 / tilt_step_));
  CommandText t;
  t.add("PA", pan);
  t.end();
  t.add("TA", tilt);
  t.end();
  Status s = exchange(t.view(), 2, config_.startup_timeout);
  if (!s.ok()) {
    return fail(std::string("ptu '") + name() + "': setting the acceleration (" + std::string(t.view()) + ") failed: " +
                std::string(s.message));
  }
  double pa = 0.0, ta = 0.0;
  s = query("PA", pa, config_.startup_timeout);
  if (s.ok()) s = query("TA", ta, config_.startup_timeout);
  if (!s.ok()) return fail(std::string("ptu '") + name() + "': start-up query 'PA'/'TA' failed: " + std::string(s.message));
  params_.pan_acceleration = std::lround(pa);
  params_.tilt_acceleration = std::lround(ta);
  if (params_.pan_acceleration != pan || params_.tilt_acceleration != tilt) {
    return fail(std::string("ptu '") + name() + "': the unit reports acceleration PA " + std::to_string(params_.pan_acceleration) +
                " TA " + std::to_string(params_.tilt_acceleration) + " positions/s^2 after PA" + std::to_string(pan) + " TA" +
                std::to_string(tilt));
  }
  return Status::success();
}

Status PtuDevice::on_configure() {
  const Status o = transport_->open();
  if (!o.ok()) return fail(std::string("ptu '") + name() + "': cannot open " + std::string(transport_->describe()) + ": " + std::string(o.message));
  (void)transport_->flush();
  rx_pos_ = rx_len_ = 0;
  lines_.clear();
  link_ = next_link(Link{}, LinkEvent::kStarted, config_.max_failures);
  Status s = startup_modes();
  if (!s.ok()) {
    transport_->close();
    link_ = Link{};
    return s;
  }
  struct Item {
    std::string_view cmd;
    double value = 0.0;
  };
  std::array<Item, 10> items{{{"PR", 0}, {"TR", 0}, {"PN", 0}, {"PX", 0}, {"TN", 0}, {"TX", 0}, {"PU", 0}, {"TU", 0}, {"PL", 0}, {"TL", 0}}};
  for (auto& it : items) {
    s = query(it.cmd, it.value, config_.startup_timeout);
    if (!s.ok()) {
      transport_->close();
      link_ = Link{};
      return fail(std::string("ptu '") + name() + "': start-up query '" + std::string(it.cmd) + "' failed: " + std::string(s.message));
    }
  }
  params_.pan_resolution_arcsec = items[0].value;
  params_.tilt_resolution_arcsec = items[1].value;
  params_.pan_min = std::lround(items[2].value);
  params_.pan_max = std::lround(items[3].value);
  params_.tilt_min = std::lround(items[4].value);
  params_.tilt_max = std::lround(items[5].value);
  params_.pan_speed_max = std::lround(items[6].value);
  params_.tilt_speed_max = std::lround(items[7].value);
  params_.pan_speed_min = std::lround(items[8].value);
  params_.tilt_speed_min = std::lround(items[9].value);
  if (!(params_.pan_resolution_arcsec > 0.0) || !(params_.tilt_resolution_arcsec > 0.0) ||
      params_.pan_min >= params_.pan_max || params_.tilt_min >= params_.tilt_max || params_.pan_speed_max <= 0 ||
      params_.tilt_speed_max <= 0) {
    transport_->close();
    link_ = Link{};
    return fail(std::string("ptu '") + name() + "': implausible resolution, limits or speed bounds reported by the unit");
  }
  pan_step_ = params_.pan_resolution_arcsec * kArcsecToRad;
  tilt_step_ = params_.tilt_resolution_arcsec * kArcsecToRad;
  limits_ = PanTiltLimits{static_cast<double>(params_.pan_min) * pan_step_, static_cast<double>(params_.pan_max) * pan_step_,
                          static_cast<double>(params_.tilt_min) * tilt_step_, static_cast<double>(params_.tilt_max) * tilt_step_,
                          static_cast<double>(params_.pan_speed_max) * pan_step_,
                          static_cast<double>(params_.tilt_speed_max) * tilt_step_};
  s = program_acceleration();
  if (!s.ok()) {
    transport_->close();
    link_ = Link{};
    return s;
  }
  CommandText t;
  if (config_.mode == PanTiltMode::kVelocity) {
    t.add("PS0 TS0 ");
  } else {
    t.add("PS", params_.pan_speed_max);
    t.end();
    t.add("TS", params_.tilt_speed_max);
    t.end();
  }
  s = exchange(t.view(), 2, config_.startup_timeout);
  if (!s.ok()) {
    transport_->close();
    link_ = Link{};
    return fail(std::string("ptu '") + name() + "': initial speed command failed: " + std::string(s.message));
  }
  return Status::success();
}

Status PtuDevice::reconnect() {
  transport_->close();
  const Status o = transport_->open();
  if (!o.ok()) {
    link_ = Link{LinkState::kLost, link_.failures};
    return fail(std::string("ptu '") + name() + "': reconnect: cannot open " + std::string(transport_->describe()));
  }
  (void)transport_->flush();
  rx_pos_ = rx_len_ = 0;
  lines_.clear();
  link_ = next_link(link_, LinkEvent::kStarted, config_.max_failures);
  Status s = startup_modes();
  if (s.ok()) s = program_acceleration();
  if (s.ok()) s = halt();
  if (!s.ok()) {
    link_ = Link{LinkState::kLost, link_.failures};
    return fail(std::string("ptu '") + name() + "': reconnect failed: " + std::string(s.message));
  }
  ++counters_.reconnects;
  return Status::success();
}

Status PtuDevice::halt() { return exchange("H ", 1, config_.command_timeout); }

Status PtuDevice::on_activate() {
  if (link_.state == LinkState::kLost) {
    const Status r = reconnect();
    if (!r.ok()) return r;
  }
  if (config_.mode == PanTiltMode::kVelocity) return exchange("PS0 TS0 ", 2, config_.startup_timeout);
  return Status::success();
}

Status PtuDevice::on_deactivate() {
  if (link_.state == LinkState::kLost) {
    const Status r = reconnect();  // reconnect() ends with H
    if (!r.ok()) return fail(std::string("ptu '") + name() + "': link lost and unit could not be halted: " + last_error_);
    return Status::success();
  }
  const Status h = halt();
  if (!h.ok()) return fail(std::string("ptu '") + name() + "': halt failed: " + std::string(h.message));
  return Status::success();
}

Status PtuDevice::on_cleanup() {
  transport_->close();
  link_ = next_link(link_, LinkEvent::kClosed, config_.max_failures);
  return Status::success();
}

Status PtuDevice::on_read(PanTiltState& out) {
  const Status s = exchange("PP TP ", 2, config_.command_timeout);
  if (!s.ok()) return s;
  if (!answers_[0].has_value || !answers_[1].has_value) {
    ++counters_.bad_replies;
    on_event(LinkEvent::kMissed);
    return Status::error("ptu: position reply without a value");
  }
  out.pan = answers_[0].value * pan_step_;
  out.tilt = answers_[1].value * tilt_step_;
  out.has_rate = false;
  out.pan_rate = out.tilt_rate = 0.0;
  out.pan_limit_events = pan_limit_events_;
  out.tilt_limit_events = tilt_limit_events_;
  return Status::success();
}

Status PtuDevice::on_write_velocity(double pan_rate, double tilt_rate) {
  if (config_.mode != PanTiltMode::kVelocity) return Status::error("ptu: velocity command in position mode");
  if (!std::isfinite(pan_rate) || !std::isfinite(tilt_rate)) {
    (void)halt();
    return Status::deactivate("ptu: non-finite velocity command (unit halted)");
  }
  auto to_counts = [this](double rate, double step, long vmin, long vmax) {
    double c = std::round(rate / step);
    if (std::abs(c) > static_cast<double>(vmax)) {
      ++counters_.saturated;
      c = std::copysign(static_cast<double>(vmax), c);
    }
    if (c != 0.0 && std::abs(c) < static_cast<double>(vmin)) {
      ++counters_.dead_band;
      c = 0.0;
    }
    return static_cast<long>(c);
  };
  CommandText t;
  t.add("PS", to_counts(pan_rate, pan_step_, params_.pan_speed_min, params_.pan_speed_max));
  t.end();
  t.add("TS", to_counts(tilt_rate, tilt_step_, params_.tilt_speed_min, params_.tilt_speed_max));
  t.end();
  return exchange(t.view(), 2, config_.command_timeout);
}

Status PtuDevice::on_write_position(double pan, double tilt) {
  if (config_.mode != PanTiltMode::kPosition) return Status::error("ptu: position command in velocity mode");
  if (!std::isfinite(pan) || !std::isfinite(tilt)) {
    (void)halt();
    return Status::deactivate("ptu: non-finite position command (unit halted)");
  }
  auto to_counts = [](double angle, double step, long lo, long hi) {
    const double c = std::round(angle / step);
    return static_cast<long>(std::clamp(c, static_cast<double>(lo), static_cast<double>(hi)));
  };
  CommandText t;
  t.add("PP", to_counts(pan, pan_step_, params_.pan_min, params_.pan_max));
  t.end();
  t.add("TP", to_counts(tilt, tilt_step_, params_.tilt_min, params_.tilt_max));
  t.end();
  return exchange(t.view(), 2, config_.command_timeout);
}

}  // namespace saccade::hw::ptu
