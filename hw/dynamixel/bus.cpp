// Input is flushed before every transaction: on a half-duplex bus anything still buffered
// belongs to an earlier exchange that has already been given up on.
#include "hw/dynamixel/bus.hpp"

#include <algorithm>

namespace saccade::hw::dynamixel {

Status Bus::send(std::uint8_t id, Instruction inst, std::span<const std::uint8_t> params) {
  (void)transport_.flush();
  decoder_.clear();
  const std::size_t n = encode_packet(id, static_cast<std::uint8_t>(inst), params, tx_);
  if (n == 0) return Status::error("dynamixel: packet too large");
  const IoResult w = transport_.write_all(std::span<const std::uint8_t>(tx_.data(), n), timeout_);
  if (w.code == IoCode::kTimeout) {
    ++counters_.timeouts;
    return Status::error("dynamixel: write timeout");
  }
  if (!w.ok()) return Status::deactivate("dynamixel: link lost");
  return Status::success();
}

Status Bus::receive(ReplyDeadline& deadline) {
  for (;;) {
    const DecodeResult d = decoder_.next(packet_);
    if (d == DecodeResult::kPacket) {
      if (packet_.is_status()) {
        deadline = ReplyDeadline::after(timeout_);
        return Status::success();
      }
      continue;  // an instruction packet: our own echo on a loop-back adapter
    }
    if (d == DecodeResult::kCrcError) {
      ++counters_.crc_errors;
      continue;
    }
    const IoResult r = deadline.read(transport_, rx_);
    if (r.code == IoCode::kTimeout) {
      ++counters_.timeouts;
      return Status::error("dynamixel: status timeout");
    }
    if (!r.ok()) return Status::deactivate("dynamixel: link lost");
    decoder_.feed(std::span<const std::uint8_t>(rx_.data(), r.bytes));
  }
}

Status Bus::check_error(std::uint8_t error) {
  if (error == 0) return Status::success();
  ++counters_.device_errors;
  last_error_ = error;
  if (hardware_alert(error)) return Status::deactivate("dynamixel: hardware alert");
  return Status::error(error_text(error_number(error)));
}

Status Bus::transact(std::uint8_t id, Instruction inst, std::span<const std::uint8_t> params) {
  Status s = send(id, inst, params);
  if (!s.ok()) return s;
  ReplyDeadline deadline = ReplyDeadline::after(timeout_);
  for (;;) {
    s = receive(deadline);
    if (!s.ok()) return s;
    if (packet_.id == id) return check_error(packet_.error());
    ++counters_.stale_packets;
  }
}

Status Bus::ping(std::uint8_t id, std::uint16_t& model, std::uint8_t& firmware) {
  const Status s = transact(id, Instruction::kPing, {});
  if (!s.ok()) return s;
  if (packet_.params().size() != 3) return Status::error("dynamixel: malformed ping status");
  model = get_u16(packet_.params().data());
  firmware = packet_.params()[2];
  return s;
}

Status Bus::read(std::uint8_t id, std::uint16_t address, std::span<std::uint8_t> out) {
  std::array<std::uint8_t, 4> p{};
  put_u16(&p[0], address);
  put_u16(&p[2], static_cast<std::uint16_t>(out.size()));
  const Status s = transact(id, Instruction::kRead, p);
  if (packet_.params().size() == out.size()) std::copy(packet_.params().begin(), packet_.params().end(), out.begin());
  else if (s.ok()) return Status::error("dynamixel: read status has the wrong length");
  return s;
}

Status Bus::write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data) {
  if (data.size() + 2 > params_.size()) return Status::error("dynamixel: packet too large");
  put_u16(&params_[0], address);
  std::copy(data.begin(), data.end(), params_.begin() + 2);
  return transact(id, Instruction::kWrite, std::span<const std::uint8_t>(params_.data(), data.size() + 2));
}

Status Bus::write_u32(std::uint8_t id, std::uint16_t address, std::uint32_t v) {
  std::array<std::uint8_t, 4> b{};
  put_u32(b.data(), v);
  return write(id, address, b);
}

Status Bus::reboot(std::uint8_t id) { return transact(id, Instruction::kReboot, {}); }

Status Bus::sync_write(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                       std::span<const std::uint8_t> data) {
  const std::size_t n = 4 + ids.size() * (1u + length);
  if (data.size() != ids.size() * length || n > params_.size()) return Status::error("dynamixel: bad sync write size");
  put_u16(&params_[0], address);
  put_u16(&params_[2], length);
  std::size_t k = 4;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    params_[k++] = ids[i];
    std::copy_n(data.begin() + static_cast<std::ptrdiff_t>(i * length), length, params_.begin() + static_cast<std::ptrdiff_t>(k));
    k += length;
  }
  return send(kBroadcastId, Instruction::kSyncWrite, std::span<const std::uint8_t>(params_.data(), n));
}

Status Bus::sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                      std::span<std::uint8_t> out) {
  if (ids.size() > kMaxIds || out.size() != ids.size() * length) return Status::error("dynamixel: bad sync read size");
  std::array<std::uint8_t, 4 + kMaxIds> p{};
  put_u16(&p[0], address);
  put_u16(&p[2], length);
  std::copy(ids.begin(), ids.end(), p.begin() + 4);
  Status s = send(kBroadcastId, Instruction::kSyncRead, std::span<const std::uint8_t>(p.data(), 4 + ids.size()));
  if (!s.ok()) return s;
  std::array<bool, kMaxIds> got{};
  std::size_t remaining = ids.size();
  Status worst = Status::success();
  ReplyDeadline deadline = ReplyDeadline::after(timeout_);
  while (remaining > 0) {
    s = receive(deadline);
    if (!s.ok()) return s;
    const auto it = std::find(ids.begin(), ids.end(), packet_.id);
    const auto i = static_cast<std::size_t>(it - ids.begin());
    if (it == ids.end() || got[i] || packet_.params().size() != length) {
      ++counters_.stale_packets;
      continue;
    }
    got[i] = true;
    --remaining;
    std::copy(packet_.params().begin(), packet_.params().end(), out.begin() + static_cast<std::ptrdiff_t>(i * length));
    const Status e = check_error(packet_.error());
    if (e.code == StatusCode::kDeactivate || (worst.ok() && !e.ok())) worst = e;
  }
  return worst;
}

Status Bus::fast_sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                           std::span<std::uint8_t> out) {
  if (ids.empty() || ids.size() > kMaxIds || out.size() != ids.size() * length ||
      fast_sync_read_payload_size(ids.size(), length) > kMaxPayload) {
    return Status::error("dynamixel: bad fast sync read size");
  }
  std::array<std::uint8_t, 4 + kMaxIds> p{};
  put_u16(&p[0], address);
  put_u16(&p[2], length);
  std::copy(ids.begin(), ids.end(), p.begin() + 4);
  Status s = send(kBroadcastId, Instruction::kFastSyncRead, std::span<const std::uint8_t>(p.data(), 4 + ids.size()));
  if (!s.ok()) return s;
  // The one status is unstuffed; late statuses of other transactions (other IDs) are dropped.
  decoder_.set_unstuffing(false);
  ReplyDeadline deadline = ReplyDeadline::after(timeout_);
  for (;;) {
    s = receive(deadline);
    if (!s.ok()) break;
    if (packet_.id != kBroadcastId) {
      ++counters_.stale_packets;
      continue;
    }
    break;
  }
  decoder_.set_unstuffing(true);
  if (!s.ok()) return s;
  if (packet_.payload_size != fast_sync_read_payload_size(ids.size(), length)) {
    ++counters_.stale_packets;
    return Status::error("dynamixel: fast sync read status has the wrong length");
  }
  std::array<bool, kMaxIds> got{};
  Status worst = Status::success();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::size_t at = fast_sync_read_slot(k, length);
    const std::uint8_t error = packet_.payload[at], id = packet_.payload[at + 1];
    const auto it = std::find(ids.begin(), ids.end(), id);
    const auto i = static_cast<std::size_t>(it - ids.begin());
    if (it == ids.end() || got[i]) return Status::error("dynamixel: fast sync read status names an unexpected ID");
    got[i] = true;
    std::copy_n(packet_.payload.begin() + static_cast<std::ptrdiff_t>(at + 2), length,
                out.begin() + static_cast<std::ptrdiff_t>(i * length));
    const Status e = check_error(error);
    if (e.code == StatusCode::kDeactivate || (worst.ok() && !e.ok())) worst = e;
  }
  return worst;
}

}  // namespace saccade::hw::dynamixel
