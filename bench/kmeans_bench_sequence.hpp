// The K-means tracker's bench sequence (bench/kmeans_tracker_bench.cpp), shared with the test
// that holds the tracker to its recorded centres (tests/estimation/kmeans/
// kmeans_recorded_centres_test.cpp): a three-band disc moving over a textured 640 x 480
// background, played forwards then backwards; the tracker's run over it from the bench's
// initial box; and the text fixture of that run's centres (written by
// `kmeans_tracker_bench --write_centres=FILE`, read by the test and by the bench's own check).
// Header-only: test data, not library code.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "estimation/kmeans/kmeans_tracker.hpp"

namespace saccade::bench::kmeans_sequence {

namespace km = saccade::estimation::kmeans;

inline constexpr int kWidth = 640;
inline constexpr int kHeight = 480;
inline constexpr int kFrames = 32;  // distinct frames; the loop plays 0..31..1

struct Sequence {
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> truth;
  int radius = 0;
};

// Textured background: 8 x 8 blocks of random earthy colours over a smooth gradient.
inline cv::Mat make_background() {
  std::mt19937 rng(2007);
  std::uniform_int_distribution<int> jitter(-35, 35);
  cv::Mat bg(kHeight, kWidth, CV_8UC3);
  for (int by = 0; by < kHeight; by += 8) {
    for (int bx = 0; bx < kWidth; bx += 8) {
      const int base = 60 + (bx + by) * 100 / (kWidth + kHeight);
      const cv::Scalar c(std::clamp(base - 10 + jitter(rng), 0, 255),
                         std::clamp(base + 25 + jitter(rng), 0, 255),
                         std::clamp(base + 5 + jitter(rng), 0, 255));
      bg(cv::Rect(bx, by, 8, 8)).setTo(c);
    }
  }
  return bg;
}

/// The 32 frames of the disc of the given radius [px] (built once per radius).
inline const Sequence& sequence(int radius) {
  static std::map<int, Sequence> cache;
  auto it = cache.find(radius);
  if (it != cache.end()) {
    return it->second;
  }
  Sequence s;
  s.radius = radius;
  const cv::Mat bg = make_background();
  const cv::Vec3b red(30, 30, 220), blue(200, 60, 40), yellow(30, 210, 230);
  for (int k = 0; k < kFrames; ++k) {
    // 6 px per frame to the right, a vertical swing of +-40 px.
    const cv::Point2d c(180.0 + 6.0 * k, 240.0 + 40.0 * std::sin(2.0 * std::numbers::pi * k / kFrames));
    cv::Mat f = bg.clone();
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const double dx = x - c.x;
        const double dy = y - c.y;
        if (dx * dx + dy * dy <= radius * radius) {
          f.at<cv::Vec3b>(y, x) = dy < -radius / 3.0 ? red : (dy <= radius / 3.0 ? blue : yellow);
        }
      }
    }
    s.frames.push_back(f);
    s.truth.push_back(c);
  }
  return cache.emplace(radius, std::move(s)).first->second;
}

/// Ping-pong index over the 32 frames: 0, 1, ..., 31, 30, ..., 1, 0, 1, ...
inline int frame_index(long i) {
  const long period = 2 * (kFrames - 1);
  const long p = i % period;
  return static_cast<int>(p < kFrames ? p : period - p);
}

inline cv::Rect initial_box(const Sequence& s) {
  const cv::Point2d c = s.truth[0];
  const int r = s.radius;
  return {static_cast<int>(std::lround(c.x)) - r - 1, static_cast<int>(std::lround(c.y)) - r - 1,
          2 * r + 3, 2 * r + 3};
}

/// Target cluster centres the bench initialises (one per colour band).
inline constexpr int kTargetCentres = 3;

/// The tracker as configs/oike2007/{pendulum,head}.yaml run it: the paper's 16 contour samples
/// plus up to 16 interior non-target centres (interior_sectors = 16).
inline km::KMeansTrackerParams shipped_params() {
  km::KMeansTrackerParams p;
  p.interior_sectors = 16;
  return p;
}
/// The paper's contour-only sampling (KMeansTrackerParams defaults: 16 contour samples).
inline km::KMeansTrackerParams contour_params() { return km::KMeansTrackerParams{}; }

/// One step's outcome as the fixture records it.
struct StepRecord {
  double cx = 0.0, cy = 0.0;  ///< ellipse centre after the step [px]
  double reliability = 0.0;   ///< R, eq. (10)
  int target_pixels = 0;      ///< e
  int ellipse_pixels = 0;     ///< C
};

/// Steps of the recorded run: two ping-pong periods of the sequence.
inline constexpr int kRecordedSteps = 4 * (kFrames - 1);

/// The tracker's run over the sequence of `radius` from the bench's initial box.
inline std::vector<StepRecord> recorded_run(const km::KMeansTrackerParams& params, int radius,
                                            int steps = kRecordedSteps) {
  const Sequence& s = sequence(radius);
  const km::KMeansTracker tracker(params);
  km::KMeansTrackerState state = tracker.initialise_from_box(s.frames[0], initial_box(s), kTargetCentres);
  std::vector<StepRecord> out;
  for (int i = 0; i < steps; ++i) {
    state = tracker.step(s.frames[static_cast<std::size_t>(frame_index(i))], state).state;
    out.push_back({state.ellipse.centre.x(), state.ellipse.centre.y(), state.reliability,
                   state.target_pixels, state.ellipse_pixels});
  }
  return out;
}

/// The four recorded cases: variant name ("shipped", "contour") and radius [px].
struct RecordedCase {
  std::string variant;
  int radius;
};
inline std::vector<RecordedCase> recorded_cases() {
  return {{"shipped", 30}, {"shipped", 60}, {"contour", 30}, {"contour", 60}};
}
inline km::KMeansTrackerParams params_of(const std::string& variant) {
  return variant == "shipped" ? shipped_params() : contour_params();
}

/// Fixture: one line per step, `variant radius step cx cy reliability e C` (%.17g: round-trips).
inline std::string fixture_text() {
  std::string text = "# variant radius step cx_px cy_px reliability target_pixels ellipse_pixels\n";
  char line[256];
  for (const RecordedCase& c : recorded_cases()) {
    const std::vector<StepRecord> run = recorded_run(params_of(c.variant), c.radius);
    for (std::size_t i = 0; i < run.size(); ++i) {
      std::snprintf(line, sizeof(line), "%s %d %zu %.17g %.17g %.17g %d %d\n", c.variant.c_str(), c.radius, i,
                    run[i].cx, run[i].cy, run[i].reliability, run[i].target_pixels, run[i].ellipse_pixels);
      text += line;
    }
  }
  return text;
}

/// Reads a fixture written from fixture_text(): key "variant/radius" -> steps in order.
/// @throws std::runtime_error if the file cannot be read or a line is malformed.
inline std::map<std::string, std::vector<StepRecord>> read_fixture(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": cannot be read");
  }
  std::map<std::string, std::vector<StepRecord>> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream fields(line);
    std::string variant;
    int radius = 0;
    std::size_t step = 0;
    StepRecord r;
    if (!(fields >> variant >> radius >> step >> r.cx >> r.cy >> r.reliability >> r.target_pixels >>
          r.ellipse_pixels)) {
      throw std::runtime_error(path + ": line " + std::to_string(number) + " is malformed");
    }
    std::vector<StepRecord>& run = out[variant + "/" + std::to_string(radius)];
    if (step != run.size()) {
      throw std::runtime_error(path + ": line " + std::to_string(number) + ": steps out of order");
    }
    run.push_back(r);
  }
  return out;
}

/// Largest |centre - recorded centre| [px] over a run (infinity if the lengths differ).
inline double worst_centre_difference(const std::vector<StepRecord>& run,
                                      const std::vector<StepRecord>& recorded) {
  if (run.size() != recorded.size()) {
    return std::numeric_limits<double>::infinity();
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    worst = std::max(worst, std::hypot(run[i].cx - recorded[i].cx, run[i].cy - recorded[i].cy));
  }
  return worst;
}

}  // namespace saccade::bench::kmeans_sequence
