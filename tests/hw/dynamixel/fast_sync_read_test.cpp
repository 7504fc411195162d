// Fast Sync Read (0x8A) against the e-manual's worked example (Protocol 2.0 page, "Fast Sync
// Read (0x8A)", ROBOTIS-GIT/emanual docs/en/dxl/protocol2.md): three XC330-T288 servos, ID 3,
// 7, 4, Present Position (132, 4 bytes) = 166, 2079, 1023. The bus must send exactly the
// example's instruction packet and decode the example's one status packet; the pty simulator
// must answer the same instruction with exactly those bytes; the driver picks Fast Sync Read
// from the servos' model number and firmware.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "hw/devsim/dynamixel_simulator.hpp"
#include "hw/dynamixel/bus.hpp"
#include "hw/dynamixel/dynamixel_pan_tilt.hpp"
#include "hw/dynamixel/x_series.hpp"
#include "hw/transport/scripted_transport.hpp"
#include "hw/transport/serial_transport.hpp"

namespace saccade::hw::dynamixel {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

// The e-manual's example, byte for byte.
const Bytes kInstruction{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0A, 0x00, 0x8A, 0x84, 0x00, 0x04, 0x00, 0x03, 0x07, 0x04, 0x20, 0xF2};
const Bytes kStatus{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x19, 0x00, 0x55,             // header, ID 0xFE, LEN 25, status
                    0x00, 0x03, 0xA6, 0x00, 0x00, 0x00, 0x84, 0x08,             // ID 3: 166, CRC so far
                    0x00, 0x07, 0x1F, 0x08, 0x00, 0x00, 0x16, 0xCA,             // ID 7: 2079, CRC so far
                    0x00, 0x04, 0xFF, 0x03, 0x00, 0x00, 0xD1, 0x9E};            // ID 4: 1023, packet CRC
const std::array<std::uint8_t, 3> kIds{3, 7, 4};

TEST(FastSyncRead, InstructionIsTheExamplesPacket) {
  const std::array<std::uint8_t, 7> params{0x84, 0x00, 0x04, 0x00, 0x03, 0x07, 0x04};
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = encode_packet(kBroadcastId, static_cast<std::uint8_t>(Instruction::kFastSyncRead), params, out);
  EXPECT_EQ(Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)), kInstruction);
}

TEST(FastSyncRead, IntermediateCrcsAreThePacketsCrcSoFar) {
  // What the simulator writes between slots (protocol2.hpp): CRC of bytes 0..13 and 0..21.
  EXPECT_EQ(crc16(std::span<const std::uint8_t>(kStatus.data(), 14)), 0x0884);
  EXPECT_EQ(crc16(std::span<const std::uint8_t>(kStatus.data(), 22)), 0xCA16);
  EXPECT_EQ(fast_sync_read_payload_size(3, 4), 22u);  // LEN 25 - instruction - CRC
}

TEST(FastSyncRead, BusDecodesTheExamplesStatus) {
  ScriptedTransport t({{kInstruction, kStatus}});
  ASSERT_TRUE(t.open().ok());
  Bus bus(t, 10ms);
  std::array<std::uint8_t, 12> out{};
  ASSERT_TRUE(bus.fast_sync_read(132, 4, kIds, out).ok()) << t.mismatch();
  EXPECT_EQ(get_u32(&out[0]), 166u);
  EXPECT_EQ(get_u32(&out[4]), 2079u);
  EXPECT_EQ(get_u32(&out[8]), 1023u);
}

TEST(FastSyncRead, BusPlacesDataByIdWhateverTheOrderAsked) {
  // Asked for 4, 3, 7 while the status lists 3, 7, 4: out follows the order asked. (The
  // instruction for this order is the codec's, checked against the example above.)
  const std::array<std::uint8_t, 3> ids{4, 3, 7};
  const std::array<std::uint8_t, 7> params{0x84, 0x00, 0x04, 0x00, 4, 3, 7};
  std::array<std::uint8_t, 64> inst{};
  const std::size_t n = encode_packet(kBroadcastId, static_cast<std::uint8_t>(Instruction::kFastSyncRead), params, inst);
  ScriptedTransport t({{Bytes(inst.begin(), inst.begin() + static_cast<std::ptrdiff_t>(n)), kStatus}});
  ASSERT_TRUE(t.open().ok());
  Bus bus(t, 10ms);
  std::array<std::uint8_t, 12> out{};
  ASSERT_TRUE(bus.fast_sync_read(132, 4, ids, out).ok()) << t.mismatch();
  EXPECT_EQ(get_u32(&out[0]), 1023u);
  EXPECT_EQ(get_u32(&out[4]), 166u);
  EXPECT_EQ(get_u32(&out[8]), 2079u);
}

TEST(FastSyncRead, CorruptedStatusIsACrcErrorAndATimeout) {
  Bytes bad = kStatus;
  bad[12] ^= 0x01;  // one data bit of ID 3
  ScriptedTransport t({{kInstruction, bad}});
  ASSERT_TRUE(t.open().ok());
  Bus bus(t, 10ms);
  std::array<std::uint8_t, 12> out{};
  const Status s = bus.fast_sync_read(132, 4, kIds, out);
  EXPECT_EQ(s.code, StatusCode::kError);
  EXPECT_EQ(s.message, "dynamixel: status timeout");
  EXPECT_GE(bus.counters().crc_errors, 1u);
}

TEST(FastSyncRead, ABusLateForItsDeadlineStillDecodesTheBufferedStatus) {
  // A zero timeout: the deadline has passed when the bus first looks, as for a loop thread
  // descheduled between sending and reading. The status arrived in time (it is buffered), so
  // it is decoded, not a timeout (hw/transport/reply_deadline.hpp). Before, this was the
  // stress-ng flake of CorruptedStatusIsACrcErrorAndATimeout: no CRC error counted.
  ScriptedTransport t({{kInstruction, kStatus}});
  ASSERT_TRUE(t.open().ok());
  Bus bus(t, std::chrono::microseconds{0});
  std::array<std::uint8_t, 12> out{};
  ASSERT_TRUE(bus.fast_sync_read(132, 4, kIds, out).ok()) << t.mismatch();
  EXPECT_EQ(get_u32(&out[0]), 166u);
  EXPECT_EQ(get_u32(&out[4]), 2079u);
  EXPECT_EQ(get_u32(&out[8]), 1023u);
  EXPECT_EQ(bus.counters().timeouts, 0u);
}

TEST(FastSyncRead, ABusLateForItsDeadlineStillCountsTheCorruptedStatus) {
  Bytes bad = kStatus;
  bad[12] ^= 0x01;
  ScriptedTransport t({{kInstruction, bad}});
  ASSERT_TRUE(t.open().ok());
  Bus bus(t, std::chrono::microseconds{0});
  std::array<std::uint8_t, 12> out{};
  const Status s = bus.fast_sync_read(132, 4, kIds, out);
  EXPECT_EQ(s.message, "dynamixel: status timeout");
  EXPECT_EQ(bus.counters().crc_errors, 1u);
  EXPECT_EQ(bus.counters().timeouts, 1u);
}

TEST(FastSyncRead, SimulatorAnswersTheExampleWithTheExamplesBytes) {
  devsim::DynamixelSimConfig sc;
  sc.ids = {3, 7, 4};
  sc.initial_positions = {166, 2079, 1023};
  sc.firmware = 46;
  sc.fast_sync_read = true;
  devsim::DynamixelSimulator sim(sc);
  SerialTransport port(SerialConfig{sim.port(), 4000000, false});
  ASSERT_TRUE(port.open().ok());
  ASSERT_TRUE(port.write_all(kInstruction, 1000ms).ok());
  Bytes got;
  std::array<std::uint8_t, 64> buf{};
  const auto until = std::chrono::steady_clock::now() + 60s;  // a limit for a hung test only
  while (got.size() < kStatus.size() && std::chrono::steady_clock::now() < until) {
    const IoResult r = port.read_some(buf, 100ms);
    if (r.ok()) got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.bytes));
  }
  EXPECT_EQ(got, kStatus);
}

TEST(FastSyncRead, SimulatorWithoutItStaysSilent) {
  devsim::DynamixelSimConfig sc;  // firmware 38: no Fast Sync Read
  devsim::DynamixelSimulator sim(sc);
  SerialTransport port(SerialConfig{sim.port(), 4000000, false});
  ASSERT_TRUE(port.open().ok());
  Bus bus(port, 200ms);
  const std::array<std::uint8_t, 2> ids{1, 2};
  std::array<std::uint8_t, 8> out{};
  EXPECT_EQ(bus.fast_sync_read(132, 4, ids, out).message, "dynamixel: status timeout");
  EXPECT_TRUE(bus.sync_read(132, 4, ids, out).ok()) << "the plain Sync Read still works";
}

DynamixelPanTiltConfig driver_config(FastSyncRead mode) {
  DynamixelPanTiltConfig c;
  c.name = "dxl";
  c.timeout = 200ms;
  c.watchdog = 2540ms;
  c.fast_sync_read = mode;
  return c;
}

TEST(FastSyncRead, DriverUsesItWhenBothServosSupportIt) {
  devsim::DynamixelSimConfig sc;
  sc.firmware = 46;  // XM430-W210 (1030), v46
  sc.fast_sync_read = true;
  sc.initial_positions = {2148, 1948};
  devsim::DynamixelSimulator sim(sc);
  DynamixelPanTilt dev(std::make_unique<SerialTransport>(SerialConfig{sim.port(), 4000000, false}), driver_config(FastSyncRead::kAuto));
  ASSERT_TRUE(dev.configure().ok());
  EXPECT_TRUE(dev.uses_fast_sync_read());
  ASSERT_TRUE(dev.activate().ok());
  PanTiltState st;
  ASSERT_TRUE(dev.read(st).ok());
  EXPECT_NEAR(st.pan, 100 * xseries::kRadPerCount, 1e-12);
  EXPECT_NEAR(st.tilt, -100 * xseries::kRadPerCount, 1e-12);
  EXPECT_TRUE(dev.deactivate().ok());
}

TEST(FastSyncRead, DriverKeepsSyncReadForOldFirmwareUnlessForced) {
  {
    devsim::DynamixelSimulator sim;  // firmware 38
    DynamixelPanTilt dev(std::make_unique<SerialTransport>(SerialConfig{sim.port(), 4000000, false}), driver_config(FastSyncRead::kAuto));
    ASSERT_TRUE(dev.configure().ok());
    EXPECT_FALSE(dev.uses_fast_sync_read());
  }
  devsim::DynamixelSimConfig sc;
  sc.fast_sync_read = true;  // answers it although the firmware number is old
  devsim::DynamixelSimulator sim(sc);
  DynamixelPanTilt dev(std::make_unique<SerialTransport>(SerialConfig{sim.port(), 4000000, false}), driver_config(FastSyncRead::kOn));
  ASSERT_TRUE(dev.configure().ok());
  EXPECT_TRUE(dev.uses_fast_sync_read());
}

TEST(FastSyncRead, SupportTableFollowsTheEmanual) {
  EXPECT_TRUE(xseries::supports_fast_sync_read(1030, 45));   // XM430-W210, v45
  EXPECT_FALSE(xseries::supports_fast_sync_read(1030, 44));
  EXPECT_TRUE(xseries::supports_fast_sync_read(1200, 46));   // XL330-M288, v46
  EXPECT_FALSE(xseries::supports_fast_sync_read(1200, 45));
  EXPECT_FALSE(xseries::supports_fast_sync_read(1090, 50));  // 2XL430-W250: not supported
  EXPECT_FALSE(xseries::supports_fast_sync_read(0, 99));     // unknown model
}

}  // namespace
}  // namespace saccade::hw::dynamixel
