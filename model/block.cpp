// Port bookkeeping and the defaults of Block; see block.hpp for the semantics.
#include "model/block.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace saccade::model {

std::string describe(const PortSpec& spec) {
  if (spec.kind == PortKind::kFrame) {
    return fmt::format("frame {}x{} type {}", spec.frame.rows, spec.frame.cols, spec.frame.type);
  }
  return fmt::format("size {} [{}]", spec.size, spec.unit);
}

namespace {
void validate(const PortSpec& spec, const std::vector<PortSpec>& existing, const char* what) {
  if (spec.name.empty()) throw std::invalid_argument(fmt::format("{} port with an empty name", what));
  if (spec.name.find('.') != std::string::npos) {
    throw std::invalid_argument(fmt::format("{} port '{}': names may not contain '.'", what, spec.name));
  }
  if (spec.kind == PortKind::kVector && (spec.size < 1 || spec.unit.empty())) {
    throw std::invalid_argument(
        fmt::format("{} port '{}': a vector port needs size >= 1 and a unit", what, spec.name));
  }
  if (spec.kind == PortKind::kFrame && (spec.frame.rows < 1 || spec.frame.cols < 1)) {
    throw std::invalid_argument(fmt::format("{} port '{}': a frame port needs rows, cols >= 1", what, spec.name));
  }
  for (const auto& other : existing) {
    if (other.name == spec.name) {
      throw std::invalid_argument(fmt::format("{} port '{}' declared twice", what, spec.name));
    }
  }
}

int find_port(const std::vector<PortSpec>& ports, std::string_view name, const char* what) {
  for (size_t i = 0; i < ports.size(); ++i) {
    if (ports[i].name == name) return static_cast<int>(i);
  }
  std::string known;
  for (const auto& p : ports) known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument(fmt::format("no {} port '{}' (has: {})", what, name, known.empty() ? "none" : known));
}
}  // namespace

int Block::input_index(std::string_view name) const { return find_port(inputs_, name, "input"); }
int Block::output_index(std::string_view name) const { return find_port(outputs_, name, "output"); }

BlockState Block::initial_state() const {
  return BlockState{Eigen::VectorXd::Zero(num_xc_), Eigen::VectorXd::Zero(num_xd_)};
}

void Block::derivatives(double, const BlockState&, const InputPorts&, Eigen::Ref<Eigen::VectorXd> xdot) const {
  SACCADE_CHECK(xdot.size() == 0);  // a block with continuous state must override this
}

void Block::update(double, const BlockState&, const InputPorts&, Eigen::Ref<Eigen::VectorXd> xd_next) const {
  SACCADE_CHECK(xd_next.size() == 0);  // a block with discrete state must override this
}

void Block::output_and_update(double t, const BlockState& x, const InputPorts& u, OutputPorts& y,
                              Eigen::Ref<Eigen::VectorXd> xd_next) const {
  output(t, x, u, y);
  update(t, x, u, xd_next);
}

bool Block::direct_feedthrough(int, int) const { return true; }

int Block::declare_input(PortSpec spec) {
  validate(spec, inputs_, "input");
  inputs_.push_back(std::move(spec));
  return num_inputs() - 1;
}

int Block::declare_output(PortSpec spec) {
  validate(spec, outputs_, "output");
  outputs_.push_back(std::move(spec));
  return num_outputs() - 1;
}

void Block::declare_continuous_state(int n) {
  if (n < 0) throw std::invalid_argument("negative number of continuous states");
  num_xc_ = n;
}

void Block::declare_discrete_state(int n) {
  if (n < 0) throw std::invalid_argument("negative number of discrete states");
  num_xd_ = n;
}

}  // namespace saccade::model
