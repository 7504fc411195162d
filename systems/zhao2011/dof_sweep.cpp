// The depth-of-field sweep's config, diagram and measurement; see dof_sweep.hpp.
#include "systems/zhao2011/dof_sweep.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "estimation/blur_measure.hpp"
#include "model/config/input_limits.hpp"
#include "model/diagram_builder.hpp"
#include "model/primitives/sources.hpp"
#include "model/recorder.hpp"
#include "model/simulator.hpp"
#include "systems/progress.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"

namespace saccade::systems::zhao2011 {

namespace {

using model::config::ConfigNode;

// The flower at rest during each frame k's exposure at positions_[k] (an instant t belongs to
// the frame whose exposure interval (t_k - T, t_k] holds it, k = ceil(t / T)).
class FramePositionTrajectory final : public model::scene::Trajectory {
 public:
  FramePositionTrajectory(std::vector<Eigen::Vector3d> positions, double period) : positions_(std::move(positions)), period_(period) {}
  [[nodiscard]] model::scene::TargetState at(double t) const override {
    const long long k = std::max(0LL, static_cast<long long>(std::ceil(t / period_ - 1e-9)));
    return {positions_[std::min(positions_.size() - 1, static_cast<size_t>(k))], Eigen::Vector3d::Zero()};
  }

 private:
  std::vector<Eigen::Vector3d> positions_;
  double period_;
};

// Frame k of a depth's K frames: the flower's centre at depth z, moved across the head's axis
// by a sub-pixel offset, so that the K frames sample the pixel grid (the quantisation error of
// eq. (1) is an error over positions, not of one position): (u_k, v_k) = ((k + 1/2) / K - 1/2,
// frac(k phi + 1/2) - 1/2) pixels of camera 1 (the coarsest: fx = f_1 / delta), phi the golden
// ratio's fractional part; in the other cameras the same offset spans more pixels.
Eigen::Vector3d frame_position(const Zhao2011Config& c, double z, int k, int frames) {
  constexpr double kPhi = 0.6180339887498949;
  const double pixel = z / c.head->head.camera(1).intrinsics.fx();  // [m] at depth z
  const double u = (k + 0.5) / frames - 0.5;
  const double v = std::fmod(k * kPhi + 0.5, 1.0) - 0.5;
  return c.head->head.X_WH(0.0, 0.0) * Eigen::Vector3d(u * pixel, v * pixel, z);
}

}  // namespace

DofSweepConfig parse_dof_sweep_config(const ConfigNode& root) {
  DofSweepConfig d;
  read_zhao2011_imaging(root, d.system);
  const ConfigNode sweep = root.child("sweep");
  const double near = sweep.get<double>("near_m"), far = sweep.get<double>("far_m"), step = sweep.get<double>("step_m");
  if (!(near > 0.0)) sweep.fail("near_m", "must be > 0");
  if (!(far >= near)) sweep.fail("far_m", "must be >= near_m");
  if (!(step > 0.0)) sweep.fail("step_m", "must be > 0");
  const long long count = static_cast<long long>(std::floor((far - near) / step + 1e-9)) + 1;
  if (count > 1000) sweep.fail("step_m", fmt::format("gives {} depths (at most 1000)", count));
  for (long long j = 0; j < count; ++j) d.depths.push_back(near + static_cast<double>(j) * step);
  d.frames_per_depth = sweep.get_or<int>("frames_per_depth", d.frames_per_depth);
  if (d.frames_per_depth < 1 || d.frames_per_depth > 1000) sweep.fail("frames_per_depth", "must be in 1..1000");
  std::vector<Eigen::Vector3d> positions;
  for (double z : d.depths) {
    for (int k = 0; k < d.frames_per_depth; ++k) positions.push_back(frame_position(d.system, z, k, d.frames_per_depth));
  }
  d.system.trajectory = std::make_shared<const FramePositionTrajectory>(positions, d.system.frame_period);
  d.system.trajectory_description = fmt::format("at rest on the head's axis (within a pixel of camera 1 across it), {:g} to {:g} mm in {:g} mm steps, {} frames each",
                                                near * 1e3, d.depths.back() * 1e3, step * 1e3, d.frames_per_depth);
  d.system.duration = static_cast<double>(d.depths.size() * static_cast<size_t>(d.frames_per_depth)) * d.system.frame_period;
  (void)model::config::checked_samples(sweep, "frames_per_depth", d.system.duration, d.system.frame_period,
                                       model::config::kMaxRecordSamples, "frames (depths x frames_per_depth)");
  return d;
}

DofSweepRun run_dof_sweep(const DofSweepConfig& config) {
  const Zhao2011Config& c = config.system;
  Zhao2011Config sharp = c;
  sharp.render.defocus = false;  // the same frame without lens blur: the truth of the blob's size
  model::DiagramBuilder b;
  b.add<model::ConstantSource>("head_angles", Eigen::VectorXd::Zero(2), "rad");
  b.add<model::ConstantSource>("head_rates", Eigen::VectorXd::Zero(2), "rad/s");
  const auto head = std::make_shared<const model::optics::CameraHead>(c.head->head);
  const std::pair<const Zhao2011Config*, const char*> chains[] = {{&c, ""}, {&sharp, "_sharp"}};
  for (const auto& [chain, suffix] : chains) {
    const auto renderer = scene_renderer(*chain);
    const std::string vision = fmt::format("vision{}", suffix);
    b.add<estimation::ZhaoVisionBlock>(vision, chain->vision);
    b.connect("head_angles.y", vision + ".angles");
    for (int i = 1; i <= 4; ++i) {
      const std::string name = fmt::format("camera{}_{}", suffix, i);
      b.add<model::scene::CameraRenderBlock>(name, renderer, head, camera_render_settings(*chain, i));
      b.connect("head_angles.y", name + ".angles");
      b.connect("head_rates.y", name + ".rates");
      b.connect(name + ".frame", fmt::format("{}.frame_{}", vision, i));
    }
  }
  DofSweepRun run;
  run.depths = config.depths;
  const size_t frames = config.depths.size() * static_cast<size_t>(config.frames_per_depth);
  const auto K = static_cast<size_t>(config.frames_per_depth);
  std::array<std::vector<Eigen::Vector2d>, 4> truth;  // [camera - 1][k]: c* [px]
  std::array<std::vector<double>, 4> window;          // [camera - 1][j]: the moments' disc radius [px]
  const double flower_radius = model::scene::EllipsoidTarget::zhao2011_flower().bounding_radius();
  for (int i = 1; i <= 4; ++i) {
    const model::optics::HeadCamera& cam = c.head->head.camera(i);
    const Eigen::Isometry3d X_CW = c.head->head.X_WC(i, 0.0, 0.0).inverse();
    for (size_t k = 0; k < frames; ++k) {
      const auto px = cam.intrinsics.project(X_CW * c.trajectory->at(static_cast<double>(k) * c.frame_period).p_W);
      truth[static_cast<size_t>(i - 1)].push_back(px ? *px : Eigen::Vector2d::Constant(std::nan("")));
    }
    // Three flower radii and 8 px: room for a blur disc as wide as the flower and more.
    for (double z : config.depths) window[static_cast<size_t>(i - 1)].push_back(3.0 * cam.intrinsics.fx() * flower_radius / z + 8.0);
  }

  model::Simulator sim(b.build(), c.simulator);
  // The blur term's moments, on the raw frames of both chains at every frame instant (frame k
  // at t_k; the front end's results of that frame are recorded one frame later).
  std::array<std::vector<double>, 4> variance, sharp_variance;
  for (auto& v : variance) v.assign(frames, std::nan(""));
  for (auto& v : sharp_variance) v.assign(frames, std::nan(""));
  std::vector<model::PortLocator> ports;
  for (const char* suffix : {"", "_sharp"}) {
    for (int i = 1; i <= 4; ++i) ports.push_back(sim.diagram().output_locator(fmt::format("camera{}_{}.frame", suffix, i)));
  }
  sim.add_monitor(model::Period{c.frame_period, 0.0}, ports, [&](double t, const model::DiagramContext& ctx) {
    const auto k = static_cast<size_t>(std::llround(t / c.frame_period));
    if (k >= frames) return;
    const size_t j = k / K;
    for (size_t i = 0; i < 4; ++i) {
      const Eigen::Vector2d& centre = truth[i][k];
      if (!centre.allFinite()) continue;
      try {
        variance[i][k] = estimation::blob_intensity_moments(ctx.output(ports[i]).frame, centre, window[i][j]).variance;
        sharp_variance[i][k] = estimation::blob_intensity_moments(ctx.output(ports[4 + i]).frame, centre, window[i][j]).variance;
      } catch (const std::invalid_argument&) {
        // Nothing above the background (the flower outside the view): left unmeasured.
      }
    }
  });
  model::Recorder rec(sim, model::Period{c.frame_period, 0.0},
                      {"vision.centroids", "vision.mass", "vision.border", "vision_sharp.mass", "vision.frame_valid"});
  {
    Progress progress("simulate " + c.name, c.duration);
    const int chunks = std::max(1, static_cast<int>(std::ceil(c.duration / 0.02)));
    for (int k = 1; k <= chunks; ++k) {
      // One frame past the last so that its vision output (one frame late) is recorded.
      sim.advance_to(c.duration * k / chunks + (k == chunks ? 1.5 * c.frame_period : 0.0));
      progress.update(std::min(sim.time(), c.duration));
    }
    progress.finish();
  }

  const auto& valid = rec.column("vision.frame_valid");
  if (rec.times().size() < frames + 1) throw std::runtime_error(fmt::format("dof sweep: recorded {} instants, need {}", rec.times().size(), frames + 1));
  for (int i = 1; i <= 4; ++i) {
    auto& per_depth = run.frames[static_cast<size_t>(i - 1)];
    per_depth.assign(config.depths.size(), {});
    const auto& u = rec.column(fmt::format("vision.centroids[{}]", 2 * (i - 1)));
    const auto& v = rec.column(fmt::format("vision.centroids[{}]", 2 * (i - 1) + 1));
    const auto& mass = rec.column(fmt::format("vision.mass[{}]", i - 1));
    const auto& border = rec.column(fmt::format("vision.border[{}]", i - 1));
    const auto& sharp_mass = rec.column(fmt::format("vision_sharp.mass[{}]", i - 1));
    for (size_t k = 0; k < frames; ++k) {
      const size_t row = k + 1;  // frame k's features appear one frame later
      if (valid[row] < 0.5) throw std::runtime_error(fmt::format("dof sweep: frame {} was not processed", k));
      DofFrame f;
      f.mass = mass[row];
      f.sharp_mass = sharp_mass[row];
      f.centroid = {u[row], v[row]};
      f.border = border[row];
      f.variance = variance[static_cast<size_t>(i - 1)][k];
      f.sharp_variance = sharp_variance[static_cast<size_t>(i - 1)][k];
      f.truth = truth[static_cast<size_t>(i - 1)][k];
      per_depth[k / K].push_back(f);
    }
  }
  return run;
}

std::vector<std::vector<DofCell>> dof_cells(const DofSweepConfig& config, const DofSweepRun& run) {
  const Zhao2011Config& c = config.system;
  const model::optics::MeasurementErrorModel model = c.head->error_model();
  std::vector<std::vector<DofCell>> cells(run.depths.size());
  for (size_t j = 0; j < run.depths.size(); ++j) {
    for (int i = 1; i <= 4; ++i) {
      const size_t n = static_cast<size_t>(i - 1);
      cells[j].push_back(measure_dof_cell(i, run.depths[j], run.frames[n][j], model.lens(i), c.head->pixel_pitch,
                                          static_cast<double>(c.vision.min_mass), model.error(i, run.depths[j])));
    }
  }
  return cells;
}

}  // namespace saccade::systems::zhao2011
