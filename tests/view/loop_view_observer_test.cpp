// The live view's publishing path on the loop thread (LoopViewObserver::on_cycle into the
// ViewPublisher, frames included) does not allocate: counted from the end of the first cycle
// to the last, as tests/hw/no_allocation_test.cpp counts the loop itself.
#include <gtest/gtest.h>

#include "hw/clock.hpp"
#include "tests/hw/allocation_counter.hpp"
#include "tests/hw/eventually.hpp"
#include "tests/view/fake_view_source.hpp"
#include "tests/view/view_test_loop.hpp"
#include "view/loop_view_observer.hpp"

namespace saccade::view {
namespace {

/// Counts the allocations of the observer it wraps from cycle 1 to cycle `last`, asking for a
/// frame every 10th cycle (as the encoder would at its own rate).
class CountingView final : public hw::CycleObserver {
 public:
  CountingView(LoopViewObserver& view, long long last) : view_(view), last_(last) {}
  void on_cycle(const hw::CycleRecord& r, const model::DiagramContext& ctx, const std::vector<hw::LoopDevice*>& d) noexcept override {
    if (r.slot == 1) hw::testing::set_allocation_counting(true);
    if (r.slot % 10 == 0) view_.view().publisher().want_frame(0);
    view_.on_cycle(r, ctx, d);
    if (r.slot == last_) {
      counted_ = hw::testing::allocations_counted();
      hw::testing::set_allocation_counting(false);
    }
  }
  [[nodiscard]] long counted() const { return counted_; }

 private:
  LoopViewObserver& view_;
  long long last_;
  long counted_ = -1;
};

/// A configured test loop on a fake clock, a fake view source and options for a view on any port.
struct ViewRig {
  hw::FakeClock clock;
  testing::TestLoop t{clock};
  testing::FakeViewSource source;
  LiveViewOptions options;
  ViewRig() {
    options.port = 0;
    t.loop.configure();
    source.set_value_port(t.loop.diagram().output_locator("p.voltage"));
  }
};

TEST(LoopViewObserver, PublishingEveryCycleDoesNotAllocate) {
  ViewRig rig;
  auto& [clock, t, source, options] = rig;
  LoopViewObserver view(options, "allocation test", t.loop.devices(), t.loop.period(), source, nullptr);
  CountingView counting(view, 499);
  t.loop.set_observer(&counting);
  t.loop.activate();
  SACCADE_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const hw::LoopResult r = t.loop.run(500);
  EXPECT_EQ(r.reason, hw::StopReason::kCompleted);
  EXPECT_EQ(counting.counted(), 0) << "allocations in the view's publishing path, cycles 1..499";
  // The frames the loop published were encoded (the path under count really copied them).
  EXPECT_TRUE(hw::testing::eventually([&] { return view.view().images_encoded(0) > 0; }));
}

// A view stopped right after it started returns. httplib's stop() ignores a server that is not
// yet listening, so a view destroyed at once used to listen for ever and its destructor hung
// (seen under ASan, where the test above skips right after starting its view). A hang here
// is ended by ctest's timeout.
TEST(LoopViewObserver, AViewStoppedRightAfterItStartsReturns) {
  ViewRig rig;
  auto& [clock, t, source, options] = rig;
  int stopped = 0;
  for (int i = 0; i < 20; ++i) {
    { LoopViewObserver view(options, "stop test", t.loop.devices(), t.loop.period(), source, nullptr); }
    ++stopped;
  }
  EXPECT_EQ(stopped, 20);
}

}  // namespace
}  // namespace saccade::view
