// A built, validated, immutable wiring of blocks, and the evaluation primitives the Simulator
// and the FixedRateLoop share.
//
// Evaluation order is fixed once by a topological sort over the declared direct feedthrough.
// Outputs are computed on demand: each primitive below evaluates only the blocks whose outputs
// are needed for what it computes (a frame renderer that feeds only a 500 Hz vision block is
// not re-run inside every CVODE right-hand-side call). Sampled blocks are evaluated only at
// their sample instants and hold their outputs in between (see block.hpp).
//
// Side by side: a run of blocks in the evaluation order that are all evaluated now, all answer
// Block::concurrent_outputs() > 1 and do not read each other (directly or through feedthrough)
// is evaluated on up to the smallest of their answers threads at once (model/parallel_for.hpp),
// e.g. Zhao et al.'s four camera render blocks at a frame instant. Each block writes only its
// own outputs and next state, so the results are those of the serial order. Such a run
// allocates (the pool's hand-over): a diagram for the fixed-rate loop has none (its cameras
// are devices).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/block.hpp"
#include "model/diagram_context.hpp"

namespace saccade::model {

/// Where a block input gets its value: a block output, or an exported diagram input.
struct InputSource {
  PortLocator output;       ///< valid when exported_input < 0
  int exported_input = -1;  ///< index of the diagram input feeding this block input
};

/// A validated diagram. Build it with DiagramBuilder.
class Diagram {
 public:
  [[nodiscard]] int num_blocks() const { return static_cast<int>(blocks_.size()); }
  [[nodiscard]] const Block& block(int i) const { return *blocks_[static_cast<size_t>(i)]; }
  [[nodiscard]] const std::string& block_name(int i) const { return names_[static_cast<size_t>(i)]; }
  /// Index of the block named `name`. @throws std::invalid_argument if there is none.
  [[nodiscard]] int block_index(std::string_view name) const;
  /// Resolves "block.port" to an output. @throws std::invalid_argument naming what is missing.
  [[nodiscard]] PortLocator output_locator(std::string_view dotted) const;
  /// Resolves "block.port" to an input. @throws std::invalid_argument naming what is missing.
  [[nodiscard]] PortLocator input_locator(std::string_view dotted) const;
  /// "block.port" of an output, for logs and messages.
  [[nodiscard]] std::string output_name(PortLocator where) const;
  [[nodiscard]] const InputSource& source(int block, int input) const {
    return sources_[static_cast<size_t>(block)][static_cast<size_t>(input)];
  }

  /// Blocks in evaluation order.
  [[nodiscard]] const std::vector<int>& evaluation_order() const { return order_; }

  [[nodiscard]] int num_exported_inputs() const { return static_cast<int>(exported_inputs_.size()); }
  [[nodiscard]] const PortSpec& exported_input(int i) const { return exported_inputs_[static_cast<size_t>(i)]; }
  /// @throws std::invalid_argument if no exported input has that name.
  [[nodiscard]] int exported_input_index(std::string_view name) const;
  [[nodiscard]] int num_exported_outputs() const { return static_cast<int>(exported_outputs_.size()); }
  [[nodiscard]] const std::string& exported_output_name(int i) const { return exported_output_names_[static_cast<size_t>(i)]; }
  [[nodiscard]] PortLocator exported_output(int i) const { return exported_outputs_[static_cast<size_t>(i)]; }
  /// @throws std::invalid_argument if no exported output has that name.
  [[nodiscard]] int exported_output_index(std::string_view name) const;

  /// Total continuous state size and the offset of each block's x_c in the stacked vector.
  [[nodiscard]] int num_continuous_states() const { return num_xc_; }
  [[nodiscard]] int continuous_state_offset(int block) const { return xc_offset_[static_cast<size_t>(block)]; }
  /// Blocks with a period (sampled blocks), in evaluation order.
  [[nodiscard]] const std::vector<int>& sampled_blocks() const { return sampled_; }
  /// Blocks with continuous state.
  [[nodiscard]] const std::vector<int>& continuous_blocks() const { return continuous_; }

  /// A fresh context: initial states, zeroed signals of the declared sizes.
  [[nodiscard]] DiagramContext create_context() const;

  // ---- evaluation primitives (allocation-free after the first call) -------------------------

  /// Stacks every block's x_c into `xc` (size num_continuous_states()).
  void gather_continuous_state(const DiagramContext& ctx, Eigen::Ref<Eigen::VectorXd> xc) const;
  /// Scatters `xc` back into the blocks' states.
  void scatter_continuous_state(Eigen::Ref<const Eigen::VectorXd> xc, DiagramContext& ctx) const;
  /// dx_c/dt of the whole diagram at the context's current state (sampled outputs held).
  void derivatives(double t, DiagramContext& ctx, Eigen::Ref<Eigen::VectorXd> xcdot) const;
  /// The values the continuous blocks currently see on their inputs, stacked (size
  /// continuous_input_size()); the simulator compares them across an event to decide on a
  /// CVodeReInit.
  void continuous_block_inputs(double t, DiagramContext& ctx, Eigen::Ref<Eigen::VectorXd> u) const;
  [[nodiscard]] int continuous_input_size() const { return continuous_input_size_; }

  /// Marks which sampled blocks have a sample instant now (`due[i]` for sampled_blocks()[i]).
  void set_due(DiagramContext& ctx, const std::vector<char>& due) const;
  /// At a sample instant: evaluates the outputs the due blocks need (due sampled blocks are
  /// re-evaluated with their pre-update state, each with its update in one
  /// Block::output_and_update call; others hold), then commits every due update
  /// simultaneously (all of them read x_d[k]). `extra` lists further blocks whose outputs
  /// must be fresh afterwards (recorded or exported outputs), or is empty.
  void sample(double t, DiagramContext& ctx, const std::vector<char>& extra_outputs) const;
  /// Evaluates everything `blocks_needed` (a mask over blocks) depends on, without updates.
  void evaluate(double t, DiagramContext& ctx, const std::vector<char>& blocks_needed) const;
  /// Evaluates every block's outputs once, treating sampled blocks as due (their initial held
  /// outputs). Call once before the first instant.
  void initialize_outputs(double t, DiagramContext& ctx) const;

  /// Mask of the blocks whose outputs `where` depends on (itself included).
  [[nodiscard]] std::vector<char> dependencies_of_output(PortLocator where) const;

 private:
  friend class DiagramBuilder;
  Diagram() = default;
  void finalize();  // validates and precomputes; called by DiagramBuilder::build()
  // at_instant: the call of sample(), where a due block with discrete state also computes
  // x_d[k+1] (Block::output_and_update); elsewhere outputs only.
  void evaluate_block(double t, int b, DiagramContext& ctx, bool at_instant) const;
  // The masked blocks in evaluation order, side by side where they may be (file comment);
  // held_too: sampled blocks that are not due as well (the first outputs).
  void evaluate_masked(double t, DiagramContext& ctx, const std::vector<char>& mask, bool at_instant,
                       bool held_too = false) const;

  std::vector<std::shared_ptr<const Block>> blocks_;
  std::vector<std::string> names_;
  std::vector<std::vector<InputSource>> sources_;
  std::vector<PortSpec> exported_inputs_;
  std::vector<PortLocator> exported_outputs_;
  std::vector<std::string> exported_output_names_;

  std::vector<int> order_;
  std::vector<int> sampled_;
  std::vector<int> continuous_;
  std::vector<char> is_sampled_;
  std::vector<int> xc_offset_;
  int num_xc_ = 0;
  int continuous_input_size_ = 0;
  std::vector<std::vector<char>> needs_for_outputs_;  // per block: blocks its outputs depend on
  std::vector<std::vector<char>> needs_for_inputs_;   // per block: blocks its inputs depend on
  std::vector<char> derivative_mask_;
  std::vector<char> inputs_precede_;  // per block: every source comes before it in order_
  std::vector<int> concurrency_;      // per block: Block::concurrent_outputs() (>= 1)
};

}  // namespace saccade::model
