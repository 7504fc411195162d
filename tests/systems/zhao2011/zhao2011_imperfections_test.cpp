// world.imperfections in the Zhao et al. system (zhao2011_imperfections.hpp): all off is the
// perfect world bit for bit, a known mount rotation moves the triangulated point as the hand
// calculation says, the realistic configs give the controller the chessboard-calibrated head,
// the light and the optics reach the cameras, and bad keys name file and key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "estimation/triangulation.hpp"
#include "identification/calibration/calibrate_cameras.hpp"
#include "identification/calibration/calibration_covariance.hpp"
#include "model/config/yaml_config.hpp"
#include "model/imperfections/calibration_error.hpp"
#include "model/optics/camera_head.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"
#include "systems/zhao2011/zhao2011_fringes.hpp"
#include "systems/zhao2011/zhao2011_imperfections.hpp"
#include "systems/zhao2011/zhao2011_system.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::systems::zhao2011 {
namespace {

namespace optics = model::optics;

std::string shipped_text(const std::string& name) {
  std::ifstream in(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/" + name);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `text` written as NAME next to a copy of camera_head.yaml; returns the file.
std::string write_config(const std::string& name, const std::string& text) {
  const auto dir = saccade::test_support::scratch_root() / "zhao2011_imperfections";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/camera_head.yaml", dir / "camera_head.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string file = (dir / name).string();
  std::ofstream(file) << text;
  return file;
}

Zhao2011Config parse(const std::string& file) {
  auto doc = model::config::ConfigDocument::load_file(file);
  (void)doc.root().get<std::string>("experiment");
  Zhao2011Config c = parse_zhao2011_config(doc.root());
  doc.check_all_used();
  return c;
}

std::string error_of(const std::string& appended) {
  const std::string file = write_config("bad.yaml", shipped_text("rotation.yaml") + appended);
  try {
    (void)parse(file);
  } catch (const model::config::ConfigError& e) {
    return std::string(e.what()).substr(file.size());
  }
  return "no ConfigError";
}

// Every column of two runs, value for value.
void expect_identical(const Zhao2011Run& a, const Zhao2011Run& b) {
  ASSERT_EQ(a.columns, b.columns);
  ASSERT_EQ(a.t, b.t);
  for (const auto& name : a.columns) {
    const auto& x = a.column(name);
    const auto& y = b.column(name);
    ASSERT_EQ(x.size(), y.size()) << name;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (std::isnan(x[k]) && std::isnan(y[k])) continue;
      ASSERT_EQ(x[k], y[k]) << name << " row " << k;
    }
  }
}

TEST(Zhao2011Imperfections, AllOffIsThePerfectWorldBitForBit) {
  // rotation.yaml as shipped; the same with every imperfection present at zero; and the
  // diagram as it was built before world.imperfections existed (the cameras render through the
  // controller's head: world_head unset).
  Zhao2011Config plain = parse(write_config("plain.yaml", shipped_text("rotation.yaml")));
  Zhao2011Config zeros = parse(write_config("zeros.yaml", shipped_text("rotation.yaml") + R"(
world:
  imperfections:
    seed: 5
    calibration: {focal_length: 0, principal_point: 0, distortion: 0, rotation: 0, centre: 0, model: nominal}
    pan_tilt_readout: {resolution: 0, delay: 0}
    command_link: {jitter: 0}
    partner_link: {delay: 0}
    illumination:
      window: {direction: [0, 0, 1], gain: 1.0, radius: 0.1}
      gradient: {per_metre: [0, 0, 0], origin: [0, 0, 1]}
    auto_exposure: {time_constant: 0}
    white_balance: {time_constant: 0}
    optics: {psf_sigma: 0, olpf_separation: 0}
)"));
  EXPECT_FALSE(zeros.imperfections.any());
  Zhao2011Config before = plain;
  before.world_head.reset();
  for (Zhao2011Config* c : {&plain, &zeros, &before}) c->duration = 0.1;
  const Zhao2011Run a = run_zhao2011(before, true, false, "test");
  expect_identical(a, run_zhao2011(plain, true, false, "test"));
  expect_identical(a, run_zhao2011(zeros, true, false, "test"));
  EXPECT_GT(a.t.size(), 40u);
}

// The horizontal pair (3, 2) of eq. (13), baseline p = 23 mm, sees a point at depth z = 0.35 m
// midway between them, level with both. With camera 3 truly turned by alpha = 1 mrad about its
// y axis (the model does not know it), the model intersects the ray of camera 2, slope
// tan(beta) = (p/2) / z, with that of camera 3, slope tan(phi - alpha), tan(phi) = -(p/2) / z:
// z' = p / (tan(beta) - tan(phi - alpha)) = 0.344747997 m (5.25 mm short) and
// x' = -p/2 + z' tan(beta) = -0.1726 mm (off the midline).
TEST(Zhao2011Imperfections, KnownMountRotationShiftsTheTriangulatedPointByTheRayIntersection) {
  const optics::CameraHead model = optics::zhao2011_camera_head();
  const double p = optics::kZhao2011ArrayPitch, z = 0.35, alpha = 1e-3;
  model::imperfections::CameraCalibrationError e;
  e.rotation = Eigen::Vector3d(0.0, alpha, 0.0);
  std::vector<optics::HeadCamera> cams = model.cameras();
  cams[2] = model::imperfections::true_camera(cams[2], e);
  const optics::CameraHead truth(cams, model.mount());
  const Eigen::Vector3d p_H(0.0, -p / 2.0, z);  // cameras 2 and 3 are at y = -p/2 (upper row)
  const auto image = [&](int k) {
    return *truth.camera(k).intrinsics.project(truth.X_WC(k, 0.0, 0.0).inverse() * p_H);
  };
  const auto r = estimation::stereo(model, 3, 2, 0.0, 0.0, image(3), image(2));
  ASSERT_EQ(r.status, estimation::TriangulationStatus::kOk);
  const double tan_beta = (p / 2.0) / z, phi = std::atan(-(p / 2.0) / z);
  const double z_expected = p / (tan_beta - std::tan(phi - alpha));
  EXPECT_NEAR(z_expected, 0.34474799679776086, 1e-12);  // the hand calculation's number
  EXPECT_NEAR(r.point_W.z(), z_expected, 1e-9);
  EXPECT_NEAR(r.point_W.x(), -p / 2.0 + z_expected * tan_beta, 1e-9);
  EXPECT_NEAR(r.point_W.y(), -p / 2.0, 1e-9);
  // Without the rotation the model finds the point itself.
  const auto exact = estimation::stereo(model, 3, 2, 0.0, 0.0,
                                        *model.camera(3).intrinsics.project(model.X_WC(3, 0, 0).inverse() * p_H),
                                        *model.camera(2).intrinsics.project(model.X_WC(2, 0, 0).inverse() * p_H));
  EXPECT_NEAR((exact.point_W - p_H).norm(), 0.0, 1e-12);
}


TEST(Zhao2011Imperfections, RealisticConfigGivesTheControllerTheChessboardHead) {
  // The shipped configs/zhao2011/rotation_realistic.yaml: the world's head is the drawn truth,
  // the controller's the calibration of it. The calibrated fx, cx, cy lie within 3 of the sds
  // the calibration reports; the datasheet head's fx is more than 5 of them off (measured
  // 6.3-47 sds: the focal-length draw at 2 % is what the calibration resolves).
  const Zhao2011Config c = parse(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/rotation_realistic.yaml");
  const optics::CameraHead nominal = parse(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/rotation.yaml").head->head;
  ASSERT_TRUE(c.chessboard_calibration);
  for (int k = 1; k <= 4; ++k) {
    const auto& t = c.world_head->camera(k).intrinsics;
    const auto& m = c.head->head.camera(k).intrinsics;
    const auto& n = nominal.camera(k).intrinsics;
    const auto& sd = c.chessboard_calibration->cameras[static_cast<std::size_t>(k - 1)].intrinsics_std;
    EXPECT_LT(std::abs(m.fx() - t.fx()), 3.0 * sd[0]) << "camera " << k;
    EXPECT_LT(std::abs(m.cx() - t.cx()), 3.0 * sd[2]) << "camera " << k;
    EXPECT_LT(std::abs(m.cy() - t.cy()), 3.0 * sd[3]) << "camera " << k;
    EXPECT_GT(std::abs(n.fx() - t.fx()), 5.0 * sd[0]) << "camera " << k;
  }
  // Camera 1's pose on the platform is not what a chessboard calibration finds: it keeps its
  // nominal mount, and with it the drawn rotation error.
  EXPECT_EQ(c.head->head.camera(1).R_HC, nominal.camera(1).R_HC);
  const auto figures = calibration_figures(c);
  ASSERT_FALSE(figures.is_null());
  EXPECT_EQ(figures["model"], "chessboards");
  EXPECT_NEAR(figures["cameras"][0]["mount_rotation_error_mrad"].get<double>(),
              1e3 * Eigen::AngleAxisd(c.world_head->camera(1).R_HC).angle(), 1e-9);
}

TEST(Zhao2011Imperfections, ReportModelGivesTheControllerTheReportAndTheWorldADraw) {
  // configs/zhao2011/rotation_report.yaml: the controller holds the shipped report's
  // calibration, the world the rig drawn from its covariance with the config's seed (1).
  namespace cal = identification::calibration;
  const std::string source = std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/";
  const Zhao2011Config c = parse(source + "rotation_report.yaml");
  const cal::CalibrationCovariance report = cal::load_calibration_covariance(source + "calibration/head_calibration_report.json");
  const cal::RigCalibration truth = cal::draw_rig(report, 1.0, 1);
  const optics::CameraHead nominal = parse(source + "rotation.yaml").head->head;
  ASSERT_TRUE(c.calibration_report);
  const auto relative = [](const optics::CameraHead& h, int k) { return h.camera(1).X_HC().inverse() * h.camera(k).X_HC(); };
  for (int k = 1; k <= 4; ++k) {
    const auto i = static_cast<std::size_t>(k - 1);
    const auto& m = c.head->head.camera(k).intrinsics;
    const auto& t = c.world_head->camera(k).intrinsics;
    const auto& e = report.estimate.cameras[i].intrinsics;
    const auto& d = truth.cameras[i].intrinsics;
    EXPECT_EQ(m.fx(), e.fx) << k;
    EXPECT_EQ(m.cy(), e.cy) << k;
    EXPECT_EQ(m.distortion().k1, e.k1) << k;
    EXPECT_EQ(t.fx(), d.fx) << k;
    EXPECT_EQ(t.fy(), d.fy) << k;
    EXPECT_EQ(t.cx(), d.cx) << k;
    EXPECT_EQ(t.distortion().k2, d.k2) << k;
    EXPECT_NE(t.fx(), m.fx()) << k;
    if (k == 1) continue;
    // Camera k relative to camera 1 is the drawn X_CkC1's inverse: R^T, -R^T t.
    const auto& x = truth.extrinsics[i - 1];
    const Eigen::Isometry3d rel = relative(*c.world_head, k);
    EXPECT_LT((rel.linear() - x.R.transpose()).cwiseAbs().maxCoeff(), 1e-12) << k;
    EXPECT_LT((rel.translation() + x.R.transpose() * x.t).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
  // Camera 1's pose on the platform is not in the report: nominal in both heads.
  EXPECT_EQ(c.head->head.camera(1).R_HC, nominal.camera(1).R_HC);
  EXPECT_EQ(c.world_head->camera(1).position_H, nominal.camera(1).position_H);
  EXPECT_EQ(calibration_figures(c)["model"], "report");
  // scale: 0, the truth is the report's calibration itself.
  std::string text = shipped_text("rotation_report.yaml");
  const auto at = text.rfind("scale: 1.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "scale: 0.0");
  const auto file = text.rfind("calibration/head_calibration_report.json");  // the key, not the comment
  ASSERT_NE(file, std::string::npos);
  text.replace(file, 0, source);
  const Zhao2011Config zero = parse(write_config("report_zero.yaml", text));
  for (int k = 1; k <= 4; ++k) {
    EXPECT_EQ(zero.world_head->camera(k).intrinsics.fx(), zero.head->head.camera(k).intrinsics.fx()) << k;
    EXPECT_EQ(zero.world_head->camera(k).X_HC().matrix(), zero.head->head.camera(k).X_HC().matrix()) << k;
  }
}

TEST(Zhao2011Imperfections, LightAndOpticsReachEveryCameraAndTheOpticsSoftenTheFringes) {
  // The keys of Oike et al.'s section, read by the same reader: the scene the cameras render
  // is lit by the window and the gradient, and every camera's render settings carry the lens
  // PSF and the OLPF. Off, neither is there.
  const Zhao2011Config ideal = parse(write_config("ideal.yaml", shipped_text("rotation.yaml")));
  const Zhao2011Config lit = parse(write_config("lit.yaml", shipped_text("rotation.yaml") + R"(
world:
  imperfections:
    illumination:
      window: {direction: [-0.25, -0.05, 1.0], gain: 6.0, colour: [0.85, 1.0, 1.25], radius: 0.12, softness: 0.08}
      gradient: {per_metre: [0.08, 0, 0], origin: [0, 0, 2.5]}
    optics: {psf_sigma: 3.0e-6, olpf_separation: 1.0e-5}
)"));
  const auto lit_renderer = scene_renderer(lit);  // kept: `light` refers into it
  const auto& light = lit_renderer->scene().light;
  EXPECT_EQ(light.window.gain, 6.0);
  EXPECT_NEAR(light.window.direction_W.z(), 1.0 / std::sqrt(0.25 * 0.25 + 0.05 * 0.05 + 1.0), 1e-15);
  EXPECT_EQ(light.gradient.per_metre, Eigen::Vector3d(0.08, 0.0, 0.0));
  EXPECT_FALSE(scene_renderer(ideal)->scene().light.enabled());
  for (int i = 1; i <= 4; ++i) {
    EXPECT_EQ(camera_render_settings(lit, i).optical_filter.psf_sigma, 3.0e-6) << i;
    EXPECT_EQ(camera_render_settings(lit, i).optical_filter.olpf_separation, 1.0e-5) << i;
    EXPECT_FALSE(camera_render_settings(ideal, i).optical_filter.enabled()) << i;
  }
  // The shipped optics config against the ideal one, on the background alone (eq. (8)'s pixels
  // at the patch edges, two frames per pose of the 3 x 3 grid): the OLPF removes part of the
  // demosaic fringes in every camera, a third of them overall (docs/zhao2011.md section 12 has
  // the summary's figures: 28.0, 11.3, 16.1, 18.2 -> 18.4, 8.9, 9.6, 9.4 pixels).
  const Zhao2011Config optics = parse(std::string(SACCADE_SOURCE_DIR) + "/configs/zhao2011/rotation_optics.yaml");
  const auto sharp = background_fringe_pixels(ideal, 2), soft = background_fringe_pixels(optics, 2);
  double sharp_total = 0.0, soft_total = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_GT(sharp[i], 5.0) << "camera " << i + 1;
    EXPECT_LT(soft[i], sharp[i]) << "camera " << i + 1;
    sharp_total += sharp[i];
    soft_total += soft[i];
  }
  EXPECT_LT(soft_total, 0.8 * sharp_total);
}

TEST(Zhao2011Imperfections, BadKeysNameFileAndKey) {
  EXPECT_EQ(error_of("world:\n  imperfections:\n    auto_exposure: {time_constant: 0.5}\n"),
            ": world.imperfections.auto_exposure.time_constant: is not modelled for the Zhao head (its high-speed "
            "cameras run at a fixed exposure and colour balance)");
  EXPECT_EQ(error_of("world:\n  imperfections:\n    white_balance: {time_constant: 2}\n"),
            ": world.imperfections.white_balance.time_constant: is not modelled for the Zhao head (its high-speed "
            "cameras run at a fixed exposure and colour balance)");
  EXPECT_EQ(error_of("world:\n  imperfections:\n    calibration: {model: lab}\n"),
            ": world.imperfections.calibration.model: must be nominal, chessboards or report (got 'lab')");
  EXPECT_EQ(error_of("world:\n  imperfections:\n    calibration: {distortion: -0.1}\n"),
            ": world.imperfections.calibration.distortion: must be >= 0, got -0.1");
  EXPECT_EQ(error_of("world:\n  imperfections:\n    calibration: {model: report, report: r.json, rotation: 1.0e-3}\n"),
            ": world.imperfections.calibration.rotation: is drawn from the report's covariance with model: report (only "
            "scale applies)");
  EXPECT_EQ(error_of("world:\n  imperfections:\n    calibration: {rotation: 1.0e-3, report: r.json}\n"),
            ": world.imperfections.calibration.report: is read with model: report only");
  EXPECT_EQ(error_of("world:\n  imperfections:\n    partner_link: {delay: 0.03}\n"),
            ": world.imperfections.partner_link.delay: is not modelled for the Zhao head (one computer)");
  EXPECT_EQ(error_of("world:\n  imperfections:\n    calibration: {rotation: 1.0e-3, spin: 2}\n"),
            ": world.imperfections.calibration.spin: unknown key");
}

}  // namespace
}  // namespace saccade::systems::zhao2011
