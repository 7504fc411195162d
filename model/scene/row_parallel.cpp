// One frame's rows over the process-wide pool; see row_parallel.hpp.
#include "model/scene/row_parallel.hpp"

#include "model/parallel_for.hpp"

namespace saccade::model::scene {

void parallel_rows(int rows, int parts, const std::function<void(int, int)>& body) {
  // Fewer than two rows a part are not worth a hand-over.
  model::parallel_for(rows, rows < 2 * parts ? 1 : parts, body);
}

}  // namespace saccade::model::scene
