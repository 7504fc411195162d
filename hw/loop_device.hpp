// A device the fixed-rate loop reads and writes each cycle (ros2_control's hardware
// component: state interfaces in, command interfaces out).
//
// A LoopDevice declares named, sized, unit-tagged *states* (what read() measures: positions,
// velocities, images' features...) and *commands* (what write() sends: voltages, velocity
// commands) with the same PortSpec as block ports, and owns one preallocated buffer per
// state and per command. The loop binds them by name to the diagram's exported ports
// (LoopBinding): each cycle it copies state buffers into exported inputs before the diagram
// runs and exported outputs into command buffers before write(). So a system's assembly swaps
// only its boundary: the same diagram runs on a SimulatedMotorDevice or on a real driver.
//
// Frame states (cameras) are a second, separate list: declared with a frame PortSpec
// (PortSpec::image), each buffer is a cv::Mat *header* that read() points at the pixels the
// device owns (a FrameSource's newest-frame slot), so handing a frame to the diagram is a
// header assignment (a reference-count increment), never a pixel copy or an allocation. The
// pixels stay valid until the device's next read() that hands out a newer frame. Frame states
// are kept out of state_specs(), so everything that reads vector states (CommandGuard, safety
// supervisor, run logs) is unchanged; state and frame-state names share one namespace. A
// device that learns its image format only when it opens the camera declares the frame state
// with an empty format (0 x 0) and sets it in on_configure() (set_frame_format); the loop
// checks formats against the diagram after configuring the devices.
//
// Real-time contract: read() and write() are called on the loop thread only, in state
// kActive, with the nominal instant t_k = k T (s) and the nominal period T (s); they must not
// throw, allocate or block unboundedly. They return Status::error for a transient failure
// (counted), Status::deactivate for a condition the device cannot run through (the loop then
// stops everything and latches the fault). emergency_stop() may be called from any thread
// (the watchdog's) while read()/write() run; it must bring an actuator to its safe state
// without waiting on the loop thread. on_deactivate() must also leave an actuator safe.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

#include "hw/device.hpp"
#include "model/port.hpp"

namespace saccade::hw {

class LoopDevice : public Device {
 public:
  [[nodiscard]] const std::vector<model::PortSpec>& state_specs() const { return state_specs_; }
  [[nodiscard]] const std::vector<model::PortSpec>& command_specs() const { return command_specs_; }
  /// Index of the state named `name`. @throws std::invalid_argument naming device and state.
  [[nodiscard]] int state_index(const std::string& name) const;
  /// Index of the command named `name`. @throws std::invalid_argument naming device and command.
  [[nodiscard]] int command_index(const std::string& name) const;
  /// Frame states (PortKind::kFrame specs), in declaration order.
  [[nodiscard]] const std::vector<model::PortSpec>& frame_state_specs() const { return frame_specs_; }
  /// Index of the frame state named `name`, or -1 if there is none (no throw: binding looks up
  /// a name in both lists).
  [[nodiscard]] int find_frame_state(const std::string& name) const;
  /// Whether a vector state named `name` exists.
  [[nodiscard]] bool has_state(const std::string& name) const;
  /// Frame state buffer i (a header onto the device's pixels, written by read(); empty before
  /// the first frame).
  [[nodiscard]] const cv::Mat& frame_state_value(int i) const { return frames_[static_cast<size_t>(i)]; }

  /// State buffer i (written by read()).
  [[nodiscard]] const Eigen::VectorXd& state_value(int i) const { return states_[static_cast<size_t>(i)]; }
  /// Command buffer i (written by the loop, consumed by write()).
  [[nodiscard]] Eigen::VectorXd& command_value(int i) { return commands_[static_cast<size_t>(i)]; }
  [[nodiscard]] const Eigen::VectorXd& command_value(int i) const { return commands_[static_cast<size_t>(i)]; }

  /// Measures: fills the state buffers for instant t (s); period = nominal T (s).
  virtual Status read(double t, double period) noexcept = 0;
  /// Actuates: sends the command buffers for instant t (s).
  virtual Status write(double t, double period) noexcept = 0;

  /// Whether the device moves something; actuators are what a safe stop and the watchdog stop.
  [[nodiscard]] virtual bool is_actuator() const { return false; }
  /// Brings an actuator to its safe state now. Thread-safe; idempotent; default: nothing.
  virtual void emergency_stop() noexcept {}

 protected:
  explicit LoopDevice(std::string name) : Device(std::move(name)) {}
  /// Declares a state with a zeroed buffer; returns its index. @throws std::invalid_argument.
  int declare_state(model::PortSpec spec);
  /// Declares a command with a zeroed buffer; returns its index. @throws std::invalid_argument.
  int declare_command(model::PortSpec spec);
  [[nodiscard]] Eigen::VectorXd& mutable_state_value(int i) { return states_[static_cast<size_t>(i)]; }
  /// Declares a frame state (spec.kind == kFrame; a 0 x 0 format means "set at configure");
  /// returns its index. @throws std::invalid_argument naming device and state for a vector
  /// spec, a negative size, an empty name or a name already used by a state or frame state.
  int declare_frame_state(model::PortSpec spec);
  /// Sets frame state i's format (from on_configure(), once the device knows it).
  void set_frame_format(int i, model::FrameFormat format) { frame_specs_[static_cast<size_t>(i)].frame = format; }
  /// Frame state buffer i; read() assigns a header to it (`= frame.image`: no allocation).
  [[nodiscard]] cv::Mat& mutable_frame_state_value(int i) { return frames_[static_cast<size_t>(i)]; }

 private:
  std::vector<model::PortSpec> state_specs_, command_specs_, frame_specs_;
  std::vector<Eigen::VectorXd> states_, commands_;
  std::vector<cv::Mat> frames_;
};

}  // namespace saccade::hw
