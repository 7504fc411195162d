// Constant, step and clock sources; see sources.hpp.
#include "model/primitives/sources.hpp"

#include <cmath>
#include <stdexcept>

namespace saccade::model {

ConstantSource::ConstantSource(Eigen::VectorXd value, std::string unit) : value_(std::move(value)) {
  if (value_.size() < 1) throw std::invalid_argument("ConstantSource: value must have at least one element");
  declare_output(PortSpec::vector("y", static_cast<int>(value_.size()), std::move(unit)));
}

void ConstantSource::output(double, const BlockState&, const InputPorts&, OutputPorts& y) const { y[0] = value_; }

StepSource::StepSource(Eigen::VectorXd initial, Eigen::VectorXd final_value, double step_time, Period period,
                       std::string unit)
    : initial_(std::move(initial)), final_(std::move(final_value)), step_time_(step_time), period_(period) {
  if (initial_.size() < 1 || initial_.size() != final_.size()) {
    throw std::invalid_argument("StepSource: initial and final must have the same size >= 1");
  }
  if (!(period_.T > 0.0)) throw std::invalid_argument("StepSource: period must be > 0");
  declare_output(PortSpec::vector("y", static_cast<int>(initial_.size()), std::move(unit)));
}

void StepSource::output(double t, const BlockState&, const InputPorts&, OutputPorts& y) const {
  // The 1e-12 s guard makes an instant that equals step_time up to rounding count as stepped.
  y[0] = t + 1e-12 >= step_time_ ? final_ : initial_;
}

ClockSource::ClockSource(double offset, Period period) : offset_(offset), period_(period) {
  if (!std::isfinite(offset_)) throw std::invalid_argument("ClockSource: offset must be finite");
  if (!(period_.T > 0.0)) throw std::invalid_argument("ClockSource: period must be > 0");
  declare_output(PortSpec::vector("y", 1, "s"));
}

void ClockSource::output(double t, const BlockState&, const InputPorts&, OutputPorts& y) const {
  y[0] = Eigen::VectorXd::Constant(1, t + offset_);
}

}  // namespace saccade::model
