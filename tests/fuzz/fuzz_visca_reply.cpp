// libFuzzer target: the VISCA reply path (hw/visca/visca_codec.hpp, visca_ip.hpp) as the driver
// uses it: bytes from the serial line through PacketFramer, each packet through parse_reply and
// the position decoders; the same bytes as one VISCA-over-IP datagram through decode_ip, its
// payload through parse_reply. Every packet stays within kMaxPacket, the framer always makes
// progress, and a decoded position re-encodes to the packet it came from.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "hw/visca/visca_codec.hpp"
#include "hw/visca/visca_ip.hpp"

namespace {

namespace visca = saccade::hw::visca;

bool same(std::span<const std::uint8_t> a, const visca::Packet& b) {
  const auto v = b.view();
  return a.size() == v.size() && std::equal(a.begin(), a.end(), v.begin());
}

void check_reply(std::span<const std::uint8_t> packet) {
  const auto reply = visca::parse_reply(packet);
  if (!reply) return;
  if (reply->data_size > visca::kMaxPacket) std::abort();
  if (const auto lens = visca::decode_lens_position(*reply)) {
    if (!same(packet, visca::lens_position_reply(reply->address, *lens))) std::abort();
  }
  if (const auto pt = visca::decode_pan_tilt_position(*reply)) {
    if (!same(packet, visca::pan_tilt_position_reply(reply->address, pt->pan, pt->tilt))) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  visca::PacketFramer framer;
  std::span<const std::uint8_t> in(data, size);
  while (!in.empty()) {
    const std::size_t used = framer.feed(in);
    if (used == 0 && !framer.ready()) std::abort();  // no progress: the driver would spin
    in = in.subspan(used);
    if (!framer.ready()) continue;
    if (framer.packet().size() > visca::kMaxPacket) std::abort();
    check_reply(framer.packet());
    framer.pop();
  }
  if (const auto message = visca::decode_ip({data, size})) {
    if (message->payload_size > visca::kMaxPacket) std::abort();
    check_reply(message->payload_view());
  }
  return 0;
}
