// Rate-limited first-order zoom lens; see zoom_lens.hpp.
#include "model/plants/zoom_lens.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/field_error.hpp"

namespace saccade::model::plants {

void ZoomLensParams::validate() const {
  auto bad = [](const char* field, const char* what) {
    throw FieldError("ZoomLensParams", field, what);
  };
  if (!(std::isfinite(min_focal_length) && min_focal_length > 0.0)) bad("min_focal_length", "must be > 0");
  if (!(std::isfinite(max_focal_length) && max_focal_length > min_focal_length)) {
    bad("max_focal_length", "must be > min_focal_length");
  }
  if (!(std::isfinite(time_constant) && time_constant > 0.0)) bad("time_constant", "must be > 0");
  if (!(std::isfinite(max_rate) && max_rate > 0.0)) bad("max_rate", "must be > 0");
  if (!(initial_focal_length >= min_focal_length && initial_focal_length <= max_focal_length)) {
    bad("initial_focal_length", "must lie in [min_focal_length, max_focal_length]");
  }
}

ZoomLensParams ZoomLensParams::from_yaml(const config::ConfigNode& node) {
  ZoomLensParams p;
  p.min_focal_length = node.get_or("min_focal_length", p.min_focal_length);
  p.max_focal_length = node.get_or("max_focal_length", p.max_focal_length);
  p.time_constant = node.get_or("time_constant", p.time_constant);
  p.max_rate = node.get_or("max_rate", p.max_rate);
  p.initial_focal_length = node.get_or("initial_focal_length", p.initial_focal_length);
  node.build([&] { p.validate(); });  // its own checks, reported against this node
  return p;
}

ZoomLens::ZoomLens(const ZoomLensParams& params) : params_(params) {
  params_.validate();
  declare_input(PortSpec::vector("focal_length_command", 1, "m"));
  declare_output(PortSpec::vector("focal_length", 1, "m"));
  declare_continuous_state(1);
}

BlockState ZoomLens::initial_state() const {
  return BlockState{Eigen::VectorXd::Constant(1, params_.initial_focal_length), Eigen::VectorXd()};
}

void ZoomLens::derivatives(double, const BlockState& x, const InputPorts& u, Eigen::Ref<Eigen::VectorXd> xdot) const {
  const double f_ref = std::clamp(u[0][0], params_.min_focal_length, params_.max_focal_length);
  xdot[0] = std::clamp((f_ref - x.xc[0]) / params_.time_constant, -params_.max_rate, params_.max_rate);
}

void ZoomLens::output(double, const BlockState& x, const InputPorts&, OutputPorts& y) const { y[0][0] = x.xc[0]; }

}  // namespace saccade::model::plants
