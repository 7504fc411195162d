// Frame states of LoopDevice in the fixed-rate loop: a device's cv::Mat header reaches the
// diagram's exported frame input (by name and through LoopConfig::bindings), formats are
// checked after the devices are configured with an error naming device, state and port,
// a kind mismatch is a binding error, and handing frames over allocates nothing.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <array>
#include <string>

#include "hw/fixed_rate_loop.hpp"
#include "loop_test_support.hpp"
#include "model/diagram_builder.hpp"
#include "tests/hw/allocation_counter.hpp"
#include "tests/hw/allocation_window.hpp"

namespace saccade::hw {
namespace {

using model::DiagramBuilder;
using model::PortSpec;

constexpr int kRows = 4, kCols = 6;

/// A camera-like device: frame state "image" (CV_8UC1 4 x 6, or a format given at configure)
/// pointing at one of two preallocated images, image n % 2 at read n; image j is filled with
/// the value 10 (j + 1). Command "seen" [1] records what the diagram measured.
class FrameProbe final : public LoopDevice {
 public:
  explicit FrameProbe(std::string name, model::FrameFormat declared = {kRows, kCols, CV_8UC1},
                      model::FrameFormat at_configure = {kRows, kCols, CV_8UC1}, std::string state = "image")
      : LoopDevice(std::move(name)), at_configure_(at_configure) {
    frame_ = declare_frame_state(PortSpec::image(std::move(state), declared.rows, declared.cols, declared.type));
    declare_command(PortSpec::vector("seen", 1, "1"));
    for (size_t j = 0; j < images_.size(); ++j) {
      images_[j].create(kRows, kCols, CV_8UC1);
      images_[j].setTo(10.0 * static_cast<double>(j + 1));
    }
  }
  Status read(double, double) noexcept override {
    mutable_frame_state_value(frame_) = images_[static_cast<size_t>(reads_ % 2)];
    ++reads_;
    return Status::success();
  }
  Status write(double, double) noexcept override {
    if (seen_count_ < static_cast<int>(seen_.size())) seen_[static_cast<size_t>(seen_count_++)] = command_value(0)[0];
    return Status::success();
  }
  [[nodiscard]] double seen(int n) const { return seen_[static_cast<size_t>(n)]; }
  [[nodiscard]] int seen_count() const { return seen_count_; }
  [[nodiscard]] const cv::Mat& image(int j) const { return images_[static_cast<size_t>(j)]; }

 protected:
  Status on_configure() override {
    set_frame_format(frame_, at_configure_);
    return Status::success();
  }

 private:
  model::FrameFormat at_configure_;
  int frame_ = -1;
  std::array<cv::Mat, 2> images_;
  long long reads_ = 0;
  std::array<double, 16> seen_{};
  int seen_count_ = 0;
};

/// Stateless: "value" = pixel (0, 0) of frame input "image" [1]; "same" = 1 if the input's
/// data pointer equals `expected` (the device's buffer, i.e. no copy was made), else 0.
class PixelReader final : public model::Block {
 public:
  PixelReader(double T, std::string input) : T_(T) {
    declare_input(PortSpec::image(std::move(input), kRows, kCols, CV_8UC1));
    declare_output(PortSpec::vector("value", 1, "1"));
  }
  std::optional<model::Period> period() const override { return model::Period{T_, 0.0}; }
  void output(double, const model::BlockState&, const model::InputPorts& u, model::OutputPorts& y) const override {
    const cv::Mat& f = u.frame(0);
    y[0][0] = f.empty() ? -1.0 : static_cast<double>(f.at<std::uint8_t>(0, 0));
  }

 private:
  double T_;
};

std::shared_ptr<const model::Diagram> reader_diagram(double T, const std::string& input_name) {
  DiagramBuilder b;
  b.add<PixelReader>("reader", T, "frame");
  b.export_input(input_name, "reader.frame");
  b.export_output("seen", "reader.value");
  return b.build();
}

LoopConfig config_for(double T) {
  LoopConfig c;
  c.period = T;
  c.watchdog_thread = false;
  c.watchdog_timeout = 1.0;
  return c;
}

TEST(FrameState, FramesReachTheDiagramByNameWithoutACopy) {
  const double T = 0.001;
  FakeClock clock;
  FrameProbe cam("cam");
  FixedRateLoop loop(reader_diagram(T, "image"), {&cam}, clock, config_for(T));
  loop.configure();
  loop.activate();
  const LoopResult r = loop.run(4);
  ASSERT_EQ(r.reason, StopReason::kCompleted) << r.message;
  // Read n hands out image n % 2, filled with 10 (n % 2 + 1).
  ASSERT_EQ(cam.seen_count(), 4);
  EXPECT_EQ(cam.seen(0), 10.0);
  EXPECT_EQ(cam.seen(1), 20.0);
  EXPECT_EQ(cam.seen(2), 10.0);
  EXPECT_EQ(cam.seen(3), 20.0);
  // The context holds a header onto the device's own pixels (read 3 handed out image 1).
  EXPECT_EQ(loop.context().exported_input(0).frame.data, cam.image(1).data);
}

TEST(FrameState, ExplicitBindingMapsAFrameStateToAnotherName) {
  const double T = 0.001;
  FakeClock clock;
  FrameProbe cam("left", {kRows, kCols, CV_8UC1}, {kRows, kCols, CV_8UC1}, "left");
  LoopConfig c = config_for(T);
  c.bindings.push_back({"left", {{"left", "camera_frame"}}, {{"seen", "seen"}}});
  FixedRateLoop loop(reader_diagram(T, "camera_frame"), {&cam}, clock, c);
  loop.configure();
  loop.activate();
  ASSERT_EQ(loop.run(1).reason, StopReason::kCompleted);
  ASSERT_EQ(cam.seen_count(), 1);
  EXPECT_EQ(cam.seen(0), 10.0);
}

TEST(FrameState, FormatKnownOnlyAtConfigureIsCheckedThen) {
  const double T = 0.001;
  FakeClock clock;
  FrameProbe cam("cam", {0, 0, 0}, {kRows, kCols, CV_8UC1});
  FixedRateLoop loop(reader_diagram(T, "image"), {&cam}, clock, config_for(T));
  loop.configure();
  EXPECT_EQ(cam.frame_state_specs()[0].frame, (model::FrameFormat{kRows, kCols, CV_8UC1}));
  loop.activate();
  ASSERT_EQ(loop.run(1).reason, StopReason::kCompleted);
  EXPECT_EQ(cam.seen(0), 10.0);
}

TEST(FrameState, FormatMismatchNamesDeviceStateAndPortAndLeavesNothingConfigured) {
  const double T = 0.001;
  FakeClock clock;
  // The camera opens as 8 x 6 CV_8UC3; the diagram wants 4 x 6 CV_8UC1 (type 0); CV_8UC3 = 16.
  FrameProbe cam("cam1", {0, 0, 0}, {8, 6, CV_8UC3});
  FixedRateLoop loop(reader_diagram(T, "image"), {&cam}, clock, config_for(T));
  try {
    loop.configure();
    ADD_FAILURE() << "expected a format error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("device 'cam1' frame state 'image' (frame 8x6 type 16) does not match "
                                         "diagram input 'image' (frame 4x6 type 0)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(cam.state(), DeviceState::kUnconfigured);
}

TEST(FrameState, KindMismatchIsABindingError) {
  const double T = 0.001;
  FakeClock clock;
  // A vector state named like the frame input.
  testing::ProbeDevice dev("dev", {PortSpec::vector("seen", 1, "1")}, {PortSpec::vector("image", 1, "1")});
  FixedRateLoop loop(reader_diagram(T, "image"), {&dev}, clock, config_for(T));
  try {
    loop.configure();
    ADD_FAILURE() << "expected a binding error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("device 'dev' state 'image' (size 1 [1]) does not match diagram input 'image'"),
              std::string::npos)
        << e.what();
  }
}

TEST(FrameState, UnknownStateInBindingsListsFrameStatesToo) {
  const double T = 0.001;
  FakeClock clock;
  FrameProbe cam("cam");
  LoopConfig c = config_for(T);
  c.bindings.push_back({"cam", {{"imag", "image"}}, {{"seen", "seen"}}});
  FixedRateLoop loop(reader_diagram(T, "image"), {&cam}, clock, c);
  try {
    loop.configure();
    ADD_FAILURE() << "expected a binding error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "device 'cam' has no state 'imag' (has: image)");
  }
}

TEST(FrameState, DeclarationErrorsNameTheState) {
  struct Bad final : LoopDevice {
    Bad() : LoopDevice("bad") {}
    Status read(double, double) noexcept override { return Status::success(); }
    Status write(double, double) noexcept override { return Status::success(); }
    void declare_both() {
      declare_state(PortSpec::vector("x", 1, "1"));
      declare_frame_state(PortSpec::image("x", 2, 2, CV_8UC1));
    }
    void declare_vector_as_frame() { declare_frame_state(PortSpec::vector("v", 1, "1")); }
  };
  Bad a;
  EXPECT_THROW(a.declare_both(), std::invalid_argument);
  Bad b;
  EXPECT_THROW(b.declare_vector_as_frame(), std::invalid_argument);
}

TEST(FrameState, HandingFramesToTheDiagramDoesNotAllocate) {
  const double T = 0.001;
  FakeClock clock;
  FrameProbe cam("cam");
  testing::StartCountingOnFirstRead start;
  FixedRateLoop loop(reader_diagram(T, "image"), {&start, &cam}, clock, config_for(T));
  testing::CountingWindow window(199);
  loop.set_observer(&window);
  loop.configure();
  loop.activate();
  SACCADE_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  ASSERT_EQ(loop.run(200).reason, StopReason::kCompleted);
  EXPECT_EQ(window.counted(), 0) << "allocations during cycles 0..199";
}

}  // namespace
}  // namespace saccade::hw
