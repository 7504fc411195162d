// Speed of the K-means tracker (Oike et al., Sec. 3.1 and eq. 9-10, with reliability) against
// OpenCV's CamShift (whole-frame cv::cvtColor to HSV, cv::calcBackProject of a hue histogram,
// cv::CamShift) on the same deterministic synthetic 640 x 480 sequence, in one run. The sequence is
// a three-band disc moving over a textured background, played forwards then backwards so the
// motion is continuous when it loops. Both trackers report frames/s and their mean centre error
// against the rendered truth; the program ends by printing the rate ratio per target size and the
// line `summary: shipped_ratio_30=.. shipped_ratio_60=.. contour_ratio_30=.. contour_ratio_60=..`.
// OpenCV runs single-threaded (cv::setNumThreads(1)) so both use one core. The K-means tracker
// runs twice: with the paper's contour-only sampling and with the interior non-target centres the
// Oike configs use (KMeansTrackerParams::interior_sectors = 16). Before timing, the tracker's
// centres over the sequence are checked against the fixture recorded from the code before the
// issue 12 speed-up (tests/estimation/kmeans/data/kmeans_bench_centres.txt, within 1e-6 px); the
// program exits 2 if they differ. The sequence itself lives in bench/kmeans_bench_sequence.hpp.
//
//   ./build/bench/kmeans_tracker_bench
//   ./build/bench/kmeans_tracker_bench --write_centres=FILE   (re-record the fixture, then exit)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <new>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "bench/kmeans_bench_sequence.hpp"
#include "estimation/kmeans/kmeans_tracker.hpp"

// Heap allocations, counted so the benchmark can report that the tracker's per-frame step makes
// none (the program's own global operator new; nothing else in the project sees it).
std::atomic<long> g_allocations{0};

namespace {

namespace km = saccade::estimation::kmeans;

using saccade::bench::kmeans_sequence::frame_index;
using saccade::bench::kmeans_sequence::initial_box;
using saccade::bench::kmeans_sequence::Sequence;
using saccade::bench::kmeans_sequence::sequence;
namespace seq = saccade::bench::kmeans_sequence;

void run_tracker(benchmark::State& state, const km::KMeansTrackerParams& params) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)));
  const km::KMeansTracker tracker(params);
  km::KMeansTrackerState ts = tracker.initialise_from_box(s.frames[0], initial_box(s), seq::kTargetCentres);
  long i = 0;
  double err_sum = 0.0;
  long lost = 0;
  double r_sum = 0.0;
  long allocations = 0;
  for (auto _ : state) {
    const int k = frame_index(i++);
    const long before = g_allocations.load(std::memory_order_relaxed);
    const km::KMeansStepResult r = tracker.step(s.frames[static_cast<std::size_t>(k)], ts);
    allocations += g_allocations.load(std::memory_order_relaxed) - before;
    ts = r.state;
    benchmark::DoNotOptimize(ts);
    lost += r.status == km::TrackStatus::kOk ? 0 : 1;
    err_sum += std::hypot(ts.ellipse.centre.x() - s.truth[static_cast<std::size_t>(k)].x,
                          ts.ellipse.centre.y() - s.truth[static_cast<std::size_t>(k)].y);
    r_sum += ts.reliability;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["mean_err_px"] = err_sum / static_cast<double>(i);
  state.counters["lost_frames"] = static_cast<double>(lost);
  state.counters["mean_R"] = r_sum / static_cast<double>(i);
  state.counters["ellipse_px"] = ts.ellipse_pixels;
  state.counters["allocs_per_frame"] = static_cast<double>(allocations) / static_cast<double>(i);
  state.counters["non_target_centres"] = ts.m_non_target + ts.m_interior;
}

// The paper's contour-only sampling (KMeansTrackerParams defaults: 16 contour samples).
void BM_KMeansTracker(benchmark::State& state) { run_tracker(state, seq::contour_params()); }
// With the interior non-target centres of the Oike configs.
void BM_KMeansTrackerInterior(benchmark::State& state) { run_tracker(state, seq::shipped_params()); }

void BM_CamShift(benchmark::State& state) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)));
  // Hue histogram of the target region of frame 0, masked to saturated, not-dark pixels (as in
  // OpenCV's camshift sample).
  const cv::Rect box = initial_box(s);
  cv::Mat hsv, mask, hist, backproj;
  cv::cvtColor(s.frames[0], hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(0, 60, 32), cv::Scalar(180, 255, 255), mask);
  const int channels[] = {0};
  const int hist_size[] = {30};
  const float hue_range[] = {0.0f, 180.0f};
  const float* ranges[] = {hue_range};
  cv::Mat roi = hsv(box);
  cv::Mat roi_mask = mask(box);
  cv::calcHist(&roi, 1, channels, roi_mask, hist, 1, hist_size, ranges);
  cv::normalize(hist, hist, 0, 255, cv::NORM_MINMAX);
  cv::Rect window = box;
  const cv::TermCriteria term(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 1.0);
  long i = 0;
  double err_sum = 0.0;
  for (auto _ : state) {
    const int k = frame_index(i++);
    cv::cvtColor(s.frames[static_cast<std::size_t>(k)], hsv, cv::COLOR_BGR2HSV);
    cv::calcBackProject(&hsv, 1, channels, hist, backproj, ranges);
    const cv::RotatedRect rr = cv::CamShift(backproj, window, term);
    benchmark::DoNotOptimize(rr);
    if (window.area() <= 1) {
      window = box;  // CamShift collapsed: restart from the initial box
    }
    err_sum += std::hypot(rr.center.x - s.truth[static_cast<std::size_t>(k)].x,
                          rr.center.y - s.truth[static_cast<std::size_t>(k)].y);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["mean_err_px"] = err_sum / static_cast<double>(i);
}

BENCHMARK(BM_KMeansTracker)->Arg(30)->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KMeansTrackerInterior)->Arg(30)->Arg(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CamShift)->Arg(30)->Arg(60)->Unit(benchmark::kMicrosecond);

// Console output plus a record of each run's frames/s, for the closing ratio.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const auto it = run.counters.find("items_per_second");
      if (it != run.counters.end() && run.run_type == Run::RT_Iteration) {
        rates_[run.benchmark_name()] = it->second.value;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    for (const char* variant : {"BM_KMeansTracker/", "BM_KMeansTrackerInterior/"}) {
      for (const char* arg : {"30", "60"}) {
        const auto k = rates_.find(std::string(variant) + arg);
        const auto c = rates_.find(std::string("BM_CamShift/") + arg);
        if (k == rates_.end() || c == rates_.end()) {
          continue;
        }
        std::printf(
            "target radius %s px: K-means tracker%s %.0f frames/s, CamShift %.0f frames/s, "
            "ratio %.2f\n",
            arg, std::string(variant).find("Interior") != std::string::npos ? " (interior centres)" : "",
            k->second, c->second, k->second / c->second);
      }
    }
  }
  // The rate ratio of `variant` at radius `arg` to CamShift's (0 if either did not run).
  [[nodiscard]] double ratio(const std::string& variant, const std::string& arg) const {
    const auto k = rates_.find(variant + arg);
    const auto c = rates_.find("BM_CamShift/" + arg);
    return k == rates_.end() || c == rates_.end() ? 0.0 : k->second / c->second;
  }
  /// The line a script reads: the shipped variant (interior centres) and the paper's contour-only
  /// sampling against CamShift, per target radius.
  void print_summary() const {
    std::printf("summary: shipped_ratio_30=%.2f shipped_ratio_60=%.2f contour_ratio_30=%.2f contour_ratio_60=%.2f\n",
                ratio("BM_KMeansTrackerInterior/", "30"), ratio("BM_KMeansTrackerInterior/", "60"),
                ratio("BM_KMeansTracker/", "30"), ratio("BM_KMeansTracker/", "60"));
  }

 private:
  std::map<std::string, double> rates_;
};

}  // namespace

// A replacement operator new/delete pair built on malloc/free; GCC's mismatched-new-delete check
// cannot see that the pair replaces the global one.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

// The centres of the tracker's run over the bench sequence against the recorded fixture (the
// centres of the code before the issue 12 speed-up): 1 if every case stays within 1e-6 px.
int check_centres(const std::string& path) {
  std::map<std::string, std::vector<seq::StepRecord>> recorded;
  try {
    recorded = seq::read_fixture(path);
  } catch (const std::exception& e) {
    std::printf("%s\n", e.what());
    return 0;
  }
  bool same = true;
  for (const seq::RecordedCase& c : seq::recorded_cases()) {
    const std::string key = c.variant + "/" + std::to_string(c.radius);
    const auto it = recorded.find(key);
    const double worst = it == recorded.end()
                             ? std::numeric_limits<double>::infinity()
                             : seq::worst_centre_difference(seq::recorded_run(seq::params_of(c.variant), c.radius),
                                                            it->second);
    std::printf("centres %s px against %s: largest difference %.3g px\n", key.c_str(), path.c_str(), worst);
    same = same && worst <= 1e-6;
  }
  return same ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Own flags, taken off argv before Google Benchmark parses it:
  //   --write_centres=FILE  write the recorded-centres fixture from this build and exit;
  //   --centres=FILE        the fixture to check against (default: the repository's).
  std::string centres_path = std::string(SACCADE_SOURCE_DIR) + "/tests/estimation/kmeans/data/kmeans_bench_centres.txt";
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--write_centres=", 0) == 0) {
      const std::string path = arg.substr(16);
      std::ofstream out(path);
      out << seq::fixture_text();
      if (!out.flush()) {
        std::printf("%s: cannot be written\n", path.c_str());
        return 2;
      }
      std::printf("wrote %s\n", path.c_str());
      return 0;
    }
    if (arg.rfind("--centres=", 0) == 0) {
      centres_path = arg.substr(10);
      continue;
    }
    argv[kept++] = argv[i];
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  // One core for both: OpenCV would otherwise spread cvtColor / calcBackProject over threads.
  cv::setNumThreads(1);
  const int same_centres = check_centres(centres_path);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  reporter.print_summary();
  benchmark::Shutdown();
  if (same_centres == 0) {
    std::printf("the tracker's centres DIFFER from the recorded ones\n");
    return 2;
  }
  return 0;
}
