// Work split over a few threads of one process-wide pool: the renderer's rows of one frame
// (model/scene/row_parallel.hpp) and the blocks of one instant that may be evaluated side by
// side (Block::concurrent_outputs, model/diagram.hpp). Nested calls are safe: a part that
// calls parallel_for again runs whatever no worker has taken itself, so no caller waits on a
// busy pool.
#pragma once

#include <functional>

namespace saccade::model {

/// Runs body(begin, end) over [0, count) cut into min(parts, count) contiguous ranges of
/// near-equal size (parts <= 1: one call on this thread). Part 0 runs on the calling thread,
/// the others on the pool (made on first use, parts - 1 workers at most); the call returns when
/// every part is done. The caller also runs parts that no worker has taken yet. An exception
/// from a part is rethrown here after all parts have finished.
void parallel_for(int count, int parts, const std::function<void(int begin, int end)>& body);

}  // namespace saccade::model
