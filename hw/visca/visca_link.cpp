// Every wait is bounded per reply (deadline renewed for each reply the request is waiting for),
// like the PTU driver; the mutex is uncontended in the fixed-rate loop (one thread reads and
// writes every device) and never allocates.
#include "hw/visca/visca_link.hpp"

#include <algorithm>
#include <stdexcept>

namespace saccade::hw::visca {

Packet version_inquiry(int address) {
  Packet p = packet_of({static_cast<std::uint8_t>(0x80 | address), 0x09, 0x00, 0x02, 0xFF});
  return p;
}

Packet version_reply(int address, std::uint16_t vendor, std::uint16_t model, std::uint16_t rom, std::uint8_t sockets) {
  return packet_of({static_cast<std::uint8_t>((address + 8) << 4), 0x50, static_cast<std::uint8_t>(vendor >> 8),
                    static_cast<std::uint8_t>(vendor & 0xFF), static_cast<std::uint8_t>(model >> 8),
                    static_cast<std::uint8_t>(model & 0x7F), static_cast<std::uint8_t>(rom >> 8),
                    static_cast<std::uint8_t>(rom & 0x7F), sockets, 0xFF});
}

ViscaLink::ViscaLink(std::unique_ptr<Transport> transport, ViscaLinkConfig config)
    : transport_(std::move(transport)), config_(std::move(config)) {
  if (!transport_) throw std::invalid_argument("visca '" + config_.name + "': transport is null");
  if (config_.address < 1 || config_.address > 7) throw std::invalid_argument("visca '" + config_.name + "': 'address' must be 1..7");
  if (config_.command_timeout.count() <= 0) throw std::invalid_argument("visca '" + config_.name + "': 'command_timeout' must be > 0");
  if (config_.startup_timeout.count() <= 0) throw std::invalid_argument("visca '" + config_.name + "': 'startup_timeout' must be > 0");
  if (config_.max_failures <= 0) throw std::invalid_argument("visca '" + config_.name + "': 'max_failures' must be > 0");
}

ViscaLink::~ViscaLink() { transport_->close(); }

Status ViscaLink::send(std::span<const std::uint8_t> packet, PayloadType ip_type, std::chrono::milliseconds timeout) {
  IoResult w;
  if (config_.framing == Framing::kIp) {
    // The control RESET is message 0; everything after it counts up from 1.
    sequence_ = ip_type == PayloadType::kControlCommand ? 0 : sequence_ + 1;
    const Datagram d = encode_ip(ip_type, sequence_, packet);
    w = transport_->write_all(d.view(), timeout);
  } else {
    w = transport_->write_all(packet, timeout);
  }
  if (w.ok()) return Status::success();
  if (w.code == IoCode::kTimeout) return missed("write timeout");
  return lost("write failed");
}

IoCode ViscaLink::receive(ReplyDeadline& deadline, Received& out) {
  for (;;) {
    if (config_.framing == Framing::kIp) {
      std::array<std::uint8_t, 64> d{};
      const IoResult r = deadline.read(*transport_, d);
      if (!r.ok()) return r.code;
      const auto m = decode_ip(std::span<const std::uint8_t>(d.data(), r.bytes));
      if (!m || (m->type != PayloadType::kReply && m->type != PayloadType::kControlReply)) {
        ++counters_.garbage;
        continue;
      }
      out.sequence = m->sequence;
      out.control = m->type == PayloadType::kControlReply;
      if (out.control) {
        out.reply = Reply{};
        out.reply.data_size = m->payload_size;
        std::copy_n(m->payload.begin(), m->payload_size, out.reply.data.begin());
        return IoCode::kOk;
      }
      const auto reply = parse_reply(m->payload_view());
      if (!reply) {
        ++counters_.garbage;
        continue;
      }
      out.reply = *reply;
      return IoCode::kOk;
    }
    if (rx_pos_ < rx_len_) {
      rx_pos_ += framer_.feed(std::span<const std::uint8_t>(rx_.data() + rx_pos_, rx_len_ - rx_pos_));
      if (!framer_.ready()) continue;
      const auto reply = parse_reply(framer_.packet());
      framer_.pop();
      if (!reply) {
        ++counters_.garbage;
        continue;
      }
      out.reply = *reply;
      out.sequence = 0;
      out.control = false;
      return IoCode::kOk;
    }
    const IoResult r = deadline.read(*transport_, rx_);
    if (!r.ok()) return r.code;
    rx_pos_ = 0;
    rx_len_ = r.bytes;
  }
}

void ViscaLink::settle(const Received& r) {
  const Reply& p = r.reply;
  if (r.control || p.socket < 1 || p.socket > kSockets) {
    ++counters_.stale;
    return;
  }
  Socket& s = sockets_[static_cast<std::size_t>(p.socket - 1)];
  const bool ip = config_.framing == Framing::kIp;
  if ((p.kind == ReplyKind::kCompletion || p.kind == ReplyKind::kError) && s.job != Job::kNone &&
      (!ip || r.sequence == s.sequence)) {
    if (p.kind == ReplyKind::kError && p.error == static_cast<std::uint8_t>(ErrorCode::kNotExecutable)) ++counters_.rejected;
    s.job = Job::kNone;
    return;
  }
  ++counters_.stale;
}

Status ViscaLink::missed(std::string_view what) {
  ++counters_.timeouts;
  on_event(LinkEvent::kMissed);
  last_error_ = "visca '" + config_.name + "': " + std::string(what);
  if (link_.state == LinkState::kLost) return Status::deactivate("visca: link lost (repeated missed replies)");
  return Status::error("visca: missed reply");
}

Status ViscaLink::lost(std::string_view what) {
  on_event(LinkEvent::kIoFailure);
  last_error_ = "visca '" + config_.name + "': " + std::string(what);
  return Status::deactivate("visca: link lost (transport failed)");
}

Status ViscaLink::guard() {
  if (link_.state == LinkState::kClosed || link_.state == LinkState::kLost) return Status::deactivate("visca: link lost");
  if (link_.state == LinkState::kResync && !resync()) {
    return link_.state == LinkState::kLost ? Status::deactivate("visca: link lost (resync failed)")
                                           : Status::error("visca: resynchronisation failed");
  }
  return Status::success();
}

bool ViscaLink::resync() {
  (void)transport_->flush();
  rx_pos_ = rx_len_ = 0;
  framer_.clear();
  if (config_.framing == Framing::kSerial) {
    const Packet probe = version_inquiry(config_.address);
    if (!send(probe.view(), PayloadType::kInquiry, config_.command_timeout).ok()) return false;
    ReplyDeadline deadline = ReplyDeadline::after(config_.command_timeout);
    for (;;) {
      Received r;
      const IoCode c = receive(deadline, r);
      if (c == IoCode::kTimeout) {
        (void)missed("resync probe timeout");
        return false;
      }
      if (c != IoCode::kOk) {
        (void)lost("read failed during resync");
        return false;
      }
      if (r.reply.kind == ReplyKind::kCompletion && r.reply.socket == 0 && r.reply.data_size == 7) break;
      ++counters_.stale;
    }
  }
  sockets_ = {};
  ++counters_.resyncs;
  link_ = Link{LinkState::kOnline, 0};
  return true;
}

Status ViscaLink::cancel(int socket, std::chrono::milliseconds timeout) {
  const Packet p = command_cancel(config_.address, socket);
  Status s = send(p.view(), PayloadType::kCommand, timeout);
  if (!s.ok()) return s;
  ++counters_.cancels;
  ReplyDeadline deadline = ReplyDeadline::after(timeout);
  for (;;) {
    Received r;
    const IoCode c = receive(deadline, r);
    if (c == IoCode::kTimeout) return missed("no answer to CommandCancel");
    if (c != IoCode::kOk) return lost("read failed");
    const Reply& p2 = r.reply;
    // Matched by socket and error code only: over IP a camera may number the answer with the
    // cancel's sequence or with the cancelled command's (the specification leaves it open).
    if (!r.control && p2.kind == ReplyKind::kError && p2.socket == socket &&
        (p2.error == static_cast<std::uint8_t>(ErrorCode::kCancelled) || p2.error == static_cast<std::uint8_t>(ErrorCode::kNoSocket))) {
      sockets_[static_cast<std::size_t>(socket - 1)] = {};
      on_event(LinkEvent::kReplyOk);
      return Status::success();
    }
    settle(r);
    deadline = ReplyDeadline::after(timeout);
  }
}

Status ViscaLink::exchange_command(const Packet& packet, Job job, bool wait_completion, std::chrono::milliseconds timeout) {
  if (job != Job::kNone) {
    for (int z = 1; z <= kSockets; ++z) {
      if (sockets_[static_cast<std::size_t>(z - 1)].job == job) {
        const Status c = cancel(z, timeout);
        if (!c.ok()) return c;
      }
    }
  }
  if (sockets_[0].job != Job::kNone && sockets_[1].job != Job::kNone) {
    const auto is_lens = [](Job j) { return j == Job::kLens || j == Job::kZoom || j == Job::kFocus; };
    const int z = is_lens(sockets_[0].job) ? 1 : is_lens(sockets_[1].job) ? 2 : 1;
    const Status c = cancel(z, timeout);
    if (!c.ok()) return c;
  }
  Status s = send(packet.view(), PayloadType::kCommand, timeout);
  if (!s.ok()) return s;
  const std::uint32_t seq = sequence_;
  const bool ip = config_.framing == Framing::kIp;
  int socket = 0;
  ReplyDeadline deadline = ReplyDeadline::after(timeout);
  for (;;) {
    Received r;
    const IoCode c = receive(deadline, r);
    if (c == IoCode::kTimeout) return missed(socket == 0 ? "no ACK" : "no completion");
    if (c != IoCode::kOk) return lost("read failed");
    const Reply& p = r.reply;
    const bool ours = !ip || r.sequence == seq;
    if (ours && socket == 0 && p.kind == ReplyKind::kAck) {
      socket = p.socket;
      sockets_[static_cast<std::size_t>(socket - 1)] = {job, seq};
      if (!wait_completion) break;
      deadline = ReplyDeadline::after(timeout);
      continue;
    }
    if (ours && socket == 0 && p.kind == ReplyKind::kError && p.socket == 0) {
      on_event(LinkEvent::kReplyOk);
      if (p.error == static_cast<std::uint8_t>(ErrorCode::kBufferFull)) {
        ++counters_.buffer_full;
        // Both sockets hold commands: free them, so the next call is accepted.
        for (int z = 1; z <= kSockets; ++z) {
          const Status cs = cancel(z, timeout);
          if (!cs.ok()) return cs;
        }
        return Status::error("visca: command buffer full (both sockets cancelled)");
      }
      ++counters_.rejected;
      last_error_ = "visca '" + config_.name + "': " + std::string(to_string(static_cast<ErrorCode>(p.error)));
      return Status::error("visca: command rejected by the camera");
    }
    if (ours && socket != 0 && p.socket == socket && (p.kind == ReplyKind::kCompletion || p.kind == ReplyKind::kError)) {
      sockets_[static_cast<std::size_t>(socket - 1)] = {};
      if (p.kind == ReplyKind::kError) {
        ++counters_.rejected;
        on_event(LinkEvent::kReplyOk);
        return Status::error("visca: command not executed");
      }
      break;
    }
    settle(r);
    deadline = ReplyDeadline::after(timeout);
  }
  on_event(LinkEvent::kReplyOk);
  return Status::success();
}

Status ViscaLink::exchange_inquiry(const Packet& packet, Reply& answer, std::chrono::milliseconds timeout) {
  Status s = send(packet.view(), PayloadType::kInquiry, timeout);
  if (!s.ok()) return s;
  const std::uint32_t seq = sequence_;
  ReplyDeadline deadline = ReplyDeadline::after(timeout);
  for (;;) {
    Received r;
    const IoCode c = receive(deadline, r);
    if (c == IoCode::kTimeout) return missed("no inquiry answer");
    if (c != IoCode::kOk) return lost("read failed");
    const bool ours = config_.framing == Framing::kSerial || r.sequence == seq;
    if (ours && !r.control && r.reply.socket == 0 &&
        (r.reply.kind == ReplyKind::kCompletion || r.reply.kind == ReplyKind::kError)) {
      if (r.reply.kind == ReplyKind::kError) {
        ++counters_.rejected;
        on_event(LinkEvent::kReplyOk);
        return Status::error("visca: inquiry rejected by the camera");
      }
      answer = r.reply;
      on_event(LinkEvent::kReplyOk);
      return Status::success();
    }
    settle(r);
    deadline = ReplyDeadline::after(timeout);
  }
}

Status ViscaLink::command(const Packet& packet, Job job, bool wait_completion) {
  const std::lock_guard lock(mutex_);
  const Status g = guard();
  if (!g.ok()) return g;
  return exchange_command(packet, job, wait_completion, config_.command_timeout);
}

Status ViscaLink::inquire(const Packet& packet, Reply& answer) {
  const std::lock_guard lock(mutex_);
  const Status g = guard();
  if (!g.ok()) return g;
  return exchange_inquiry(packet, answer, config_.command_timeout);
}

Status ViscaLink::startup() {
  (void)transport_->flush();
  rx_pos_ = rx_len_ = 0;
  framer_.clear();
  sockets_ = {};
  link_ = next_link(Link{}, LinkEvent::kStarted, config_.max_failures);
  const auto t = config_.startup_timeout;
  auto expect = [&](ReplyKind kind, Received& r) -> Status {
    ReplyDeadline deadline = ReplyDeadline::after(t);
    for (;;) {
      const IoCode c = receive(deadline, r);
      if (c != IoCode::kOk) return Status::error(c == IoCode::kTimeout ? "no answer" : "read failed");
      if (r.control && kind == ReplyKind::kAck) return Status::success();
      if (!r.control && r.reply.kind == kind) return Status::success();
      ++counters_.stale;
    }
  };
  Received r;
  if (config_.framing == Framing::kSerial) {
    Status s = send(address_set().view(), PayloadType::kCommand, t);
    if (s.ok()) s = expect(ReplyKind::kAddressSet, r);
    if (!s.ok()) return Status::error("AddressSet (88 30 01 FF) got no answer");
    if (r.reply.address - 1 < config_.address) {
      last_error_ = "visca '" + config_.name + "': AddressSet found " + std::to_string(r.reply.address - 1) +
                    " camera(s) on the chain, none at address " + std::to_string(config_.address);
      return Status::error("visca: no camera at the configured address");
    }
    s = send(if_clear_broadcast().view(), PayloadType::kCommand, t);
    if (s.ok()) s = expect(ReplyKind::kIfClear, r);
    if (!s.ok()) return Status::error("IF_Clear (88 01 00 01 FF) got no answer");
  } else {
    const std::array<std::uint8_t, 1> reset{kControlReset};
    Status s = send(reset, PayloadType::kControlCommand, t);
    if (s.ok()) s = expect(ReplyKind::kAck, r);  // a control reply
    if (!s.ok() || r.reply.data_size != 1 || r.reply.data[0] != kControlReset) {
      return Status::error("control RESET (02 00 ... 01) got no answer");
    }
    s = send(if_clear(config_.address).view(), PayloadType::kCommand, t);
    if (s.ok()) s = expect(ReplyKind::kCompletion, r);
    if (!s.ok()) return Status::error("IF_Clear (81 01 00 01 FF) got no answer");
  }
  return Status::success();
}

Status ViscaLink::acquire() {
  const std::lock_guard lock(mutex_);
  if (users_ > 0) {
    ++users_;
    return Status::success();
  }
  last_error_.clear();
  const Status o = transport_->open();
  if (!o.ok()) {
    last_error_ = "visca '" + config_.name + "': cannot open " + std::string(transport_->describe()) + ": " + std::string(o.message);
    return Status::error(last_error_);
  }
  const Status s = startup();
  if (!s.ok()) {
    if (last_error_.empty()) last_error_ = "visca '" + config_.name + "': start-up failed: " + std::string(s.message);
    transport_->close();
    link_ = Link{};
    return Status::error(last_error_);
  }
  ++users_;
  return Status::success();
}

void ViscaLink::release() {
  const std::lock_guard lock(mutex_);
  if (users_ > 0 && --users_ == 0) {
    transport_->close();
    on_event(LinkEvent::kClosed);
  }
}

Status ViscaLink::reconnect() {
  const std::lock_guard lock(mutex_);
  if (link_.state == LinkState::kOnline) return Status::success();  // the other device already did
  transport_->close();
  const Status o = transport_->open();
  Status s = o.ok() ? startup() : o;
  if (!s.ok()) {
    link_ = Link{LinkState::kLost, link_.failures};
    last_error_ = "visca '" + config_.name + "': reconnect failed: " + std::string(s.message);
    return Status::error(last_error_);
  }
  ++counters_.reconnects;
  return Status::success();
}

}  // namespace saccade::hw::visca
