// Lens dataset reading and rendering; the format is in the header and in
// docs/lens-identification.md.
#include "identification/lens/lens_dataset.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "model/io/input_file.hpp"
#include "model/config/input_limits.hpp"
#include "model/config/yaml_config.hpp"
#include "identification/csv_line.hpp"
#include "identification/dataset_folder.hpp"
#include "model/scene/renderer.hpp"

namespace saccade::identification::lens {

namespace fs = std::filesystem;

LensDataset read_lens_dataset(const std::string& directory) {
  LensDataset ds;
  ds.directory = directory;
  ds.pixel_pitch = read_dataset_pixel_pitch(directory);
  DatasetIndex ix = open_dataset_index(directory, {"camera", "depth_m", "image", "kind", "size_m"},
                                       {"camera", "depth_m", "image", "kind"},
                                       "camera, depth_m, image, kind and optionally size_m");
  for_each_dataset_row(ix, [&](const DatasetRow& r) {
    LensDatasetRow row;
    row.line = r.line();
    const double camera = r.number("camera");
    if (camera != std::floor(camera) || camera < 1 || camera > model::config::kMaxCameraNumber) {
      r.fail("camera", fmt::format("must be a camera number in [1, {}], got '{}'", model::config::kMaxCameraNumber,
                                   r.field("camera")));
    }
    row.camera = static_cast<int>(camera);
    row.depth = r.number("depth_m");
    if (!(row.depth > 0.0)) r.fail("depth_m", "must be > 0");
    row.image = r.field("image");
    if (row.image.empty()) r.fail("image", "is empty");
    const std::string& kind = r.field("kind");
    if (kind == "point") {
      row.kind = LensDatasetRow::Kind::kPoint;
    } else if (kind == "disc") {
      row.kind = LensDatasetRow::Kind::kDisc;
      if (r.field("size_m").empty()) r.fail("size_m", "is empty; a disc needs its diameter");
      row.size = r.number("size_m");
      if (!(*row.size > 0.0)) r.fail("size_m", "must be > 0");
    } else {
      r.fail("kind", fmt::format("must be 'point' or 'disc', got '{}'", kind));
    }
    ds.rows.push_back(std::move(row));
  });
  return ds;
}

void generate_lens_dataset(const model::optics::CameraHead& head, double pixel_pitch, const LensDatasetGeneration& g,
                           const std::string& directory) {
  namespace scene = model::scene;
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the dataset folder: {}", directory, ec.message()));
  std::ostringstream index;
  index << "camera,depth_m,image,kind,size_m\n";
  const auto still = [](double) { return Eigen::Isometry3d::Identity(); };
  for (const auto& cam : head.cameras()) {
    const auto& K = cam.intrinsics;
    const scene::CameraOptics optics{K, cam.lens, pixel_pitch};
    std::vector<double> depths;
    const auto k = static_cast<size_t>(cam.number - 1);
    if (k < g.depths.size()) depths = g.depths[k];
    if (depths.empty()) {
      const double a = cam.lens.focus_distance();
      for (int i = 0; i < 10; ++i) depths.push_back(0.1 * a * std::pow(30.0, i / 9.0));
    }
    scene::SensorSettings sensor;
    sensor.width = K.width();
    sensor.height = K.height();
    sensor.noise = g.noise;
    const Eigen::Vector2d pixel(K.width() / 2, K.height() / 2);
    for (size_t i = 0; i < depths.size(); ++i) {
      const double z = depths[i];
      const Eigen::Vector3d p = K.unproject(pixel, z);
      // Point: emission for a plateau of about 0.7 of white: its flux E pi rho^2 spreads over
      // pi d^2/4 pixels (or stays in one pixel when d < 1).
      const double d = std::max(1.0, cam.lens.circle_of_confusion(z) / pixel_pitch);
      const double rho = g.point_radius_px;
      const double emission = 0.7 * std::max(1.0 / std::numbers::pi, d * d / 4.0) / (rho * rho);
      const double radius_m = rho * z / K.fx();
      auto point = std::make_shared<scene::Scene>();
      point->targets.push_back({scene::EllipsoidTarget(Eigen::Vector3d::Constant(radius_m), scene::TargetPattern::kSolid,
                                                       Eigen::Vector3d(0, 0, 0), emission),
                                std::make_shared<scene::LinearTrajectory>(p, Eigen::Vector3d::Zero())});
      // Disc: a flat black ellipsoid that emits 0.7 of white, facing the camera; at most 30 %
      // of the image width across, so its measurement window stays inside the image.
      auto disc = std::make_shared<scene::Scene>();
      const double size = std::min(g.disc_diameter, 0.3 * K.width() * z / K.fx());
      const double R = 0.5 * size;
      disc->targets.push_back({scene::EllipsoidTarget(Eigen::Vector3d(R, R, 1e-3 * R), scene::TargetPattern::kSolid,
                                                      Eigen::Vector3d(0, 0, 0), 0.7),
                               std::make_shared<scene::LinearTrajectory>(p, Eigen::Vector3d::Zero())});
      for (const bool is_point : {true, false}) {
        const scene::SceneRenderer renderer(is_point ? point : disc);
        scene::RenderCache cache;
        cv::Mat image;
        const std::uint64_t seed = g.seed * 1000003ULL + static_cast<std::uint64_t>(cam.number) * 1009ULL + i * 2 + (is_point ? 0 : 1);
        renderer.render(optics, sensor, still, 1.0, sensor.reference_exposure, seed, cache, image);
        const std::string name = fmt::format("cam{}_{}_{:02d}.png", cam.number, is_point ? "point" : "disc", i);
        const std::string path = (fs::path(directory) / name).string();
        if (!cv::imwrite(path, image)) throw std::runtime_error(fmt::format("{}: cannot write image", path));
        if (is_point) {
          index << fmt::format("{},{:.9g},{},point,\n", cam.number, z, name);
        } else {
          index << fmt::format("{},{:.9g},{},disc,{:.9g}\n", cam.number, z, name, size);
        }
      }
    }
  }
  const std::string yaml_path = (fs::path(directory) / "dataset.yaml").string();
  std::ofstream yaml(yaml_path);
  yaml << "# Rendered by saccade's lens dataset generator (identification/lens/lens_dataset.hpp).\n"
       << fmt::format("pixel_pitch_m: {:.9g}\n", pixel_pitch);
  if (!yaml) throw std::runtime_error(fmt::format("{}: cannot write", yaml_path));
  const std::string index_path = (fs::path(directory) / "index.csv").string();
  std::ofstream out(index_path);
  out << index.str();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", index_path));
}

}  // namespace saccade::identification::lens
