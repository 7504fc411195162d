// world.imperfections of the Zhao et al. system; see zhao2011_imperfections.hpp.
#include "systems/zhao2011/zhao2011_imperfections.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "identification/calibration/calibration_covariance.hpp"
#include "identification/calibration/calibration_report.hpp"
#include "identification/calibration/head_chessboard_calibration.hpp"
#include "model/imperfections/calibration_error.hpp"
#include "model/whole_steps.hpp"

namespace saccade::systems::zhao2011 {

namespace {
constexpr const char* kFixedExposure =
    "is not modelled for the Zhao head (its high-speed cameras run at a fixed exposure and colour balance)";
}  // namespace

void read_zhao2011_imperfections(const model::config::ConfigNode& root, Zhao2011Config& c) {
  namespace cal = identification::calibration;
  c.imperfections = model::imperfections::WorldImperfections::from_root(root);
  c.world_head = std::make_shared<const model::optics::CameraHead>(c.head->head);
  const auto world = root.optional_child("world");
  const auto imp = world ? world->optional_child("imperfections") : std::nullopt;
  if (!imp) return;
  const auto& w = c.imperfections;
  const auto whole = [&](double value, double step, const char* key, const char* grid) {
    if (!model::whole_steps(value, step)) imp->fail(key, fmt::format("must be a whole number of {} ({} s)", grid, step));
  };
  whole(w.pan_tilt_readout.delay, c.imperfection_step(), "pan_tilt_readout.delay", "a quarter frame");
  whole(w.camera_timing.frame_latency, c.frame_period, "camera_timing.frame_latency", "1 / camera.frame_rate");
  // Oike et al.'s PTU command link and two computers have no counterpart on this head.
  if (w.command_link.enabled()) imp->fail("command_link.jitter", "is not modelled for the Zhao head (position-mode servos)");
  if (w.partner_link.enabled()) imp->fail("partner_link.delay", "is not modelled for the Zhao head (one computer)");
  // The paper's high-speed camera heads run at a fixed exposure (III-A names none other; a
  // 500 fps tracker cannot let its exposure and colour balance wander under eq. (8)'s fixed
  // thresholds): no auto exposure or white balance (docs/imperfections.md).
  if (w.lighting.auto_exposure.enabled()) imp->fail("auto_exposure.time_constant", kFixedExposure);
  if (w.lighting.white_balance.enabled()) imp->fail("white_balance.time_constant", kFixedExposure);
  const auto& spec = w.calibration;
  if (spec.model == model::imperfections::CalibrationErrorSpec::Model::kReport) {
    // The lab's calibration (the report's) is the controller's; the truth one draw about it.
    const auto names = c.head->camera_names;
    const auto report = imp->child("calibration").build("report", [&] {
      return std::make_shared<const cal::CalibrationCovariance>(cal::load_calibration_covariance(spec.report));
    });
    const auto at = [&](const cal::RigCalibration& rig, const std::string& what) {
      return imp->child("calibration").build("report", [&] {
        return cal::calibrated_head(c.head->head, names, rig, fmt::format("{} ({})", spec.report, what));
      });
    };
    c.world_head = std::make_shared<const model::optics::CameraHead>(
        spec.enabled() ? at(cal::draw_rig(*report, spec.scale, w.seed), "the drawn truth") : at(report->estimate, "its calibration"));
    auto controller = std::make_shared<model::optics::CameraHeadConfig>(*c.head);
    controller->head = at(report->estimate, "its calibration");
    controller->calibration_file.reset();
    c.head = std::move(controller);
    c.calibration_report = report;
    return;
  }
  if (spec.enabled()) {
    c.world_head = std::make_shared<const model::optics::CameraHead>(
        imp->build("calibration", [&] { return model::imperfections::true_head(c.head->head, spec, w.seed); }));
  }
  if (spec.model != model::imperfections::CalibrationErrorSpec::Model::kChessboards) return;
  // The session is placed at the array's centre in the true camera 1's frame.
  const model::optics::HeadCamera& first = c.world_head->camera(1);
  Eigen::Vector3d centre_H = Eigen::Vector3d::Zero();
  for (const auto& cam : c.world_head->cameras()) centre_H += cam.position_H / c.world_head->camera_count();
  const Eigen::Vector3d centre_C1 = first.X_HC().inverse() * centre_H;
  const auto session = cal::zhao2011_chessboard_session(centre_C1);
  const auto names = c.head->camera_names;
  auto result = imp->child("calibration").build("model", [&] {
    return std::make_shared<const cal::CalibrationResult>(cal::calibrate_head_on_chessboards(*c.world_head, names, session));
  });
  auto controller = std::make_shared<model::optics::CameraHeadConfig>(*c.head);
  controller->head = cal::calibrated_head(c.head->head, names, *result);
  controller->calibration_file.reset();
  c.head = std::move(controller);
  c.chessboard_calibration = std::move(result);
}

nlohmann::json calibration_figures(const Zhao2011Config& c) {
  if (!c.world_head || (!c.imperfections.calibration.enabled() && !c.chessboard_calibration && !c.calibration_report)) {
    return nullptr;
  }
  nlohmann::json cams = nlohmann::json::array();
  for (int k = 1; k <= c.world_head->camera_count(); ++k) {
    const auto& t = c.world_head->camera(k);
    const auto& m = c.head->head.camera(k);
    nlohmann::json j = {
        {"camera", k},
        {"focal_error_rel", m.intrinsics.fx() / t.intrinsics.fx() - 1.0},
        {"principal_point_error_px", std::hypot(m.intrinsics.cx() - t.intrinsics.cx(), m.intrinsics.cy() - t.intrinsics.cy())},
        {"k1_error", m.intrinsics.distortion().k1 - t.intrinsics.distortion().k1},
        {"mount_rotation_error_mrad", 1e3 * Eigen::AngleAxisd(m.R_HC.transpose() * t.R_HC).angle()},
        {"centre_error_mm", 1e3 * (m.position_H - t.position_H).norm()},
        {"true_fx_px", t.intrinsics.fx()},
        {"model_fx_px", m.intrinsics.fx()}};
    if (k > 1) {
      // The pose relative to camera 1: what a camera-to-camera calibration finds.
      const auto& t1 = c.world_head->camera(1);
      const auto& m1 = c.head->head.camera(1);
      const Eigen::Isometry3d rel_t = t1.X_HC().inverse() * t.X_HC(), rel_m = m1.X_HC().inverse() * m.X_HC();
      j["relative_rotation_error_mrad"] = 1e3 * Eigen::AngleAxisd(rel_m.linear().transpose() * rel_t.linear()).angle();
      j["relative_centre_error_mm"] = 1e3 * (rel_m.translation() - rel_t.translation()).norm();
    }
    if (c.chessboard_calibration) {
      const auto& r = c.chessboard_calibration->cameras[static_cast<std::size_t>(k - 1)];
      j["fx_sd_px"] = r.intrinsics_std[0];
      j["cx_sd_px"] = r.intrinsics_std[2];
      j["cy_sd_px"] = r.intrinsics_std[3];
      j["views_used"] = r.views_used.size();
      j["rms_px"] = r.rms_px;
    }
    cams.push_back(j);
  }
  const char* model = c.chessboard_calibration ? "chessboards" : c.calibration_report ? "report" : "nominal";
  nlohmann::json out = {{"model", model}, {"cameras", cams}};
  if (c.chessboard_calibration) out["rms_px"] = c.chessboard_calibration->rms_px;
  if (c.calibration_report) out["report"] = c.calibration_report->source;
  return out;
}

void write_chessboard_calibration(const Zhao2011Config& c, const std::filesystem::path& out) {
  if (!c.chessboard_calibration) return;
  identification::calibration::write_calibration_outputs(*c.chessboard_calibration, out / "calibration.yaml",
                                                         out / "calibration_report.json");
}

}  // namespace saccade::systems::zhao2011
