// One sample instant of a one-input, one-output sampled block, as the simulator runs it: the
// output from the pre-update state, then the update.
#pragma once

#include <span>

#include "model/block.hpp"

namespace saccade::model::imperfections {

inline Eigen::VectorXd output_then_update(const Block& b, BlockState& x, double t, const Eigen::VectorXd& input) {
  PortValue in;
  in.vector = input;
  const PortValue* ptr[1] = {&in};
  InputPorts u(std::span<const PortValue* const>(ptr, 1));
  PortValue out;
  out.vector = Eigen::VectorXd::Zero(input.size());
  OutputPorts y(std::span<PortValue>(&out, 1));
  b.output(t, x, u, y);
  Eigen::VectorXd next = x.xd;
  b.update(t, x, u, next);
  x.xd = next;
  return out.vector;
}

}  // namespace saccade::model::imperfections
