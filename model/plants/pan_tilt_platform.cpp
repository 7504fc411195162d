// Two-axis platform: head inertia, gravity, axis coupling and the block; see the header.
#include "model/plants/pan_tilt_platform.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "model/field_error.hpp"

namespace saccade::model::plants {

DcMotorParams PanTiltParams::default_pan_motor() {
  DcMotorParams p;
  p.load_inertia = 2.0e-4;  // tilt motor + bracket about the pan axis, estimate (docs/motor-model.md)
  return p;
}

DcMotorParams PanTiltParams::default_tilt_motor() {
  DcMotorParams p;
  p.load_inertia = 0.0;
  return p;
}

namespace {
void rethrow_prefixed(const DcMotorParams& m, const char* axis) {
  try {
    m.validate();
  } catch (const FieldError& e) {
    throw e.within("PanTiltParams", axis);  // the motor's "x" is the platform's "pan.x"
  }
}

void require(bool ok, const char* field, const char* what, double value) {
  if (!ok) throw FieldError("PanTiltParams", field, fmt::format("must be {} (got {})", what, value));
}
}  // namespace

void PanTiltParams::validate() const {
  rethrow_prefixed(pan, "pan");
  rethrow_prefixed(tilt, "tilt");
  require(std::isfinite(head.mass) && head.mass > 0.0, "head.mass", "finite and > 0", head.mass);
  require(std::isfinite(head.length) && head.length > 0.0, "head.length", "finite and > 0", head.length);
  require(std::isfinite(head.width) && head.width > 0.0, "head.width", "finite and > 0", head.width);
  require(std::isfinite(head.height) && head.height > 0.0, "head.height", "finite and > 0", head.height);
  require(std::isfinite(head.com_forward), "head.com_forward", "finite", head.com_forward);
  require(std::isfinite(head.com_up), "head.com_up", "finite", head.com_up);
  require(std::isfinite(gravity) && gravity >= 0.0, "gravity", "finite and >= 0", gravity);
}

PanTiltParams PanTiltParams::from_yaml(const config::ConfigNode& node) {
  PanTiltParams p;
  // Keys missing from an axis mapping keep the platform's defaults (whose load_inertia excludes
  // the head), not the single-axis defaults (which include it).
  if (const auto n = node.optional_child("pan")) p.pan = DcMotorParams::from_yaml(*n, default_pan_motor());
  if (const auto n = node.optional_child("tilt")) p.tilt = DcMotorParams::from_yaml(*n, default_tilt_motor());
  if (const auto h = node.optional_child("head")) {
    p.head.mass = h->get_or("mass", p.head.mass);
    p.head.length = h->get_or("length", p.head.length);
    p.head.width = h->get_or("width", p.head.width);
    p.head.height = h->get_or("height", p.head.height);
    p.head.com_forward = h->get_or("com_forward", p.head.com_forward);
    p.head.com_up = h->get_or("com_up", p.head.com_up);
  }
  p.gravity = node.get_or("gravity", p.gravity);
  node.build([&] { p.validate(); });  // its own checks, reported against this node
  return p;
}

namespace {
double com_radius(const CameraHead& h, double tilt) { return h.com_forward * std::cos(tilt) - h.com_up * std::sin(tilt); }
double com_height(const CameraHead& h, double tilt) { return h.com_forward * std::sin(tilt) + h.com_up * std::cos(tilt); }
}  // namespace

double tilt_inertia(const PanTiltParams& p) {
  const CameraHead& h = p.head;
  return p.tilt.total_inertia() + h.inertia_y() +
         h.mass * (h.com_forward * h.com_forward + h.com_up * h.com_up);
}

double pan_inertia(const PanTiltParams& p, double tilt) {
  const CameraHead& h = p.head;
  const double s = std::sin(tilt), c = std::cos(tilt), r = com_radius(h, tilt);
  return p.pan.total_inertia() + h.inertia_x() * s * s + h.inertia_z() * c * c + h.mass * r * r;
}

double pan_inertia_slope(const PanTiltParams& p, double tilt) {
  const CameraHead& h = p.head;
  return (h.inertia_x() - h.inertia_z()) * std::sin(2.0 * tilt) -
         2.0 * h.mass * com_radius(h, tilt) * com_height(h, tilt);
}

double gravity_torque(const PanTiltParams& p, double tilt) {
  return -p.head.mass * p.gravity * com_radius(p.head, tilt);
}

PanTiltPlatform::PanTiltPlatform(PanTiltParams params) : params_(std::move(params)) {
  params_.validate();
  declare_input(PortSpec::vector("voltage", 2, "V"));
  declare_output(PortSpec::vector("angles", 2, "rad"));
  declare_output(PortSpec::vector("velocities", 2, "rad/s"));
  declare_output(PortSpec::vector("currents", 2, "A"));
  declare_continuous_state(6);
}

void PanTiltPlatform::derivatives(double, const BlockState& x, const InputPorts& u,
                                  Eigen::Ref<Eigen::VectorXd> xdot) const {
  const Eigen::Vector3d pan = x.xc.segment<3>(0);
  const Eigen::Vector3d tilt = x.xc.segment<3>(3);
  const double phi = tilt[1];
  const double omega_p = pan[2], omega_t = tilt[2];
  const double slope = pan_inertia_slope(params_, phi);
  // Coupling and gravity enter each axis as external torques opposing the motor.
  const double pan_external = slope * omega_t * omega_p;
  const double tilt_external = -0.5 * slope * omega_p * omega_p - gravity_torque(params_, phi);
  xdot.segment<3>(0) = axis_derivatives(params_.pan, pan_inertia(params_, phi), pan, u[kVoltage][0], pan_external);
  xdot.segment<3>(3) = axis_derivatives(params_.tilt, tilt_inertia(params_), tilt, u[kVoltage][1], tilt_external);
}

void PanTiltPlatform::output(double, const BlockState& x, const InputPorts&, OutputPorts& y) const {
  y[kAngles] << x.xc[1], x.xc[4];
  y[kVelocities] << x.xc[2], x.xc[5];
  y[kCurrents] << x.xc[0], x.xc[3];
}

bool PanTiltPlatform::direct_feedthrough(int, int) const { return false; }

}  // namespace saccade::model::plants
