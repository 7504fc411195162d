// JSON report of a calibration.
#include "identification/calibration/calibration_report.hpp"

#include <cmath>
#include <cstdint>

#include <opencv2/imgcodecs.hpp>

#include "model/io/atomic_output.hpp"
#include "identification/calibration/calibration_covariance.hpp"
#include "identification/calibration/calibration_yaml.hpp"

namespace saccade::identification::calibration {

namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json matrix(const Eigen::Matrix3d& M) {
  json rows = json::array();
  for (int i = 0; i < 3; ++i) {
    rows.push_back({num(M(i, 0)), num(M(i, 1)), num(M(i, 2))});
  }
  return rows;
}

json camera_matrix(const Intrinsics& k) { return matrix(k.K()); }

json distortion(const Intrinsics& k) { return {num(k.k1), num(k.k2), num(k.p1), num(k.p2), num(k.k3)}; }

json vec3(const Eigen::Vector3d& v) { return {num(v.x()), num(v.y()), num(v.z())}; }

json arr3(const std::array<double, 3>& a) { return {num(a[0]), num(a[1]), num(a[2])}; }

}  // namespace

nlohmann::json calibration_report_json(const CalibrationResult& r) {
  json out;
  out["board"] = {{"type", r.board.is_charuco() ? "charuco" : "chessboard"},
                  {"spec", r.board.spec_text()},
                  {"cols", r.board.cols},
                  {"rows", r.board.rows},
                  {"square_m", r.board.square_m}};
  if (r.board.charuco) {
    out["board"]["squares"] = {r.board.cols + 1, r.board.rows + 1};
    out["board"]["marker_m"] = r.board.charuco->marker_m;
    out["board"]["dictionary"] = r.board.charuco->dictionary;
  }
  out["cameras"] = json::array();
  for (std::size_t c = 0; c < r.cameras.size(); ++c) {
    const auto& rep = r.cameras[c];
    const auto& cam = r.rig.cameras[c];
    json std_json = nullptr;
    if (r.solution.covariance_available) {
      std_json = json::object();
      for (std::size_t i = 0; i < Intrinsics::kNames.size(); ++i) {
        std_json[Intrinsics::kNames[i]] = num(rep.intrinsics_std[i]);
      }
    }
    json view_rms = json::array();
    for (double v : rep.view_rms_px) {
      view_rms.push_back(num(v));
    }
    const CameraCoverage& cover = r.coverage.at(c);
    json view_tilt = json::array();
    for (double v : cover.view_tilt_deg) {
      view_tilt.push_back(num(v));
    }
    int corners_used = 0;
    for (const auto& v : r.corners.at(c).views) {
      corners_used += v.found ? static_cast<int>(v.corners.size()) : 0;
    }
    out["cameras"].push_back({{"name", rep.name},
                              {"folder", rep.folder},
                              {"image_size", {cam.image_size.width, cam.image_size.height}},
                              {"rms_px", num(rep.rms_px)},
                              {"K", camera_matrix(cam.intrinsics)},
                              {"distortion", distortion(cam.intrinsics)},
                              {"std", std_json},
                              {"views_used", rep.views_used},
                              {"views_rejected", rep.views_rejected},
                              {"view_rms_px", view_rms},
                              {"corners_used", corners_used},
                              {"coverage", num(cover.coverage)},
                              {"coverage_cells", cover.cells_covered},
                              {"tilt_deg",
                               {{"min", num(cover.tilt_min_deg)},
                                {"max", num(cover.tilt_max_deg)},
                                {"range", num(cover.tilt_range_deg)}}},
                              {"view_tilt_deg", view_tilt}});
  }
  out["extrinsics"] = json::array();
  for (std::size_t e = 0; e < r.rig.extrinsics.size(); ++e) {
    const auto& x = r.rig.extrinsics[e];
    const auto& s = r.extrinsics_std[e];
    out["extrinsics"].push_back({{"from", x.from},
                                 {"to", x.to},
                                 {"R", matrix(x.R)},
                                 {"t", vec3(x.t)},
                                 {"baseline_m", num(x.baseline_m)},
                                 {"rvec_std_rad", arr3(s.rotation_std_rad)},
                                 {"t_std_m", arr3(s.translation_std_m)},
                                 {"baseline_std_m", num(s.baseline_std_m)}});
  }
  out["rms_px"] = num(r.rms_px);
  out["sigma_px"] = num(r.solution.sigma_px);
  out["covariance_available"] = r.solution.covariance_available;
  out["parameter_covariance"] = parameter_covariance_json(r);
  out["outliers"] = json::array();
  for (const auto& o : r.outliers) {
    out["outliers"].push_back({{"camera", o.camera},
                               {"view", o.view},
                               {"file", o.file},
                               {"rms_px", num(o.rms_px)},
                               {"threshold_px", num(o.threshold_px)}});
  }
  out["settings"] = {{"huber_scale_px", r.options.bundle_adjustment.huber_scale_px},
                     {"outlier_factor", r.options.outlier_factor},
                     {"outlier_min_px", r.options.outlier_min_px},
                     {"min_views", r.options.min_views}};
  out["solver"] = {{"iterations", r.solution.iterations},
                   {"initial_cost", num(r.solution.initial_cost)},
                   {"final_cost", num(r.solution.final_cost)},
                   {"converged", r.solution.converged},
                   {"termination", r.solution.termination}};

  json cv_json;
  cv_json["cameras"] = json::array();
  for (std::size_t c = 0; c < r.opencv.cameras.size(); ++c) {
    const auto& m = r.opencv.cameras[c];
    json used = json::array();
    for (int v : m.views) {
      used.push_back(r.corners[c].views[static_cast<std::size_t>(v)].file);
    }
    cv_json["cameras"].push_back({{"name", m.name},
                                  {"rms_px", num(m.rms_px)},
                                  {"K", camera_matrix(m.intrinsics)},
                                  {"distortion", distortion(m.intrinsics)},
                                  {"views_used", used}});
  }
  cv_json["extrinsics"] = json::array();
  for (const auto& p : r.opencv.pairs) {
    cv_json["extrinsics"].push_back(
        {{"from", r.corners[static_cast<std::size_t>(p.first)].name},
         {"to", r.corners[static_cast<std::size_t>(p.second)].name},
         {"R", matrix(p.second_from_first.R)},
         {"t", vec3(p.second_from_first.t)},
         {"baseline_m", num(p.baseline_m)},
         {"rms_px", num(p.rms_px)},
         {"views", p.views.size()},
         {"flags", p.fix_intrinsic ? "CALIB_FIX_INTRINSIC" : "CALIB_USE_INTRINSIC_GUESS"}});
  }
  if (r.opencv.rig_reprojection) {
    cv_json["rms_px"] = num(r.opencv.rig_reprojection->rms_px);
    json per_camera = json::array();
    for (double v : r.opencv.rig_reprojection->camera_rms_px) {
      per_camera.push_back(num(v));
    }
    cv_json["cameras_rms_px"] = per_camera;
  } else {
    cv_json["rms_px"] = nullptr;
    cv_json["cameras_rms_px"] = nullptr;
  }
  out["opencv"] = cv_json;
  out["warnings"] = r.warnings;
  return out;
}

void write_calibration_report(const CalibrationResult& result, const std::filesystem::path& path) {
  model::io::write_file_atomically(path, calibration_report_json(result).dump(2) + "\n");
}

std::vector<std::pair<std::filesystem::path, std::string>> coverage_image_files(const CalibrationResult& result,
                                                                                const std::filesystem::path& dir) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  for (std::size_t c = 0; c < result.coverage.size(); ++c) {
    std::vector<std::uint8_t> png;
    cv::imencode(".png", coverage_image(result.corners.at(c), result.coverage[c]), png);
    files.emplace_back(dir / ("coverage_" + model::io::file_safe_name(result.coverage[c].camera) + ".png"),
                       std::string(png.begin(), png.end()));
  }
  return files;
}

void write_calibration_outputs(const CalibrationResult& result, const std::filesystem::path& yaml,
                               const std::optional<std::filesystem::path>& json_path,
                               const std::vector<std::pair<std::filesystem::path, std::string>>& extra) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  files.emplace_back(yaml, calibration_yaml_text(result.rig, result.rms_px, result.board));
  if (json_path) {
    files.emplace_back(*json_path, calibration_report_json(result).dump(2) + "\n");
    for (auto& f : coverage_image_files(result, json_path->parent_path())) {
      files.push_back(std::move(f));
    }
  }
  files.insert(files.end(), extra.begin(), extra.end());
  model::io::write_files_atomically(files);
}

}  // namespace saccade::identification::calibration
