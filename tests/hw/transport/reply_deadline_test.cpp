// ReplyDeadline: a reply that is buffered when its reader looks after the deadline is still
// read (the reader was descheduled, the link was on time); the late reads never wait and are
// bounded. Deadlines here are in the past or an hour away, so no assertion depends on how fast
// the machine is.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <string_view>
#include <vector>

#include "hw/transport/reply_deadline.hpp"
#include "hw/transport/scripted_transport.hpp"

namespace saccade::hw {
namespace {

using namespace std::chrono_literals;
using Clock = ReplyDeadline::Clock;

/// Always has one byte to read; records the timeout of every read.
class BabblingTransport final : public Transport {
 public:
  Status open() override { return Status::success(); }
  void close() override {}
  [[nodiscard]] bool is_open() const override { return true; }
  IoResult write_all(std::span<const std::uint8_t> data, Duration) override { return {IoCode::kOk, data.size()}; }
  IoResult read_some(std::span<std::uint8_t> buf, Duration timeout) override {
    timeouts.push_back(timeout);
    buf[0] = 0x55;
    return {IoCode::kOk, 1};
  }
  IoResult flush() override { return {IoCode::kOk, 0}; }
  [[nodiscard]] std::string_view describe() const override { return "babbling"; }
  std::vector<Duration> timeouts;
};

TEST(ReplyDeadline, AReplyBufferedBeforeAPassedDeadlineIsStillRead) {
  ScriptedTransport t;
  ASSERT_TRUE(t.open().ok());
  t.inject("ok\n");
  ReplyDeadline deadline(Clock::now() - 1s);  // the reader looks a second late
  std::array<std::uint8_t, 16> buf{};
  const IoResult r = deadline.read(t, buf);
  ASSERT_EQ(r.code, IoCode::kOk);
  EXPECT_EQ(std::string_view(reinterpret_cast<const char*>(buf.data()), r.bytes), "ok\n");
  // Nothing more is buffered: the reply is complete or missed, at once.
  EXPECT_EQ(deadline.read(t, buf).code, IoCode::kTimeout);
}

TEST(ReplyDeadline, NothingBufferedAfterTheDeadlineIsATimeout) {
  ScriptedTransport t;
  ASSERT_TRUE(t.open().ok());
  ReplyDeadline deadline(Clock::now() - 1ms);
  std::array<std::uint8_t, 16> buf{};
  EXPECT_EQ(deadline.read(t, buf).code, IoCode::kTimeout);
}

TEST(ReplyDeadline, LateReadsNeverWaitAndAreBounded) {
  BabblingTransport t;
  ReplyDeadline deadline(Clock::now() - 1s);
  std::array<std::uint8_t, 4> buf{};
  for (int i = 0; i < ReplyDeadline::kLateReads; ++i) {
    ASSERT_EQ(deadline.read(t, buf).code, IoCode::kOk) << "late read " << i;
  }
  EXPECT_EQ(deadline.read(t, buf).code, IoCode::kTimeout);
  ASSERT_EQ(t.timeouts.size(), static_cast<std::size_t>(ReplyDeadline::kLateReads));
  for (const auto d : t.timeouts) EXPECT_EQ(d, Transport::Duration::zero());
}

TEST(ReplyDeadline, BeforeTheDeadlineAReadWaitsForWhatIsLeft) {
  BabblingTransport t;
  const auto at = Clock::now() + 1h;
  ReplyDeadline deadline(at);
  std::array<std::uint8_t, 4> buf{};
  ASSERT_EQ(deadline.read(t, buf).code, IoCode::kOk);
  ASSERT_EQ(t.timeouts.size(), 1u);
  EXPECT_GT(t.timeouts[0], 59min);
  EXPECT_LE(t.timeouts[0], 1h);
  EXPECT_EQ(deadline.at(), at);
}

}  // namespace
}  // namespace saccade::hw
