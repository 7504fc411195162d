// `saccade run --view`: the live view of a supervised run (view/loop_view_observer.hpp: the
// units, the loop timing, the system's LiveViewSource, the supervisor's state) as one of the
// run's watchers, finished with the run's result (a safe stop shown as a fault).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "hw/run/supervised_loop.hpp"
#include "view/live_view_options.hpp"
#include "view/live_view_source.hpp"

namespace saccade::view {

/// With `options`, serves a live view of `loop`'s run from here on; without, does nothing.
/// Call after constructing the loop and before its run_for().
/// @throws std::runtime_error if the view's address cannot be bound.
void serve_loop_view(hw::SupervisedLoop& loop, const std::optional<LiveViewOptions>& options, std::string title,
                     std::unique_ptr<LiveViewSource> source);

}  // namespace saccade::view
