// The lens identification command: measure, fit, write atomically.
#include "identification/lens/identify_lens.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "identification/lens/blur_measurement.hpp"
#include "identification/lens/lens_dataset.hpp"
#include "model/io/image_file.hpp"
#include "model/optics/measurement_error_model.hpp"

namespace saccade::identification::lens {

namespace fs = std::filesystem;

LensIdentification identify_lens(const std::string& dataset_dir, const LensIdentificationOptions& options) {
  const LensDataset ds = read_lens_dataset(dataset_dir);
  const std::string index = (fs::path(dataset_dir) / "index.csv").string();
  LensIdentification id;
  id.dataset = dataset_dir;
  id.pixel_pitch = ds.pixel_pitch;
  std::map<int, std::vector<LensObservation>> per_camera;
  for (const auto& row : ds.rows) {
    const std::string path = (fs::path(dataset_dir) / row.image).string();
    const cv::Mat image = model::io::read_image(path, cv::IMREAD_UNCHANGED);
    if (image.empty()) {
      throw std::runtime_error(fmt::format("{}: line {}: column image: cannot read {}", index, row.line, path));
    }
    if (id.image_width == 0) {
      id.image_width = image.cols;
      id.image_height = image.rows;
    }
    LensObservation obs;
    obs.depth = row.depth;
    obs.source = path;
    if (row.kind == LensDatasetRow::Kind::kPoint) {
      const PointMeasurement m = measure_point_blur(image, path);
      obs.kind = LensObservation::Kind::kBlur;
      obs.value_px = m.diameter_px;
      obs.resolved = m.resolved;
    } else {
      const DiscMeasurement m = measure_disc_diameter(image, path);
      obs.kind = LensObservation::Kind::kSize;
      obs.value_px = m.diameter_px;
      obs.object_size = *row.size;
    }
    per_camera[row.camera].push_back(obs);
  }
  int expected = 1;
  for (const auto& [camera, _] : per_camera) {
    if (camera != expected) {
      throw std::runtime_error(fmt::format("{}: cameras must be numbered 1..I without gaps; camera {} is missing", index, expected));
    }
    ++expected;
  }
  LensFitOptions fit = options.fit;
  fit.pixel_pitch = ds.pixel_pitch;
  for (const auto& [camera, observations] : per_camera) {
    try {
      id.cameras.push_back(fit_lens(camera, observations, fit));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("{}: {}", index, e.what()));
    }
  }
  if (id.cameras.size() >= 2) {
    std::vector<model::optics::ThinLens> lenses;
    for (const auto& c : id.cameras) lenses.push_back(c.lens);
    try {
      const model::optics::MeasurementErrorModel model(lenses, id.pixel_pitch, id.image_width, options.object_width);
      id.switching_points = model.switching_points();
    } catch (const std::exception& e) {
      id.switching_points_note = e.what();
    }
  } else {
    id.switching_points_note = "a single camera has no switching points";
  }
  return id;
}

std::string lens_yaml(const LensIdentification& id) {
  std::ostringstream y;
  y << "# Thin-lens parameters identified by `saccade identify lens` (docs/lens-identification.md)\n"
    << fmt::format("# from {}. The cameras entries replace those of configs/zhao2011/camera_head.yaml.\n", id.dataset)
    << "# The pixel pitch is not identifiable from pixel measurements; it is the dataset's.\n"
    << "sensor:\n"
    << fmt::format("  pixel_pitch: {:.9g}\n", id.pixel_pitch)
    << fmt::format("  width_px: {}\n", id.image_width)
    << fmt::format("  height_px: {}\n", id.image_height)
    << "cameras:\n";
  for (const auto& c : id.cameras) {
    y << fmt::format("  - number: {}\n", c.camera)
      << fmt::format("    focal_length_m: {:.12g}\n", c.lens.focal_length())
      << fmt::format("    f_number: {:.12g}\n", c.lens.f_number())
      << fmt::format("    focus_distance_m: {:.12g}\n", c.lens.focus_distance());
  }
  y << "identification:\n"
    << "  cameras:\n";
  for (const auto& c : id.cameras) {
    y << fmt::format("    - number: {}\n", c.camera)
      << fmt::format("      sd_focal_length_m: {:.6g}\n", c.sd_focal_length)
      << fmt::format("      sd_f_number: {:.6g}\n", c.sd_f_number)
      << fmt::format("      sd_focus_distance_m: {:.6g}\n", c.sd_focus_distance)
      << fmt::format("      correlation_f_F_a: [[{:.4f}, {:.4f}, {:.4f}], [{:.4f}, {:.4f}, {:.4f}], [{:.4f}, {:.4f}, {:.4f}]]\n",
                     c.correlation(0, 0), c.correlation(0, 1), c.correlation(0, 2), c.correlation(1, 0),
                     c.correlation(1, 1), c.correlation(1, 2), c.correlation(2, 0), c.correlation(2, 1),
                     c.correlation(2, 2))
      << fmt::format("      image_distance_m: {:.9g}\n", c.lens.image_distance())
      << fmt::format("      rms_blur_px: {:.4g}\n", c.rms_blur_px)
      << fmt::format("      rms_size_px: {:.4g}\n", c.rms_size_px)
      << fmt::format("      blur_images: {}\n", c.blur_used)
      << fmt::format("      blur_unresolved: {}\n", c.blur_unresolved)
      << fmt::format("      size_images: {}\n", c.size_used)
      << fmt::format("      converged: {}\n", c.converged ? "true" : "false");
  }
  if (id.switching_points.empty()) {
    y << "switching_points_m: []\n";
    std::string note = id.switching_points_note;
    for (char& ch : note) if (ch == '\n') ch = ' ';
    y << fmt::format("switching_points_note: \"{}\"\n", note);
  } else {
    y << "switching_points_m: [";
    for (size_t i = 0; i < id.switching_points.size(); ++i) y << (i ? ", " : "") << fmt::format("{:.6g}", id.switching_points[i]);
    y << "]\n";
  }
  return y.str();
}

LensIdentification run_identify_lens(const std::string& dataset_dir, const std::string& out_path,
                                     const LensIdentificationOptions& options) {
  LensIdentification id = identify_lens(dataset_dir, options);
  const std::string text = lens_yaml(id);
  const fs::path out(out_path);
  const fs::path tmp = out.parent_path() / (out.filename().string() + ".tmp");
  {
    std::ofstream f(tmp);
    f << text;
    f.close();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(fmt::format("{}: cannot write the lens YAML", out_path));
    }
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot write the lens YAML: {}", out_path, ec.message()));
  }
  return id;
}

}  // namespace saccade::identification::lens
