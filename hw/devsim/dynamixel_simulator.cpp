// Watchdog behaviour modelled on the X-series description: with Bus Watchdog > 0 and torque
// on, silence longer than value x 20 ms stops the servo and sets the item to 0xFF; goal writes
// then fail (this simulator answers "result fail") until 0 is written to the watchdog.
#include "hw/devsim/dynamixel_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hw/dynamixel/x_series.hpp"
#include "model/imperfections/backlash.hpp"

namespace saccade::hw::devsim {

namespace dx = dynamixel;
namespace xs = dynamixel::xseries;

DynamixelSimulator::DynamixelSimulator(DynamixelSimConfig config) : config_(std::move(config)) {
  for (std::size_t i = 0; i < config_.ids.size(); ++i) {
    const std::uint8_t id = config_.ids[i];
    const std::int32_t p0 = i < config_.initial_positions.size() ? config_.initial_positions[i] : 2048;
    Servo s;
    s.id = id;
    dx::put_u16(&s.table[xs::kModelNumber], config_.model);
    s.table[6] = config_.firmware;
    s.table[7] = id;
    s.table[xs::kReturnDelayTime] = 250;
    s.table[xs::kOperatingMode] = xs::kModePosition;
    dx::put_u32(&s.table[xs::kVelocityLimit], 330);
    dx::put_u32(&s.table[xs::kMaxPositionLimit], 4095);
    dx::put_u32(&s.table[xs::kMinPositionLimit], 0);
    s.pos = s.load = p0;
    dx::put_u32(&s.table[xs::kGoalPosition], static_cast<std::uint32_t>(p0));
    dx::put_u32(&s.table[xs::kPresentPosition], static_cast<std::uint32_t>(p0));
    servos_.push_back(s);
  }
  start();
}

DynamixelSimulator::~DynamixelSimulator() { stop(); }

DynamixelSimulator::Servo* DynamixelSimulator::find(std::uint8_t id) {
  for (auto& s : servos_) if (s.id == id) return &s;
  return nullptr;
}
const DynamixelSimulator::Servo* DynamixelSimulator::find(std::uint8_t id) const {
  for (const auto& s : servos_) if (s.id == id) return &s;
  return nullptr;
}

std::uint32_t DynamixelSimulator::table_u32(std::uint8_t id, std::uint16_t address) const {
  std::lock_guard l(mutex_);
  const Servo* s = find(id);
  return s ? dx::get_u32(&s->table[address]) : 0;
}
std::uint8_t DynamixelSimulator::table_u8(std::uint8_t id, std::uint16_t address) const {
  std::lock_guard l(mutex_);
  const Servo* s = find(id);
  return s ? s->table[address] : 0;
}
void DynamixelSimulator::set_position(std::uint8_t id, double counts) {
  std::lock_guard l(mutex_);
  Servo* s = find(id);
  if (!s) throw std::invalid_argument("DynamixelSimulator::set_position: no servo with ID " + std::to_string(id));
  s->pos = s->load = counts;
  s->vel = s->load_vel = 0.0;
  const auto c = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(counts)));
  dx::put_u32(&s->table[xs::kPresentPosition], c);
  dx::put_u32(&s->table[xs::kGoalPosition], c);
}

double DynamixelSimulator::position(std::uint8_t id) const {
  std::lock_guard l(mutex_);
  const Servo* s = find(id);
  return s ? s->pos : 0.0;
}
double DynamixelSimulator::velocity(std::uint8_t id) const {
  std::lock_guard l(mutex_);
  const Servo* s = find(id);
  return s ? s->vel : 0.0;
}
double DynamixelSimulator::load_position(std::uint8_t id) const {
  std::lock_guard l(mutex_);
  const Servo* s = find(id);
  return s ? s->load : 0.0;
}
double DynamixelSimulator::load_velocity(std::uint8_t id) const {
  std::lock_guard l(mutex_);
  const Servo* s = find(id);
  return s ? s->load_vel : 0.0;
}
void DynamixelSimulator::set_backlash(double width) {
  if (!(std::isfinite(width) && width >= 0.0)) throw std::invalid_argument("DynamixelSimulator: backlash must be finite and >= 0 counts");
  std::lock_guard l(mutex_);
  play_ = width;
  for (auto& s : servos_) {
    s.load = s.pos;
    s.load_vel = 0.0;
  }
}
bool DynamixelSimulator::watchdog_tripped(std::uint8_t id) const {
  std::lock_guard l(mutex_);
  const Servo* s = find(id);
  return s && s->watchdog_tripped;
}
void DynamixelSimulator::raise_hardware_alert(std::uint8_t id) {
  std::lock_guard l(mutex_);
  if (Servo* s = find(id)) {
    s->alert = true;
    s->table[xs::kTorqueEnable] = 0;
    s->table[xs::kHardwareErrorStatus] = 0x20;  // overload bit
  }
}
void DynamixelSimulator::freeze(std::uint8_t id, bool frozen) {
  std::lock_guard l(mutex_);
  if (Servo* s = find(id)) s->frozen = frozen;
}
std::uint32_t DynamixelSimulator::instructions() const {
  std::lock_guard l(mutex_);
  return instructions_;
}

void DynamixelSimulator::status(const Servo& s, std::uint8_t error, std::span<const std::uint8_t> params) {
  std::array<std::uint8_t, dx::kMaxPayload> body{};
  body[0] = static_cast<std::uint8_t>(error | (s.alert ? 0x80 : 0));
  std::copy(params.begin(), params.end(), body.begin() + 1);
  std::array<std::uint8_t, dx::kMaxPacketSize> out{};
  const std::size_t n = dx::encode_packet(s.id, static_cast<std::uint8_t>(dx::Instruction::kStatus),
                                          std::span<const std::uint8_t>(body.data(), params.size() + 1), out);
  reply(std::span<const std::uint8_t>(out.data(), n));
}

void DynamixelSimulator::fast_sync_read_status(std::uint16_t address, std::uint16_t length,
                                               std::span<const std::uint8_t> ids) {
  // Every listed servo takes part (a missing or out-of-range one would break the chain on a
  // real bus too: then nobody answers and the host times out).
  for (auto id : ids) {
    const Servo* s = find(id);
    if (!s || address + length > s->table.size()) return;
  }
  std::array<std::uint8_t, dx::kMaxPacketSize> out{0xFF, 0xFF, 0xFD, 0x00, dx::kBroadcastId};
  const std::size_t n = ids.size();
  const std::size_t packet = dx::kHeaderSize + 1 + dx::fast_sync_read_payload_size(n, length) + 2;
  if (packet > out.size()) return;
  dx::put_u16(&out[5], static_cast<std::uint16_t>(n * (length + 4u) + 1u));
  std::size_t k = dx::kHeaderSize;
  out[k++] = static_cast<std::uint8_t>(dx::Instruction::kStatus);
  for (std::size_t i = 0; i < n; ++i) {
    const Servo& s = *find(ids[i]);
    if (i > 0) {
      // The CRC so far, as servo i continues the packet servo i - 1 has sent.
      dx::put_u16(&out[k], dx::crc16(std::span<const std::uint8_t>(out.data(), k)));
      k += 2;
    }
    out[k++] = s.alert ? 0x80 : 0x00;
    out[k++] = s.id;
    std::copy_n(s.table.begin() + address, length, out.begin() + static_cast<std::ptrdiff_t>(k));
    k += length;
  }
  dx::put_u16(&out[k], dx::crc16(std::span<const std::uint8_t>(out.data(), k)));
  k += 2;
  reply(std::span<const std::uint8_t>(out.data(), k));
}

std::uint8_t DynamixelSimulator::write_table(Servo& s, std::uint16_t address, std::span<const std::uint8_t> data) {
  if (address + data.size() > s.table.size()) return 7;
  if (address < xs::kEepromEnd && s.table[xs::kTorqueEnable] != 0) return 7;  // ROM lock
  if (s.alert && address == xs::kTorqueEnable && !data.empty() && data[0] != 0) return 1;
  const bool goal = address <= xs::kGoalPosition + 3 && address + data.size() > xs::kGoalVelocity;
  if (s.watchdog_tripped && goal) return 1;
  if (address == xs::kBusWatchdog && !data.empty() && data[0] == 0) s.watchdog_tripped = false;
  std::copy(data.begin(), data.end(), s.table.begin() + address);
  return 0;
}

void DynamixelSimulator::handle(const dx::Packet& p) {
  ++instructions_;
  since_rx_ = 0.0;
  const auto ip = p.instruction_params();
  const bool broadcast = p.id == dx::kBroadcastId;
  switch (static_cast<dx::Instruction>(p.instruction)) {
    case dx::Instruction::kPing:
      for (auto& s : servos_) {
        if (broadcast || s.id == p.id) {
          std::array<std::uint8_t, 3> prm{s.table[0], s.table[1], s.table[6]};
          status(s, 0, prm);
        }
      }
      return;
    case dx::Instruction::kRead: {
      Servo* s = find(p.id);
      if (!s || ip.size() != 4) return;
      const std::uint16_t a = dx::get_u16(&ip[0]), n = dx::get_u16(&ip[2]);
      if (a + n > s->table.size()) return status(*s, 7, {});
      return status(*s, 0, std::span<const std::uint8_t>(s->table.data() + a, n));
    }
    case dx::Instruction::kWrite: {
      Servo* s = find(p.id);
      if (!s || ip.size() < 3) return;
      const std::uint8_t e = write_table(*s, dx::get_u16(&ip[0]), ip.subspan(2));
      return status(*s, e, {});
    }
    case dx::Instruction::kReboot: {
      Servo* s = find(p.id);
      if (!s) return;
      s->table[xs::kTorqueEnable] = 0;
      s->table[xs::kBusWatchdog] = 0;
      s->watchdog_tripped = false;
      s->alert = false;
      s->vel = 0.0;
      return status(*s, 0, {});
    }
    case dx::Instruction::kSyncWrite: {
      if (ip.size() < 4) return;
      const std::uint16_t a = dx::get_u16(&ip[0]), n = dx::get_u16(&ip[2]);
      for (std::size_t k = 4; k + 1 + n <= ip.size(); k += 1u + n) {
        if (Servo* s = find(ip[k])) (void)write_table(*s, a, ip.subspan(k + 1, n));
      }
      return;
    }
    case dx::Instruction::kSyncRead: {
      if (ip.size() < 5) return;
      const std::uint16_t a = dx::get_u16(&ip[0]), n = dx::get_u16(&ip[2]);
      for (std::size_t k = 4; k < ip.size(); ++k) {
        if (Servo* s = find(ip[k]); s && a + n <= s->table.size()) {
          status(*s, 0, std::span<const std::uint8_t>(s->table.data() + a, n));
        }
      }
      return;
    }
    case dx::Instruction::kFastSyncRead: {
      if (!config_.fast_sync_read || ip.size() < 5) return;
      return fast_sync_read_status(dx::get_u16(&ip[0]), dx::get_u16(&ip[2]), ip.subspan(4));
    }
    default: {
      if (Servo* s = find(p.id)) status(*s, 2, {});
      return;
    }
  }
}

void DynamixelSimulator::on_bytes(std::span<const std::uint8_t> bytes) {
  decoder_.feed(bytes);
  dx::Packet p;
  for (;;) {
    const auto r = decoder_.next(p);
    if (r == dx::DecodeResult::kNeedMore) break;
    if (r == dx::DecodeResult::kPacket && !p.is_status()) handle(p);
  }
}

void DynamixelSimulator::advance(double dt) {
  since_rx_ += dt;
  for (auto& s : servos_) {
    auto& t = s.table;
    const bool torque = t[xs::kTorqueEnable] != 0;
    const std::uint8_t wd = t[xs::kBusWatchdog];
    if (torque && wd > 0 && wd != 0xFF && since_rx_ > wd * xs::kWatchdogUnitSeconds) {
      s.watchdog_tripped = true;
      t[xs::kBusWatchdog] = 0xFF;
      dx::put_u32(&t[xs::kGoalVelocity], 0);
    }
    const double limit = static_cast<double>(dx::get_u32(&t[xs::kVelocityLimit]));
    double target = 0.0;
    if (torque && !s.alert && !s.frozen) {
      if (t[xs::kOperatingMode] == xs::kModeVelocity) {
        target = std::clamp(static_cast<double>(static_cast<std::int32_t>(dx::get_u32(&t[xs::kGoalVelocity]))), -limit, limit);
      } else {
        const double goal = static_cast<double>(static_cast<std::int32_t>(dx::get_u32(&t[xs::kGoalPosition])));
        const double err_counts = goal - s.load;  // the encoder is on the output shaft
        // Proportional approach capped at the velocity limit (counts -> units: 60 / (0.229 * 4096)).
        target = std::clamp(err_counts * config_.position_gain * 60.0 / (xs::kRpmPerUnit * xs::kCountsPerRev), -limit, limit);
      }
    }
    const double dv = config_.accel * dt;
    const double err = target - s.vel;
    s.vel += std::abs(err) <= dv ? err : std::copysign(dv, err);
    if (s.frozen) s.vel = 0.0;
    s.pos += s.vel * xs::kRpmPerUnit / 60.0 * xs::kCountsPerRev * dt;
    if (t[xs::kOperatingMode] == xs::kModePosition) {
      s.pos = std::clamp(s.pos, static_cast<double>(dx::get_u32(&t[xs::kMinPositionLimit])),
                         static_cast<double>(dx::get_u32(&t[xs::kMaxPositionLimit])));
    }
    if (play_ > 0.0) {
      s.load_vel = model::imperfections::play_load_rate(s.load, s.pos, s.vel, play_);
      s.load = model::imperfections::play_load_angle(s.load, s.pos, play_);
    } else {
      s.load = s.pos;
      s.load_vel = s.vel;
    }
    dx::put_u32(&t[xs::kPresentVelocity], static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(s.load_vel))));
    dx::put_u32(&t[xs::kPresentPosition], static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(s.load))));
  }
}

}  // namespace saccade::hw::devsim
