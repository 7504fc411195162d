// The triple buffer between a grab (or render) thread and the real-time reader: the reader
// gets the newest published frame once, an unread frame is overwritten by a newer one, and
// discard_unread() drops a frame published before a stop so a restart cannot hand it out.
#include "hw/camera/newest_frame_buffer.hpp"

#include <gtest/gtest.h>

namespace saccade::hw::camera {
namespace {

void publish(NewestFrameBuffer& b, std::uint64_t sequence) {
  b.back().sequence = sequence;
  b.publish();
}

TEST(NewestFrameBuffer, ReaderGetsTheNewestFrameOnce) {
  NewestFrameBuffer b;
  b.allocate(2, 3, CV_8UC1);
  EXPECT_FALSE(b.take());
  publish(b, 1);
  publish(b, 2);  // overwrites the unread 1
  ASSERT_TRUE(b.take());
  EXPECT_EQ(b.front().sequence, 2u);
  EXPECT_FALSE(b.take());
  EXPECT_EQ(b.front().sequence, 2u);  // still held
  publish(b, 3);
  ASSERT_TRUE(b.take());
  EXPECT_EQ(b.front().sequence, 3u);
}

TEST(NewestFrameBuffer, DiscardUnreadDropsAFramePublishedBeforeAStop) {
  NewestFrameBuffer b;
  b.allocate(2, 3, CV_8UC1);
  publish(b, 7);
  b.discard_unread();
  EXPECT_FALSE(b.take());
  publish(b, 8);  // the next stream's first frame is handed out
  ASSERT_TRUE(b.take());
  EXPECT_EQ(b.front().sequence, 8u);
  EXPECT_EQ(b.front().image.rows, 2);
}

}  // namespace
}  // namespace saccade::hw::camera
