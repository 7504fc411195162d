// Splitting one image's rows over a few threads (render.threads): the renderer's per-row work
// (the fast background's line integral, the sensor's exposure) depends only on the row, so
// cutting the rows into contiguous parts and running them on different threads gives the same
// image, bit for bit, whatever the number of threads.
#pragma once

#include <functional>

namespace saccade::model::scene {

/// Runs body(begin, end) over [0, rows) cut into `parts` contiguous ranges of near-equal size
/// (parts <= 1, or rows < 2 * parts: one call on this thread), on model::parallel_for's pool
/// (model/parallel_for.hpp: part 0 on the calling thread, an exception from a part rethrown
/// here after all parts have finished).
void parallel_rows(int rows, int parts, const std::function<void(int begin, int end)>& body);

}  // namespace saccade::model::scene
