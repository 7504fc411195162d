// One VISCA camera's link, shared by the devices it serves (the camera is both a pan-tilt unit
// and a zoom-focus unit: hw/visca/visca_pan_tilt.hpp, visca_zoom_focus.hpp): framing (serial
// bytes or VISCA over IP datagrams), start-up, the two command sockets, per-reply timeouts,
// resynchronisation and reconnect.
//
// Start-up (acquire() by the first device; lifecycle path):
//   serial: AddressSet 88 30 01 FF (reply 88 30 0n FF: the chain has n - 1 cameras; the
//           configured address must be one of them), IF_Clear 88 01 00 01 FF (same reply)
//   IP:     control RESET (sequence numbers back to 0), IF_Clear 81 01 00 01 FF (y0 50 FF)
// Commands (real-time path): a command is sent, its ACK y0 4z FF says it occupies socket z;
// `wait_completion` also waits for y0 5z FF (pan-tilt drive: the camera completes at once).
// A command left executing (zoom or focus direct: completion when the lens arrives) keeps its
// socket: completions that arrive during later exchanges free it. Before a job (zoom, focus,
// pan-tilt) is sent again while its previous command still holds a socket, that socket is
// cancelled (8x 2z FF; y0 6z 04 FF, or y0 6z 05 FF if it had just completed), so one job never
// holds both sockets; and when both sockets are held by other jobs, the one holding a lens job
// (whose target the next cycle sends again) is cancelled first, so a stop or a drive always
// finds a free socket. A buffer-full error (y0 60 03 FF: both sockets busy with commands the
// host does not know of, e.g. after a lost ACK) cancels both sockets and fails this call;
// the next call goes through.
// Replies are matched to requests by kind and socket; on VISCA over IP an ACK or an inquiry
// reply must also carry the request's sequence number (older ones are stale and dropped).
// Link state: hw/transport/link_state.hpp. A timeout or an unparsable reply is kMissed; in
// kResync the next call first flushes the input and (serial) sends CAM_VersionInq
// 8x 09 00 02 FF, dropping every packet until its 7-byte answer y0 50 00 20 mn pq rs tu vw FF
// arrives (no other inquiry answers with 7 bytes); the sockets are then taken as free.
// A closed peer is kIoFailure: kLost, and real-time calls return kDeactivate.
// Bytes between packets and packets without a terminator within 16 bytes are skipped up to
// the next FF (PacketFramer).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "hw/transport/link_state.hpp"
#include "hw/transport/reply_deadline.hpp"
#include "hw/transport/transport.hpp"
#include "hw/visca/visca_codec.hpp"
#include "hw/visca/visca_ip.hpp"

namespace saccade::hw::visca {

enum class Framing { kSerial, kIp };

struct ViscaLinkConfig {
  std::string name = "visca";
  Framing framing = Framing::kSerial;
  int address = 1;                                   ///< camera address 1..7 (IP: 1)
  std::chrono::milliseconds command_timeout{100};    ///< per reply, real-time path
  std::chrono::milliseconds startup_timeout{1000};   ///< per reply, lifecycle path
  int max_failures = 3;                              ///< consecutive misses before the link is lost
};

/// What occupies a socket.
enum class Job : std::uint8_t { kNone, kPanTilt, kZoom, kFocus, kLens };

struct ViscaCounters {
  std::uint32_t timeouts = 0;      ///< replies that did not arrive in time
  std::uint32_t garbage = 0;       ///< packets that are no reply (corrupted)
  std::uint32_t stale = 0;         ///< replies that answered no pending request (late, or old sequence)
  std::uint32_t rejected = 0;      ///< syntax / not-executable errors
  std::uint32_t buffer_full = 0;   ///< y0 60 03 FF
  std::uint32_t cancels = 0;       ///< sockets cancelled
  std::uint32_t resyncs = 0;
  std::uint32_t reconnects = 0;
};

class ViscaLink {
 public:
  /// @throws std::invalid_argument for a null transport, an address outside 1..7 or
  ///         non-positive timeouts / max_failures.
  ViscaLink(std::unique_ptr<Transport> transport, ViscaLinkConfig config);
  ~ViscaLink();
  ViscaLink(const ViscaLink&) = delete;
  ViscaLink& operator=(const ViscaLink&) = delete;

  /// Opens the link and runs the start-up for the first user; later users share it.
  Status acquire();
  /// Closes the link when the last user releases it.
  void release();
  /// Reopens the transport and runs the start-up again (lifecycle path).
  Status reconnect();

  /// Sends a command (real-time path); see the file comment.
  Status command(const Packet& packet, Job job, bool wait_completion);
  /// Sends an inquiry and returns its answer (y0 50 ... FF) in `answer`.
  Status inquire(const Packet& packet, Reply& answer);

  [[nodiscard]] int address() const { return config_.address; }
  [[nodiscard]] Link link() const { return link_; }
  [[nodiscard]] const ViscaCounters& counters() const { return counters_; }
  [[nodiscard]] const ViscaLinkConfig& config() const { return config_; }
  [[nodiscard]] std::uint32_t skipped_bytes() const { return framer_.skipped_bytes(); }
  [[nodiscard]] Job socket_job(int socket) const { return sockets_[static_cast<std::size_t>(socket - 1)].job; }
  [[nodiscard]] std::string_view describe() const { return transport_->describe(); }
  [[nodiscard]] const std::string& last_error() const { return last_error_; }

 private:
  struct Socket {
    Job job = Job::kNone;
    std::uint32_t sequence = 0;
  };
  struct Received {
    Reply reply;
    std::uint32_t sequence = 0;  ///< IP only
    bool control = false;        ///< an IP control reply (payload in reply.data)
  };
  Status startup();
  Status send(std::span<const std::uint8_t> packet, PayloadType ip_type, std::chrono::milliseconds timeout);
  /// The next reply before `deadline`: kOk, kTimeout, kClosed / kError.
  IoCode receive(ReplyDeadline& deadline, Received& out);
  /// A completion or error for a socket that is not what the caller waits for.
  void settle(const Received& r);
  Status cancel(int socket, std::chrono::milliseconds timeout);
  bool resync();
  Status missed(std::string_view what);
  Status lost(std::string_view what);
  Status exchange_command(const Packet& packet, Job job, bool wait_completion, std::chrono::milliseconds timeout);
  Status exchange_inquiry(const Packet& packet, Reply& answer, std::chrono::milliseconds timeout);
  Status guard();
  void on_event(LinkEvent e) { link_ = next_link(link_, e, config_.max_failures); }

  std::unique_ptr<Transport> transport_;
  ViscaLinkConfig config_;
  std::mutex mutex_;  // the two devices of one camera may be driven from different threads
  int users_ = 0;
  Link link_{};
  ViscaCounters counters_{};
  std::array<Socket, kSockets> sockets_{};
  std::uint32_t sequence_ = 0;  ///< IP: the number of the last message sent
  PacketFramer framer_;
  std::array<std::uint8_t, 256> rx_{};
  std::size_t rx_pos_ = 0, rx_len_ = 0;
  std::string last_error_;
};

/// CAM_VersionInq (the resynchronisation probe) and its reply, for the simulator and tests.
Packet version_inquiry(int address);
Packet version_reply(int address, std::uint16_t vendor, std::uint16_t model, std::uint16_t rom, std::uint8_t sockets);

}  // namespace saccade::hw::visca
