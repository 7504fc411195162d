// Reading shares the lens dataset's reader (identification/dataset_folder.hpp: strict header,
// one message per bad field);
// rendering uses the scene renderer with the thin lens at (f(z), a(p, z)) of the truth map and
// pinhole intrinsics at f(z), the model CameraRenderBlock's zoom input uses.
#include "identification/focus/focus_dataset.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "identification/csv_line.hpp"
#include "identification/dataset_folder.hpp"
#include "model/config/yaml_config.hpp"
#include "model/scene/renderer.hpp"

namespace saccade::identification::focus {

namespace fs = std::filesystem;

FocusDataset read_focus_dataset(const std::string& directory) {
  FocusDataset ds;
  ds.directory = directory;
  ds.pixel_pitch = read_dataset_pixel_pitch(directory);
  const std::vector<std::string> known{"image", "kind", "distance_m", "zoom_position", "focus_position", "size_m"};
  DatasetIndex ix = open_dataset_index(directory, known, known, "image, kind, distance_m, zoom_position, focus_position, size_m");
  for_each_dataset_row(ix, [&](const DatasetRow& r) {
    FocusDatasetRow row;
    row.line = r.line();
    row.image = r.field("image");
    if (row.image.empty()) r.fail("image", "is empty");
    const std::string& kind = r.field("kind");
    if (kind == "focus") {
      row.kind = FocusDatasetRow::Kind::kFocus;
    } else if (kind == "size") {
      row.kind = FocusDatasetRow::Kind::kSize;
    } else {
      r.fail("kind", fmt::format("must be 'focus' or 'size', got '{}'", kind));
    }
    row.distance = r.number("distance_m");
    if (!(row.distance > 0.0)) r.fail("distance_m", "must be > 0");
    row.zoom = r.number("zoom_position");
    row.focus = r.number("focus_position");
    for (const auto& [v, name] : {std::pair{row.zoom, "zoom_position"}, std::pair{row.focus, "focus_position"}}) {
      if (v < 0.0 || v > 1.0) r.fail(name, "must be in [0, 1]");
    }
    if (row.kind == FocusDatasetRow::Kind::kSize) {
      if (r.field("size_m").empty()) r.fail("size_m", "is empty; a size image needs the disc diameter");
      row.size = r.number("size_m");
      if (!(*row.size > 0.0)) r.fail("size_m", "must be > 0");
    }
    ds.rows.push_back(std::move(row));
  });
  return ds;
}

void generate_focus_dataset(const model::optics::LensMap& truth, const FocusDatasetGeneration& g, const std::string& directory) {
  namespace scene = model::scene;
  namespace optics = model::optics;
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the dataset folder: {}", directory, ec.message()));
  std::ostringstream index;
  index << "image,kind,distance_m,zoom_position,focus_position,size_m\n";
  scene::SensorSettings sensor;
  sensor.width = g.width;
  sensor.height = g.height;
  sensor.output = scene::SensorOutput::kBgr;
  sensor.noise = g.noise;
  const auto still = [](double) { return Eigen::Isometry3d::Identity(); };
  int count = 0;
  auto render = [&](const std::shared_ptr<scene::Scene>& s, double zoom, double focus, const std::string& name) {
    const double f = truth.focal_length(zoom);
    // a(p, z) of the truth map; a lens focused past infinity is rendered at a very far plane.
    const double a = std::min(truth.distance_for_focus(focus, zoom), 1e6);
    const scene::CameraOptics optics_at{optics::CameraIntrinsics::from_lens(f, g.pixel_pitch, g.width, g.height),
                                        optics::ThinLens(f, g.f_number, std::max(a, 1.01 * f)), g.pixel_pitch};
    const scene::SceneRenderer renderer(s);
    scene::RenderCache cache;
    cv::Mat image;
    renderer.render(optics_at, sensor, still, 1.0, sensor.reference_exposure, g.seed * 1000003ULL + static_cast<std::uint64_t>(count++),
                    cache, image);
    const std::string path = (fs::path(directory) / name).string();
    if (!cv::imwrite(path, image)) throw std::runtime_error(fmt::format("{}: cannot write image", path));
  };
  const int steps = static_cast<int>(std::lround(1.0 / g.sweep_step));
  for (size_t zi = 0; zi < g.zooms.size(); ++zi) {
    const double zoom = g.zooms[zi];
    for (size_t di = 0; di < g.distances.size(); ++di) {
      const double d = g.distances[di];
      // A flat checkered target filling at most 60 % of the view, facing the camera.
      const double half = 0.5 * std::min(g.target_size, 0.6 * g.width * g.pixel_pitch * d / truth.focal_length(zoom));
      auto s = std::make_shared<scene::Scene>();
      s->targets.push_back({scene::EllipsoidTarget(Eigen::Vector3d(half, half, 1e-3 * half), scene::TargetPattern::kChecker),
                            std::make_shared<scene::LinearTrajectory>(Eigen::Vector3d(0, 0, d), Eigen::Vector3d::Zero())});
      for (int k = 0; k <= steps; ++k) {
        const double p = std::min(1.0, k * g.sweep_step);
        const std::string name = fmt::format("focus_z{}_d{}_{:03d}.png", zi, di, k);
        render(s, zoom, p, name);
        index << fmt::format("{},focus,{:.9g},{:.9g},{:.9g},\n", name, d, zoom, p);
      }
    }
    // The size image: a bright disc on the axis, in focus.
    const double d = g.size_distance;
    const double diameter = std::min(g.disc_diameter, 0.3 * g.width * g.pixel_pitch * d / truth.focal_length(zoom));
    auto s = std::make_shared<scene::Scene>();
    s->targets.push_back({scene::EllipsoidTarget(Eigen::Vector3d(0.5 * diameter, 0.5 * diameter, 5e-4 * diameter),
                                                 scene::TargetPattern::kSolid, Eigen::Vector3d(0, 0, 0), 0.7),
                          std::make_shared<scene::LinearTrajectory>(Eigen::Vector3d(0, 0, d), Eigen::Vector3d::Zero())});
    const double p = std::clamp(truth.focus_for_distance(d, zoom), 0.0, 1.0);
    const std::string name = fmt::format("size_z{}.png", zi);
    render(s, zoom, p, name);
    index << fmt::format("{},size,{:.9g},{:.9g},{:.9g},{:.9g}\n", name, d, zoom, p, diameter);
  }
  const std::string yaml_path = (fs::path(directory) / "dataset.yaml").string();
  std::ofstream yaml(yaml_path);
  yaml << "# Rendered by saccade's focus dataset generator (identification/focus/focus_dataset.hpp).\n"
       << fmt::format("pixel_pitch_m: {:.9g}\n", g.pixel_pitch);
  if (!yaml) throw std::runtime_error(fmt::format("{}: cannot write", yaml_path));
  const std::string index_path = (fs::path(directory) / "index.csv").string();
  std::ofstream out(index_path);
  out << index.str();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", index_path));
}

}  // namespace saccade::identification::focus
