// Checks a sampled block's output_and_update() against its output() and update() called one
// after the other (model/block.hpp: an override must give exactly what the two give), sample by
// sample over an input sequence, the discrete state carried forward.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstring>
#include <vector>

#include "model/block.hpp"
#include "model/port_values.hpp"

namespace saccade::test_support {

/// inputs[k][i]: input port i's value at sample k (t_k = k period). Expects equal outputs and
/// equal next states, bit for bit, at every sample.
inline void expect_one_step_equals_output_then_update(const model::Block& block,
                                                      const std::vector<std::vector<Eigen::VectorXd>>& inputs,
                                                      double period) {
  std::vector<model::PortValue> two_calls(block.output_ports().size()), one_step(block.output_ports().size());
  for (std::size_t i = 0; i < two_calls.size(); ++i) {
    two_calls[i].vector = Eigen::VectorXd::Zero(block.output_ports()[i].size);
    one_step[i].vector = Eigen::VectorXd::Zero(block.output_ports()[i].size);
  }
  model::BlockState x = block.initial_state();
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    std::vector<model::PortValue> values(inputs[k].size());
    std::vector<const model::PortValue*> pointers;
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i].vector = inputs[k][i];
      pointers.push_back(&values[i]);
    }
    const model::InputPorts u(pointers);
    const double t = static_cast<double>(k) * period;
    model::OutputPorts y_two(two_calls), y_one(one_step);
    block.output(t, x, u, y_two);
    Eigen::VectorXd next_two = x.xd, next_one = x.xd;
    block.update(t, x, u, next_two);
    block.output_and_update(t, x, u, y_one, next_one);
    for (std::size_t i = 0; i < two_calls.size(); ++i) {
      // Compared as bits: NaN outputs (an invalid estimate) must be NaN in both.
      EXPECT_EQ(0, std::memcmp(two_calls[i].vector.data(), one_step[i].vector.data(),
                               sizeof(double) * static_cast<std::size_t>(two_calls[i].vector.size())))
          << "output " << i << " at sample " << k;
    }
    EXPECT_EQ(next_two, next_one) << "next state at sample " << k;
    x.xd = next_two;
  }
}

}  // namespace saccade::test_support
