// The interior non-target centres (an extension beyond Oike et al. 2007, KMeansTrackerParams::
// interior_sectors) under a fast global gain change, against the rendered truth. A shaded head
// (a face whose limb darkens towards the background's colour, dark hair on top) sits still on a
// dark background while every pixel's value falls by 3 % a frame (a camera's auto exposure
// turning down, docs/oike2007.md "Illumination"). With every non-target pixel feeding the
// interior centres (interior_min_reliability 0.5, the rule before 2026-12-21) the rejected limb
// pixels become centres of the face's own shade and the face is lost; with the clear-pixel rule
// (0.6, the head configs') the tracker keeps the head in every frame, as the paper's contour-only
// sampling does. (That the interior centres still reject background inside the search ring, what
// they were added for, is KMeansTracker.InteriorCentresRejectPatchInsideTheRing, run with the
// head configs' rule.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "estimation/kmeans/kmeans_tracker.hpp"

namespace saccade::estimation::kmeans {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr double kRadius = 40.0;
const cv::Point2d kCentre(160.0, 120.0);

// The gain of frame t: 1 for 10 frames, then 6 % less a frame down to 0.3 (in 20 frames, 0.67 s
// at 30 Hz: the head_illumination walk's gain fell from 1.13 to 0.62 in 22 frames).
double gain(int t) { return std::max(0.3, std::pow(0.94, std::max(0, t - 10))); }

struct Scene {
  cv::Vec3d face{140.0, 160.0, 205.0};        // BGR at full light
  cv::Vec3d hair{40.0, 45.0, 60.0};
  cv::Vec3d background{75.0, 82.0, 100.0};
  double limb_darkening = 0.3;                // the face at the disc's edge: 1 - 0.3 of its centre
};

// Frame t: the head (a disc of kRadius, hair above 0.45 R up), sensor noise of 2 DN, all scaled
// by gain(t).
cv::Mat render(const Scene& s, int t, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 2.0);
  cv::Mat f(kHeight, kWidth, CV_8UC3);
  const double g = gain(t);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double dx = x - kCentre.x;
      const double dy = y - kCentre.y;
      const double r2 = (dx * dx + dy * dy) / (kRadius * kRadius);
      cv::Vec3d c = s.background;
      if (r2 <= 1.0) {
        c = dy < -0.45 * kRadius ? s.hair : s.face * (1.0 - s.limb_darkening * r2);
      }
      cv::Vec3b& p = f.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) {
        p[k] = cv::saturate_cast<std::uint8_t>(g * c[k] + noise(rng));
      }
    }
  }
  return f;
}

struct TrackRecord {
  int frames_on_target = 0;
  int min_target_pixels = 1 << 30;
  double worst_error_px = 0.0;
};

// Tracks `frames` frames from the head's bounding box; on target: the centre within R / 4 of the
// truth and at least half the head's pixels target pixels.
TrackRecord track(const Scene& s, const KMeansTrackerParams& p, int frames) {
  std::mt19937 rng(2026);
  const KMeansTracker tracker(p);
  const cv::Rect box(static_cast<int>(kCentre.x - kRadius), static_cast<int>(kCentre.y - kRadius),
                     static_cast<int>(2 * kRadius), static_cast<int>(2 * kRadius));
  KMeansTrackerState state = tracker.initialise_from_box(render(s, 0, rng), box, 3);
  const double area = 3.14159265358979 * kRadius * kRadius;
  TrackRecord run;
  for (int t = 0; t < frames; ++t) {
    const KMeansStepResult r = tracker.step(render(s, t, rng), state);
    state = r.state;
    const double err = std::hypot(state.ellipse.centre.x() - kCentre.x, state.ellipse.centre.y() - kCentre.y);
    run.worst_error_px = std::max(run.worst_error_px, err);
    run.min_target_pixels = std::min(run.min_target_pixels, state.target_pixels);
    const bool on = r.status == TrackStatus::kOk && err < kRadius / 4 && state.target_pixels >= area / 2;
    run.frames_on_target += on ? 1 : 0;

  }
  return run;
}

KMeansTrackerParams interior_params(double min_reliability) {
  KMeansTrackerParams p;
  p.interior_sectors = 16;
  p.interior_min_reliability = min_reliability;
  return p;
}

constexpr int kFrames = 50;

TEST(KMeansInteriorGain, EveryNonTargetPixelFeedingTheInteriorCentresLosesTheFaceUnderAGainDrop) {
  const TrackRecord run = track(Scene{}, interior_params(0.5), kFrames);
  EXPECT_LT(run.frames_on_target, kFrames - 10);
  EXPECT_LT(run.min_target_pixels, 1000);  // of a head of 5027 pixels
}

TEST(KMeansInteriorGain, ClearNonTargetPixelsOnlyKeepTheHeadUnderAGainDrop) {
  const TrackRecord run = track(Scene{}, interior_params(0.6), kFrames);
  EXPECT_EQ(run.frames_on_target, kFrames);
  EXPECT_LT(run.worst_error_px, kRadius / 4);
  // The paper's contour-only sampling holds it too.
  EXPECT_EQ(track(Scene{}, KMeansTrackerParams{}, kFrames).frames_on_target, kFrames);
}

}  // namespace
}  // namespace saccade::estimation::kmeans
