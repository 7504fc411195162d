// Frames per second of the scene renderer (model/scene/renderer) in the two papers' settings:
// one Zhao et al. 512 x 512 Bayer camera (camera 2, f = 6 mm) seeing the flower on the Fig. 9
// circle at 0.35 m, with a still platform (background-cache hits) and a panning platform
// (a new background every frame; the pan goes back and forth between -0.2 and 0.2 rad at the
// case's speed, so every run sees the same views however many frames it takes); and one Oike
// et al. 640 x 480 BGR camera seeing a walking head at 2 m, still and panning; each with
// render.quality reference and fast, in one run.
// OpenCV runs single-threaded (cv::setNumThreads(1)), so the CPU time is the whole cost on one
// core (with worker threads, their spinning would count in process time and their work would
// not count in thread time). Each benchmark reports `fps`, frames per CPU second of this
// thread, and the background cache hit fraction. Wall time on a shared machine is dominated by
// the load. The program then renders 100 panning frames of each system in both modes on the
// same poses and noise seeds and prints the mean absolute difference per pixel [DN], and ends
// with one line
//   summary: zhao_panning_fast_fps=.. zhao_panning_reference_fps=.. oike_panning_fast_fps=..
//            oike_panning_reference_fps=.. mean_abs_diff_dn=..
// (mean_abs_diff_dn: the larger of the two systems'), then zhao_panning_fast_avx2_fps and
// oike_panning_fast_avx2_fps (the panning fast cases on the AVX2 kernels, the baseline of the
// AVX-512 ones) and avx512 (1 where the CPU has AVX-512 and the fast cases use it).
#include <benchmark/benchmark.h>

#include <fmt/format.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <string>

#include "model/cpu_features.hpp"
#include "model/optics/camera_head.hpp"
#include "model/scene/plane_line_integral.hpp"
#include "model/scene/renderer.hpp"
#include "model/scene/sensor.hpp"

namespace {

using namespace saccade::model;

std::shared_ptr<const scene::Scene> zhao_scene() {
  auto s = std::make_shared<scene::Scene>();
  s->background = std::make_shared<scene::Background>(scene::BackgroundSettings{});
  // Zhao et al. IV-A: 5 rev/s at 350 mm depth; 50 mm radius.
  s->targets.push_back({scene::EllipsoidTarget::zhao2011_flower(),
                        std::make_shared<scene::CircleTrajectory>(Eigen::Vector3d(0.0, 0.0, 0.35), 0.05, 5.0)});
  return s;
}

std::shared_ptr<const scene::Scene> oike_scene() {
  auto s = std::make_shared<scene::Scene>();
  scene::BackgroundSettings bg;
  bg.distance = 5.0;
  bg.width = bg.height = 12.0;
  bg.texel = 0.005;
  bg.min_patch = 0.1;
  bg.max_patch = 0.8;
  s->background = std::make_shared<scene::Background>(bg);
  // Oike et al. 6.2: a person walking past at about 1.2 m/s, 2 m from the cameras.
  s->targets.push_back({scene::EllipsoidTarget(Eigen::Vector3d(0.08, 0.11, 0.09), scene::TargetPattern::kHead),
                        std::make_shared<scene::LinearTrajectory>(Eigen::Vector3d(-0.3, -0.1, 2.0),
                                                                  Eigen::Vector3d(1.2, 0.0, 0.0), 0.02, 1.8)});
  return s;
}

std::map<std::string, double>& fps_by_case() {
  static std::map<std::string, double> fps;
  return fps;
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

scene::RenderSettings settings_of(scene::RenderQuality quality) {
  scene::RenderSettings s;
  s.quality = quality;
  return s;
}

// Frame k of a case: the platform pans about the vertical axis at pan_rate, back and forth
// between -0.2 and 0.2 rad (a triangle wave of speed pan_rate), so that every run of the
// benchmark, however many frames it takes, sees the same range of views.
void render_frame(const scene::SceneRenderer& renderer, const scene::CameraOptics& cam, const scene::SensorSettings& sensor,
                  double period, double exposure, double pan_rate, long long k, scene::RenderCache& cache, cv::Mat& image) {
  const double t = 0.1 + static_cast<double>(k) * period;
  constexpr double kAmplitude = 0.2;
  const scene::PoseAtTime pose = [&](double ts) {
    const double quarter = pan_rate > 0.0 ? kAmplitude / pan_rate : 1.0;  // time from 0 to the amplitude
    const double phase = pan_rate > 0.0 ? std::fmod(ts / quarter + 1.0, 4.0) : 1.0;  // 0..4, angle 0 at phase 1
    const double angle = kAmplitude * (phase < 2.0 ? phase - 1.0 : 3.0 - phase);
    return Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
  };
  renderer.render(cam, sensor, pose, t, exposure, static_cast<std::uint64_t>(k) + 1, cache, image);
}

void run(benchmark::State& state, const std::string& name, const std::shared_ptr<const scene::Scene>& sc,
         const scene::CameraOptics& cam, const scene::SensorSettings& sensor, double period, double exposure, double pan_rate,
         scene::RenderQuality quality) {
  const scene::SceneRenderer renderer(sc, settings_of(quality));
  scene::RenderCache cache;
  cv::Mat image;
  render_frame(renderer, cam, sensor, period, exposure, pan_rate, -1, cache, image);  // per-camera set-up
  long long k = 0;
  const double cpu0 = thread_cpu_seconds();
  for (auto _ : state) {
    render_frame(renderer, cam, sensor, period, exposure, pan_rate, k, cache, image);
    benchmark::DoNotOptimize(image.data);
    ++k;
  }
  const double fps = static_cast<double>(k) / (thread_cpu_seconds() - cpu0);
  state.counters["fps"] = fps;
  fps_by_case()[name] = fps;
  const double total = static_cast<double>(cache.background_hits() + cache.background_misses());
  state.counters["cache_hit_fraction"] = total > 0 ? static_cast<double>(cache.background_hits()) / total : 0.0;
}

// Mean |fast - reference| per pixel value [DN] over `frames` frames rendered with the same poses
// and noise seeds.
double mean_abs_diff_dn(const std::shared_ptr<const scene::Scene>& sc, const scene::CameraOptics& cam,
                        const scene::SensorSettings& sensor, double period, double exposure, double pan_rate, int frames) {
  const scene::SceneRenderer reference(sc, settings_of(scene::RenderQuality::kReference));
  const scene::SceneRenderer fast(sc, settings_of(scene::RenderQuality::kFast));
  scene::RenderCache cache_reference, cache_fast;
  cv::Mat a, b, diff;
  double sum = 0.0, count = 0.0;
  for (int k = 0; k < frames; ++k) {
    render_frame(reference, cam, sensor, period, exposure, pan_rate, k, cache_reference, a);
    render_frame(fast, cam, sensor, period, exposure, pan_rate, k, cache_fast, b);
    cv::absdiff(a, b, diff);
    sum += cv::sum(diff)[0] + cv::sum(diff)[1] + cv::sum(diff)[2];
    count += static_cast<double>(diff.total() * static_cast<size_t>(diff.channels()));
  }
  return sum / count;
}

scene::CameraOptics zhao_camera2() {
  const auto head = optics::zhao2011_camera_head();
  return {head.camera(2).intrinsics, head.camera(2).lens, optics::kZhao2011PixelPitch};
}

scene::CameraOptics oike_camera() {
  // A 640 x 480 colour video camera with 7.4 um pixels, zoomed to f = 8 mm, F = 2.8, focused
  // on the walker at 2 m.
  return {optics::CameraIntrinsics::from_lens(0.008, 7.4e-6, 640, 480), optics::ThinLens(0.008, 2.8, 2.0), 7.4e-6};
}

scene::SensorSettings oike_sensor() {
  scene::SensorSettings s;
  s.width = 640;
  s.height = 480;
  s.output = scene::SensorOutput::kBgr;
  s.gamma = 2.2;
  s.reference_exposure = 1.0 / 60.0;
  return s;
}

constexpr auto kReference = scene::RenderQuality::kReference;
constexpr auto kFast = scene::RenderQuality::kFast;
// 2 rad/s pan: 2.4 px of background motion per 2 ms exposure at fx = 600 px.
constexpr double kZhaoPan = 2.0;
constexpr double kOikePan = 0.5;

void BM_ZhaoBayerStill(benchmark::State& state) {
  run(state, "zhao_still_reference", zhao_scene(), zhao_camera2(), scene::SensorSettings{}, 0.002, 0.002, 0.0, kReference);
}
void BM_ZhaoBayerPanning(benchmark::State& state) {
  run(state, "zhao_panning_reference", zhao_scene(), zhao_camera2(), scene::SensorSettings{}, 0.002, 0.002, kZhaoPan,
      kReference);
}
void BM_OikeBgrStill(benchmark::State& state) {
  run(state, "oike_still_reference", oike_scene(), oike_camera(), oike_sensor(), 1.0 / 30.0, 1.0 / 60.0, 0.0, kReference);
}
void BM_OikeBgrPanning(benchmark::State& state) {
  run(state, "oike_panning_reference", oike_scene(), oike_camera(), oike_sensor(), 1.0 / 30.0, 1.0 / 60.0, kOikePan,
      kReference);
}
void BM_ZhaoBayerStillFast(benchmark::State& state) {
  run(state, "zhao_still_fast", zhao_scene(), zhao_camera2(), scene::SensorSettings{}, 0.002, 0.002, 0.0, kFast);
}
void BM_ZhaoBayerPanningFast(benchmark::State& state) {
  run(state, "zhao_panning_fast", zhao_scene(), zhao_camera2(), scene::SensorSettings{}, 0.002, 0.002, kZhaoPan, kFast);
}
void BM_OikeBgrStillFast(benchmark::State& state) {
  run(state, "oike_still_fast", oike_scene(), oike_camera(), oike_sensor(), 1.0 / 30.0, 1.0 / 60.0, 0.0, kFast);
}
void BM_OikeBgrPanningFast(benchmark::State& state) {
  run(state, "oike_panning_fast", oike_scene(), oike_camera(), oike_sensor(), 1.0 / 30.0, 1.0 / 60.0, kOikePan, kFast);
}
// The panning fast cases with the AVX2 kernels where the CPU also has AVX-512 (the same frames
// to float rounding; on a CPU without AVX-512 these equal the cases above).
struct Avx2Only {
  Avx2Only() {
    scene::internal::set_plane_avx512(false);
    scene::internal::set_sensor_avx512(false);
  }
  ~Avx2Only() {
    scene::internal::set_plane_avx512(true);
    scene::internal::set_sensor_avx512(true);
  }
};
void BM_ZhaoBayerPanningFastAvx2(benchmark::State& state) {
  const Avx2Only avx2;
  run(state, "zhao_panning_fast_avx2", zhao_scene(), zhao_camera2(), scene::SensorSettings{}, 0.002, 0.002, kZhaoPan, kFast);
}
void BM_OikeBgrPanningFastAvx2(benchmark::State& state) {
  const Avx2Only avx2;
  run(state, "oike_panning_fast_avx2", oike_scene(), oike_camera(), oike_sensor(), 1.0 / 30.0, 1.0 / 60.0, kOikePan, kFast);
}

BENCHMARK(BM_ZhaoBayerStill)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ZhaoBayerPanning)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OikeBgrStill)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OikeBgrPanning)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ZhaoBayerStillFast)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ZhaoBayerPanningFast)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OikeBgrStillFast)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OikeBgrPanningFast)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ZhaoBayerPanningFastAvx2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OikeBgrPanningFastAvx2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  constexpr int kFidelityFrames = 100;
  const double zhao_diff = mean_abs_diff_dn(zhao_scene(), zhao_camera2(), scene::SensorSettings{}, 0.002, 0.002, kZhaoPan,
                                            kFidelityFrames);
  const double oike_diff =
      mean_abs_diff_dn(oike_scene(), oike_camera(), oike_sensor(), 1.0 / 30.0, 1.0 / 60.0, kOikePan, kFidelityFrames);
  fmt::print("mean |fast - reference| over {} panning frames: Zhao {:.3f} DN, Oike {:.3f} DN\n", kFidelityFrames, zhao_diff,
             oike_diff);
  auto fps = [](const std::string& name) {
    const auto it = fps_by_case().find(name);
    return it == fps_by_case().end() ? 0.0 : it->second;
  };
  fmt::print("summary: zhao_panning_fast_fps={:.1f} zhao_panning_reference_fps={:.1f} oike_panning_fast_fps={:.1f} "
             "oike_panning_reference_fps={:.1f} mean_abs_diff_dn={:.3f} zhao_panning_fast_avx2_fps={:.1f} "
             "oike_panning_fast_avx2_fps={:.1f} avx512={}\n",
             fps("zhao_panning_fast"), fps("zhao_panning_reference"), fps("oike_panning_fast"), fps("oike_panning_reference"),
             std::max(zhao_diff, oike_diff), fps("zhao_panning_fast_avx2"), fps("oike_panning_fast_avx2"),
             saccade::model::cpu_has_avx512() ? 1 : 0);
  return 0;
}
