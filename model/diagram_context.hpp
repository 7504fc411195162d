// The mutable half of a running diagram: every block's state, every port's value and the
// values fed to the diagram's exported inputs. A Diagram is const; a DiagramContext is what a
// Simulator or a FixedRateLoop owns and advances (Drake's Context, kept small).
#pragma once

#include <vector>

#include "model/block.hpp"
#include "model/port_values.hpp"

namespace saccade::model {

class Diagram;

/// Identifies one port of one block in a diagram.
struct PortLocator {
  int block = -1;
  int port = -1;
  friend bool operator==(const PortLocator&, const PortLocator&) = default;
};

/// State and signal storage for one Diagram. Created by Diagram::create_context(); movable,
/// not copyable (blocks' input views point into its own storage).
class DiagramContext {
 public:
  DiagramContext(DiagramContext&&) = default;
  DiagramContext& operator=(DiagramContext&&) = default;
  DiagramContext(const DiagramContext&) = delete;
  DiagramContext& operator=(const DiagramContext&) = delete;

  [[nodiscard]] BlockState& state(int block) { return states_[static_cast<size_t>(block)]; }
  [[nodiscard]] const BlockState& state(int block) const { return states_[static_cast<size_t>(block)]; }

  /// Value of an exported input; the caller (simulation harness or hardware loop) writes it.
  [[nodiscard]] PortValue& exported_input(int index) { return exported_inputs_[static_cast<size_t>(index)]; }
  [[nodiscard]] const PortValue& exported_input(int index) const { return exported_inputs_[static_cast<size_t>(index)]; }
  /// Current value of a block output (as last evaluated).
  [[nodiscard]] const PortValue& output(PortLocator where) const {
    return outputs_[static_cast<size_t>(where.block)][static_cast<size_t>(where.port)];
  }
  /// The input values block `block` sees (as last evaluated upstream).
  [[nodiscard]] InputPorts inputs(int block) const {
    const auto& v = input_values_[static_cast<size_t>(block)];
    return InputPorts(std::span<const PortValue* const>(v.data(), v.size()));
  }

 private:
  friend class Diagram;
  DiagramContext() = default;

  std::vector<BlockState> states_;
  std::vector<std::vector<PortValue>> outputs_;
  std::vector<PortValue> exported_inputs_;
  std::vector<std::vector<const PortValue*>> input_values_;
  std::vector<Eigen::VectorXd> xd_scratch_;  // x_d[k+1] while all updates still read x_d[k]
  std::vector<char> due_;                   // per block: a sampled block whose instant is now
  std::vector<char> mask_;                  // scratch: blocks to evaluate at this instant
  std::vector<int> group_;                  // scratch: blocks evaluated side by side (capacity n)
};

}  // namespace saccade::model
