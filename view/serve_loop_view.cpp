// The live view as a watcher of a supervised run; see serve_loop_view.hpp.
#include "view/serve_loop_view.hpp"

#include <fmt/format.h>

#include "view/loop_view_observer.hpp"

namespace saccade::view {

namespace {

class LoopViewWatcher final : public hw::RunWatcher {
 public:
  LoopViewWatcher(const LiveViewOptions& options, std::string title, hw::SupervisedLoop& loop,
                  std::unique_ptr<LiveViewSource> source)
      : source_(std::move(source)),
        view_(options, std::move(title), loop.loop().devices(), loop.loop().period(), *source_, loop.supervisor_if_any()) {}

  void on_cycle(const hw::CycleRecord& record, const model::DiagramContext& ctx,
                const std::vector<hw::LoopDevice*>& devices) noexcept override {
    view_.on_cycle(record, ctx, devices);
  }

  void on_run_end(const hw::LoopResult& result) override {
    if (result.safe_stop()) {
      view_.view().finish(ViewState::kFault, fmt::format("safe stop ({}): {}{}{}", hw::to_string(result.reason), result.device,
                                                         result.device.empty() ? "" : ": ", result.message));
    } else {
      view_.view().finish(ViewState::kEnded, std::string(hw::to_string(result.reason)));
    }
  }

 private:
  std::unique_ptr<LiveViewSource> source_;  // before view_, which refers to it
  LoopViewObserver view_;
};

}  // namespace

void serve_loop_view(hw::SupervisedLoop& loop, const std::optional<LiveViewOptions>& options, std::string title,
                     std::unique_ptr<LiveViewSource> source) {
  if (!options) return;
  loop.watch(std::make_unique<LoopViewWatcher>(*options, std::move(title), loop, std::move(source)));
}

}  // namespace saccade::view
