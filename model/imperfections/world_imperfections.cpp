// Reading of the `world.imperfections:` section; see world_imperfections.hpp.
#include "model/imperfections/world_imperfections.hpp"

#include <limits>
#include <string>

#include <fmt/format.h>

namespace saccade::model::imperfections {

namespace {
double non_negative(const config::ConfigNode& n, const char* key, double fallback) {
  return n.get_or_in(key, fallback, 0.0, std::numeric_limits<double>::max());
}
}  // namespace

WorldImperfections WorldImperfections::from_yaml(const config::ConfigNode& node) {
  WorldImperfections w;
  w.seed = node.get_or<std::uint64_t>("seed", w.seed);
  if (const auto c = node.optional_child("calibration")) {
    auto& s = w.calibration;
    s.focal_length = non_negative(*c, "focal_length", s.focal_length);
    s.principal_point = non_negative(*c, "principal_point", s.principal_point);
    s.distortion = non_negative(*c, "distortion", s.distortion);
    s.rotation = non_negative(*c, "rotation", s.rotation);
    s.centre = non_negative(*c, "centre", s.centre);
    s.scale = non_negative(*c, "scale", s.scale);
    const auto model = c->get_or<std::string>("model", "nominal");
    if (model == "chessboards") s.model = CalibrationErrorSpec::Model::kChessboards;
    else if (model == "report") s.model = CalibrationErrorSpec::Model::kReport;
    else if (model != "nominal") c->fail("model", fmt::format("must be nominal, chessboards or report (got '{}')", model));
    if (s.model == CalibrationErrorSpec::Model::kReport) {
      // The report's covariance is the whole error model: no sd of the others' beside it.
      for (const char* key : {"focal_length", "principal_point", "distortion", "rotation", "centre"}) {
        if (c->has(key)) c->fail(key, "is drawn from the report's covariance with model: report (only scale applies)");
      }
      s.report = c->resolve_path(c->get<std::string>("report"));
    } else if (c->has("report")) {
      c->fail("report", "is read with model: report only");
    }
  }
  if (const auto r = node.optional_child("pan_tilt_readout")) {
    w.pan_tilt_readout.resolution = non_negative(*r, "resolution", 0.0);
    w.pan_tilt_readout.delay = r->get_or_in("delay", 0.0, 0.0, 1.0);
  }
  if (const auto l = node.optional_child("command_link")) w.command_link.jitter = l->get_or_in("jitter", 0.0, 0.0, 1.0);
  if (const auto p = node.optional_child("partner_link")) w.partner_link.delay = p->get_or_in("delay", 0.0, 0.0, 1.0);
  if (const auto d = node.optional_child("drive")) {
    w.drive.backlash = d->get_or_in("backlash", 0.0, 0.0, 0.5);  // [rad]; half a radian is no gear
    w.drive.dead_band = non_negative(*d, "dead_band", 0.0);
  }
  if (const auto t = node.optional_child("camera_timing")) {
    w.camera_timing.exposure_jitter = t->get_or_in("exposure_jitter", 0.0, 0.0, 0.1);
    w.camera_timing.frame_latency = t->get_or_in("frame_latency", 0.0, 0.0, 1.0);
  }
  w.lighting = LightingAndOptics::from_yaml(node);
  return w;
}

WorldImperfections WorldImperfections::from_root(const config::ConfigNode& root) {
  const auto world = root.optional_child("world");
  if (!world) return {};
  const auto imp = world->optional_child("imperfections");
  return imp ? from_yaml(*imp) : WorldImperfections{};
}

}  // namespace saccade::model::imperfections
