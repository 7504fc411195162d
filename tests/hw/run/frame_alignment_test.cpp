// The loop start aligned on the cameras' frames (hw/run/frame_alignment.hpp): hand-computed
// starts from stamps, periods and align values (a camera phase wrapping across a period, a
// start exactly on the phase, one a period and more behind), the refusals, and the same through
// a camera set whose sources stamp their frames at chosen instants.
#include "hw/run/frame_alignment.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hw/camera/camera_set_device.hpp"

namespace saccade::hw {
namespace {

using namespace std::chrono_literals;

TEST(FrameAlignedStart, ReadsAlignAfterTheLatestCamerasFramesOnTheFirstDeadlineAhead) {
  // T = 10 ms; cameras stamped 101 and 103 ms (the second 2 ms later); align 3 ms: the phase
  // is 103 + 3 = 106 ms, and the first 106 + 10 m at or after 120 ms is 126 ms.
  const std::vector<Nanoseconds> stamps{101ms, 103ms};
  EXPECT_EQ(frame_aligned_start(stamps, 10ms, 3ms, 120ms), 126ms);
  // Exactly on the phase: that instant; far ahead of it: whole periods back.
  EXPECT_EQ(frame_aligned_start(stamps, 10ms, 3ms, 126ms), 126ms);
  EXPECT_EQ(frame_aligned_start(stamps, 10ms, 3ms, 126ms + 1ns), 136ms);
  EXPECT_EQ(frame_aligned_start(stamps, 10ms, 3ms, 60ms), 66ms);
  // The stamps' own frame numbers do not matter, only their phases: 83 ms is 103 ms two
  // periods earlier.
  EXPECT_EQ(frame_aligned_start(std::vector<Nanoseconds>{101ms, 83ms}, 10ms, 3ms, 120ms), 126ms);
}

TEST(FrameAlignedStart, APhaseJustBeforeAWholePeriodIsAnEarlierCameraNotALaterOne) {
  // 109.5 ms is 9.5 ms after 100 ms, or 0.5 ms before 110 ms: the second camera is the earlier
  // one, so the phase is the first camera's, 100 + 2 = 102 ms.
  const std::vector<Nanoseconds> stamps{100ms, 109'500us};
  EXPECT_EQ(frame_aligned_start(stamps, 10ms, 2ms, 100ms), 102ms);
  // Listed the other way round the same cameras give the same start.
  const std::vector<Nanoseconds> swapped{109'500us, 100ms};
  EXPECT_EQ(frame_aligned_start(swapped, 10ms, 2ms, 100ms), 102ms);
}

TEST(FrameAlignedStart, RefusesNoStampsABadPeriodAndAnAlignOutsideOnePeriod) {
  const std::vector<Nanoseconds> one{0ns};
  EXPECT_THROW((void)frame_aligned_start(std::vector<Nanoseconds>{}, 10ms, 1ms, 0ns), std::invalid_argument);
  EXPECT_THROW((void)frame_aligned_start(one, 0ns, 0ns, 0ns), std::invalid_argument);
  EXPECT_THROW((void)frame_aligned_start(one, 10ms, -1ns, 0ns), std::invalid_argument);
  EXPECT_THROW((void)frame_aligned_start(one, 10ms, 10ms, 0ns), std::invalid_argument);
  EXPECT_EQ(frame_aligned_start(one, 10ms, 0ns, 0ns), 0ns);
}

/// A camera whose every frame carries the stamp the test sets, at a stated frame rate.
class StampedSource final : public camera::FrameSource {
 public:
  StampedSource(std::string name, double fps, Nanoseconds stamp) : FrameSource(std::move(name)), fps_(fps), stamp_(stamp) {}

 protected:
  Status on_configure() override {
    settings_.width = 4;
    settings_.height = 3;
    settings_.cv_type = CV_8UC1;
    settings_.fps = fps_;
    image_.create(3, 4, CV_8UC1);
    return Status::success();
  }
  Status on_read(camera::Frame& out) override {
    out.image = image_;
    out.time = stamp_;
    return Status::success();
  }

 private:
  double fps_;
  Nanoseconds stamp_;
  cv::Mat image_;
};

std::unique_ptr<camera::CameraSetDevice> stamped_set(double fps_left, Nanoseconds left, double fps_right, Nanoseconds right) {
  std::vector<camera::CameraSetDevice::NamedSource> sources;
  sources.push_back({std::make_unique<StampedSource>("left", fps_left, left), "stamped:left"});
  sources.push_back({std::make_unique<StampedSource>("right", fps_right, right), "stamped:right"});
  return std::make_unique<camera::CameraSetDevice>("cameras", std::move(sources));
}

TEST(FrameAlignedStart, TakesTheCameraSetsFirstFramesAndRefusesACameraOffTheLoopsRate) {
  // 30 fps and a loop of 33'333'333 ns; the right camera 4 ms after the left; align 15 ms: the
  // phase 1'004 + 15 = 1'019 ms, the first at or after 2 s is 1'019 ms + 30 T = 2'018'999'990 ns.
  const Nanoseconds T{33'333'333};
  auto set = stamped_set(30.0, 1'000ms, 30.0, 1'004ms);
  EXPECT_THROW((void)frame_aligned_start(*set, T, 15ms, 2s), std::invalid_argument) << "no frame read yet";
  ASSERT_TRUE(set->configure().ok());
  ASSERT_TRUE(set->activate().ok());
  EXPECT_EQ(frame_aligned_start(*set, T, 15ms, 2s), Nanoseconds{1'019'000'000 + 30 * 33'333'333});
  ASSERT_TRUE(set->deactivate().ok());

  auto mixed = stamped_set(30.0, 1'000ms, 25.0, 1'004ms);
  ASSERT_TRUE(mixed->configure().ok());
  ASSERT_TRUE(mixed->activate().ok());
  try {
    (void)frame_aligned_start(*mixed, T, 15ms, 2s);
    FAIL() << "a 25 fps camera under a 30 Hz loop must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera_set.align_s: camera 'right' runs at 25 frames/s, the loop at 30 Hz"),
              std::string::npos)
        << e.what();
  }
  ASSERT_TRUE(mixed->deactivate().ok());
}

}  // namespace
}  // namespace saccade::hw
