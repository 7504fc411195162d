// The one abstraction of saccade: a block with explicit dynamics.
//
// A block is const and stateless. Its parameters are fixed (and validated) in its constructor;
// its state lives outside, in a BlockState owned by whoever runs it (the Simulator or the
// hardware FixedRateLoop), so one block object runs unchanged in simulation and on hardware.
//
//   continuous:  dx_c/dt  = f_c(t, x, u)                 derivatives()
//   discrete:    x_d[k+1] = f_d(t_k, x[k], u[k])         update(), at t_k = offset + k T
//   output:      y        = g(t, x, u)                   output()
//
// Sample-and-hold: a block with a period is *sampled*. Its output is evaluated only at its
// sample instants t_k (with the pre-update state x_d[k] and the inputs at t_k) and held until
// t_{k+1}; update() at t_k sees the same x_d[k] and u(t_k). A block without a period is
// evaluated whenever its outputs are needed (continuous blocks and stateless maps).
// A block may have continuous state or a period, not both.
//
// Feedthrough: direct_feedthrough(in, out) says whether output `out` depends on input `in`
// at the same instant. The default is the conservative `true`; blocks whose outputs come from
// their state override it, which is what lets a diagram close a feedback loop.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/port.hpp"
#include "model/port_values.hpp"

namespace saccade::model {

/// A periodic sample schedule: instants t_k = offset + k * T for integer k >= 0.
/// Instants are always computed from k, never accumulated, so they do not drift.
struct Period {
  double T = 0.0;       ///< period, s (> 0)
  double offset = 0.0;  ///< first instant, s (>= 0)

  /// t_k = offset + k T.
  [[nodiscard]] double instant(long long k) const { return offset + static_cast<double>(k) * T; }
};

/// The state of one block: continuous part x_c (integrated) and discrete part x_d (updated at
/// sample instants). Owned by a simulator or a hardware loop, never by the block.
struct BlockState {
  Eigen::VectorXd xc;
  Eigen::VectorXd xd;
};

/// Base class of every block. See the file comment for the semantics.
class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  [[nodiscard]] const std::vector<PortSpec>& input_ports() const { return inputs_; }
  [[nodiscard]] const std::vector<PortSpec>& output_ports() const { return outputs_; }
  [[nodiscard]] int num_inputs() const { return static_cast<int>(inputs_.size()); }
  [[nodiscard]] int num_outputs() const { return static_cast<int>(outputs_.size()); }
  /// Index of the input named `name`. @throws std::invalid_argument if there is none.
  [[nodiscard]] int input_index(std::string_view name) const;
  /// Index of the output named `name`. @throws std::invalid_argument if there is none.
  [[nodiscard]] int output_index(std::string_view name) const;

  [[nodiscard]] int num_continuous_states() const { return num_xc_; }
  [[nodiscard]] int num_discrete_states() const { return num_xd_; }

  /// The sample schedule of a sampled block; nullopt for continuous or stateless blocks.
  [[nodiscard]] virtual std::optional<Period> period() const { return std::nullopt; }

  /// Initial state; the default is all zeros at the declared sizes.
  [[nodiscard]] virtual BlockState initial_state() const;

  /// dx_c/dt. Called only for blocks with continuous state; `xdot` has num_continuous_states().
  virtual void derivatives(double t, const BlockState& x, const InputPorts& u,
                           Eigen::Ref<Eigen::VectorXd> xdot) const;

  /// x_d[k+1]. Called at the block's sample instants; `xd_next` arrives holding x_d[k], so a
  /// block may write only the elements that change.
  virtual void update(double t, const BlockState& x, const InputPorts& u,
                      Eigen::Ref<Eigen::VectorXd> xd_next) const;

  /// y = g(t, x, u). Vector outputs arrive sized as declared.
  virtual void output(double t, const BlockState& x, const InputPorts& u, OutputPorts& y) const = 0;

  /// At a sampled block's instant t_k: y = g(t_k, x[k], u) and x_d[k+1] = f_d(t_k, x[k], u)
  /// together (`xd_next` arrives holding x_d[k]). At the sample instants of a block with
  /// discrete state the Diagram calls this instead of output() and update(), so a block whose
  /// output and update compute the same step (a tracker's frame, a filter's correction)
  /// overrides it and computes that step once per instant. (Not for a block one of whose
  /// sources comes after it in the evaluation order, i.e. closes a loop through an input
  /// without feedthrough: its update must wait for that source, so it gets output() and, after
  /// the instant's evaluation, update().) An override must give exactly what output() and
  /// update() give; the default calls the two.
  virtual void output_and_update(double t, const BlockState& x, const InputPorts& u, OutputPorts& y,
                                 Eigen::Ref<Eigen::VectorXd> xd_next) const;

  /// Whether output `output_port` depends on input `input_port` at the same instant.
  [[nodiscard]] virtual bool direct_feedthrough(int input_port, int output_port) const;

  /// How many blocks of one instant, this one included, may have their output() (or
  /// output_and_update()) run at once on different threads: 1 (the default) never beside
  /// another. A block answering more promises that those calls touch only its own state,
  /// inputs and outputs and data that is safe to share between threads; the Diagram then
  /// evaluates a run of such blocks that do not read each other side by side (model/diagram.hpp),
  /// with the same results as one after another. The camera render blocks answer their
  /// renderer's `render.threads`: one instant's cameras are rendered in parallel.
  [[nodiscard]] virtual int concurrent_outputs() const { return 1; }

 protected:
  Block() = default;
  /// Declares an input port; returns its index. @throws std::invalid_argument on a bad spec.
  int declare_input(PortSpec spec);
  /// Declares an output port; returns its index. @throws std::invalid_argument on a bad spec.
  int declare_output(PortSpec spec);
  void declare_continuous_state(int n);
  void declare_discrete_state(int n);

 private:
  std::vector<PortSpec> inputs_;
  std::vector<PortSpec> outputs_;
  int num_xc_ = 0;
  int num_xd_ = 0;
};

}  // namespace saccade::model
