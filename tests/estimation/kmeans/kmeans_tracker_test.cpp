// Tests of the K-means tracker (Oike et al., eq. 1-10) on synthetic frames whose answers are known
// in closed form: pixel counts, centroids and covariances of rectangles, the probability mass of
// Gaussian-distributed target pixels, reliability limits, initialisation geometry and tracking of
// a moving multi-coloured target.
#include "estimation/kmeans/kmeans_tracker.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace saccade::estimation::kmeans {
namespace {

// Colours (B, G, R) and their YUV by the BT.601 / cv::COLOR_BGR2YUV formula, written out here.
struct Bgr {
  int b, g, r;
};
constexpr Bgr kRed{30, 30, 220};
constexpr Bgr kBlue{200, 60, 40};
constexpr Bgr kGreen{40, 160, 40};

Eigen::Vector3d yuv_of(const Bgr& c) {
  const double y = 0.299 * c.r + 0.587 * c.g + 0.114 * c.b;
  return {y, 0.492 * (c.b - y) + 128.0, 0.877 * (c.r - y) + 128.0};
}

cv::Scalar scalar(const Bgr& c) { return cv::Scalar(c.b, c.g, c.r); }

cv::Mat uniform_frame(const Bgr& c) { return cv::Mat(480, 640, CV_8UC3, scalar(c)); }

Feature feature(const Bgr& c, double x, double y) {
  Feature f;
  f << yuv_of(c), x, y;
  return f;
}

KMeansTrackerState circle_state(std::vector<Feature> targets, Eigen::Vector2d centre,
                                double radius, double j) {
  KMeansTrackerState s;
  s.n_target = static_cast<int>(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    s.target[i] = targets[i];
  }
  s.ellipse.centre = centre;
  s.ellipse.covariance = radius * radius / j * Eigen::Matrix2d::Identity();
  return s;
}

double test_j(double percent) {  // chi-square(2) quantile: 1 - exp(-J/2) = P/100
  return -2.0 * std::log(1.0 - percent / 100.0);
}

// A 40 x 30 red rectangle (columns 300..339, rows 220..249) on green, searched by a circle of
// radius 40 about its centre (the corners are 25 px away). All 1200 rectangle pixels are target
// pixels and none else; the centroid is (319.5, 234.5) and the covariance of a w-wide discrete
// uniform is (w^2 - 1) / 12: diag(1599/12, 899/12).
TEST(KMeansTracker, RectangleClassificationAndEllipseUpdate) {
  cv::Mat frame = uniform_frame(kGreen);
  cv::rectangle(frame, cv::Rect(300, 220, 40, 30), scalar(kRed), cv::FILLED);
  const KMeansTracker tracker(KMeansTrackerParams{});
  const Eigen::Vector2d c0(319.5, 234.5);
  const auto in = circle_state({feature(kRed, 319.5, 234.5)}, c0, 40.0, test_j(99.0));
  const KMeansStepResult r = tracker.step(frame, in);
  ASSERT_EQ(r.status, TrackStatus::kOk);
  EXPECT_EQ(r.state.target_pixels, 1200);
  // C: pixels of the image whose centres lie within 40 px of c0, counted here directly.
  int c_count = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      c_count += ((x - c0.x()) * (x - c0.x()) + (y - c0.y()) * (y - c0.y()) <= 1600.0) ? 1 : 0;
    }
  }
  EXPECT_EQ(r.state.ellipse_pixels, c_count);
  EXPECT_NEAR(r.state.ellipse.centre.x(), 319.5, 1e-9);
  EXPECT_NEAR(r.state.ellipse.centre.y(), 234.5, 1e-9);
  EXPECT_NEAR(r.state.ellipse.covariance(0, 0), 1599.0 / 12.0, 1e-6);
  EXPECT_NEAR(r.state.ellipse.covariance(1, 1), 899.0 / 12.0, 1e-6);
  EXPECT_NEAR(r.state.ellipse.covariance(0, 1), 0.0, 1e-6);
  EXPECT_EQ(r.state.m_non_target, 16);
  // Every non-target centre lies on the search circle and carries the background colour.
  for (int j = 0; j < 16; ++j) {
    const Feature& f = r.state.non_target[static_cast<std::size_t>(j)];
    EXPECT_NEAR((f.tail<2>() - c0).norm(), 40.0, 1e-9);
    EXPECT_NEAR((f.head<3>() - yuv_of(kGreen)).norm(), 0.0, 1e-3);
  }
}

// Two-coloured target (left half red, right half blue): the K-means step moves each target
// centre to the mean feature of its own half: colour exact, position the half's centroid.
TEST(KMeansTracker, TargetCentresBecomeClusterMeans) {
  cv::Mat frame = uniform_frame(kGreen);
  cv::rectangle(frame, cv::Rect(300, 220, 20, 30), scalar(kRed), cv::FILLED);
  cv::rectangle(frame, cv::Rect(320, 220, 20, 30), scalar(kBlue), cv::FILLED);
  const KMeansTracker tracker(KMeansTrackerParams{});
  // Initial centres deliberately off: colours right, positions 3 px away.
  const auto in = circle_state({feature(kRed, 306.0, 232.0), feature(kBlue, 333.0, 237.0)},
                               Eigen::Vector2d(319.5, 234.5), 40.0, test_j(99.0));
  const KMeansStepResult r = tracker.step(frame, in);
  ASSERT_EQ(r.status, TrackStatus::kOk);
  EXPECT_EQ(r.state.target_pixels, 1200);
  const Feature& red = r.state.target[0];
  const Feature& blue = r.state.target[1];
  EXPECT_NEAR((red.head<3>() - yuv_of(kRed)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((blue.head<3>() - yuv_of(kBlue)).norm(), 0.0, 1e-3);
  EXPECT_NEAR(red[3], 309.5, 1e-9);
  EXPECT_NEAR(red[4], 234.5, 1e-9);
  EXPECT_NEAR(blue[3], 329.5, 1e-9);
  EXPECT_NEAR(blue[4], 234.5, 1e-9);
}

// Target pixels drawn from a 2-D Gaussian: pixel (x, y) is red with probability
// 0.9 exp(-q/2), q the Mahalanobis distance for Sigma = [1600 600; 600 900] about (320, 240), so
// the set of red pixels is a sample of that Gaussian (N ~ 0.9 * 2 pi sqrt(det Sigma) ~ 5900).
// The ellipse fitted to them must hold P % of them: the count inside is close to binomial, so
// |fraction - P/100| <= 4 sqrt(P (1 - P) / N) (about 1.6 % for P = 90, 0.9 % for P = 99).
TEST(KMeansTracker, EllipseHoldsPPercentOfGaussianTargetPixels) {
  for (double p : {90.0, 99.0}) {
    cv::Mat frame = uniform_frame(kGreen);
    Eigen::Matrix2d sigma;
    sigma << 1600.0, 600.0, 600.0, 900.0;
    const Eigen::Matrix2d inv = sigma.inverse();
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::vector<Eigen::Vector2d> pixels;
    for (int y = 0; y < 480; ++y) {
      for (int x = 0; x < 640; ++x) {
        const Eigen::Vector2d d(x - 320.0, y - 240.0);
        if (uni(rng) < 0.9 * std::exp(-0.5 * d.dot(inv * d))) {
          frame.at<cv::Vec3b>(y, x) = cv::Vec3b(kRed.b, kRed.g, kRed.r);
          pixels.emplace_back(x, y);
        }
      }
    }
    KMeansTrackerParams params;
    params.mass_percent = p;
    const KMeansTracker tracker(params);
    const auto in = circle_state({feature(kRed, 320.0, 240.0)}, Eigen::Vector2d(320.0, 240.0),
                                 235.0, test_j(p));
    const KMeansStepResult r = tracker.step(frame, in);
    ASSERT_EQ(r.status, TrackStatus::kOk);
    const auto n = static_cast<double>(pixels.size());
    EXPECT_NEAR(r.state.target_pixels, n, 3.0);  // at most a few pixels beyond 5 sigma missed
    const Eigen::Matrix2d fit_inv = r.state.ellipse.covariance.inverse();
    const double j = test_j(p);
    int inside = 0;
    for (const auto& px : pixels) {
      const Eigen::Vector2d d = px - r.state.ellipse.centre;
      inside += d.dot(fit_inv * d) <= j ? 1 : 0;
    }
    const double frac = inside / n;
    const double bound = 4.0 * std::sqrt(p / 100.0 * (1.0 - p / 100.0) / n);
    EXPECT_NEAR(frac, p / 100.0, bound) << "P = " << p << ", N = " << n;
    // The fitted Gaussian itself: centre within 4 standard errors (sqrt(1944 / N) ~ 0.6 px).
    EXPECT_NEAR(r.state.ellipse.centre.x(), 320.0, 4.0 * std::sqrt(1600.0 / n));
    EXPECT_NEAR(r.state.ellipse.centre.y(), 240.0, 4.0 * std::sqrt(900.0 / n));
  }
}

// eq. (9)-(10): with no position term and a target whose colour equals its centre's, every target
// pixel has d_T = 0, so r = 1 and R = 1 exactly.
TEST(KMeansTracker, ReliabilityIsOneForPerfectlySeparatedTarget) {
  cv::Mat frame = uniform_frame(kGreen);
  cv::rectangle(frame, cv::Rect(300, 220, 40, 30), scalar(kRed), cv::FILLED);
  KMeansTrackerParams params;
  params.position_scale = 0.0;
  const KMeansTracker tracker(params);
  const auto in = circle_state({feature(kRed, 319.5, 234.5)}, Eigen::Vector2d(319.5, 234.5), 40.0,
                               test_j(99.0));
  const KMeansStepResult r = tracker.step(frame, in);
  ASSERT_EQ(r.status, TrackStatus::kOk);
  EXPECT_DOUBLE_EQ(r.state.reliability, 1.0);
}

// As the background colour moves towards the target's, d_N of every target pixel shrinks while
// d_T stays, so r(u) = d_N / (d_N + d_T) and R fall monotonically (and stay in (0.5, 1]).
TEST(KMeansTracker, ReliabilityFallsAsBackgroundApproachesTargetColour) {
  const KMeansTracker tracker(KMeansTrackerParams{});
  double previous = 2.0;
  for (double t : {1.0, 0.7, 0.5, 0.35, 0.25, 0.15}) {
    const Bgr bg{static_cast<int>(std::lround(kRed.b + t * (kGreen.b - kRed.b))),
                 static_cast<int>(std::lround(kRed.g + t * (kGreen.g - kRed.g))),
                 static_cast<int>(std::lround(kRed.r + t * (kGreen.r - kRed.r)))};
    cv::Mat frame = uniform_frame(bg);
    cv::rectangle(frame, cv::Rect(300, 220, 40, 30), scalar(kRed), cv::FILLED);
    const auto in = circle_state({feature(kRed, 319.5, 234.5)}, Eigen::Vector2d(319.5, 234.5),
                                 40.0, test_j(99.0));
    const KMeansStepResult r = tracker.step(frame, in);
    ASSERT_EQ(r.status, TrackStatus::kOk) << "t = " << t;
    EXPECT_LT(r.state.reliability, previous) << "t = " << t;
    EXPECT_GT(r.state.reliability, 0.5);
    EXPECT_LE(r.state.reliability, 1.0);
    previous = r.state.reliability;
  }
}

TEST(KMeansTracker, LostWhenNoTargetPixels) {
  const cv::Mat frame = uniform_frame(kGreen);
  const KMeansTracker tracker(KMeansTrackerParams{});
  const auto in = circle_state({feature(kRed, 319.5, 234.5)}, Eigen::Vector2d(319.5, 234.5), 40.0,
                               test_j(99.0));
  const KMeansStepResult r = tracker.step(frame, in);
  EXPECT_EQ(r.status, TrackStatus::kLost);
  EXPECT_EQ(r.state.target_pixels, 0);
  EXPECT_EQ(r.state.reliability, 0.0);
  EXPECT_EQ(r.state.ellipse.centre, in.ellipse.centre);
  EXPECT_EQ(r.state.ellipse.covariance, in.ellipse.covariance);
}

TEST(KMeansTracker, BadFrameOrStateReturnsStatus) {
  const KMeansTracker tracker(KMeansTrackerParams{});
  const auto in = circle_state({feature(kRed, 319.5, 234.5)}, Eigen::Vector2d(319.5, 234.5), 40.0,
                               test_j(99.0));
  EXPECT_EQ(tracker.step(cv::Mat(), in).status, TrackStatus::kBadFrame);
  EXPECT_EQ(tracker.step(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), in).status,
            TrackStatus::kBadFrame);
  KMeansTrackerState no_centres = in;
  no_centres.n_target = 0;
  EXPECT_EQ(tracker.step(uniform_frame(kGreen), no_centres).status, TrackStatus::kBadFrame);
}

// Ellipse semi-axes never fall below min_semi_axis_px: a single red pixel gives Sigma = 0, which
// must be raised to (min^2 / J) I.
TEST(KMeansTracker, EllipseSemiAxesHaveLowerBound) {
  cv::Mat frame = uniform_frame(kGreen);
  cv::rectangle(frame, cv::Rect(318, 233, 3, 3), scalar(kRed), cv::FILLED);
  KMeansTrackerParams params;
  params.min_target_pixels = 1;
  params.min_semi_axis_px = 5.0;
  const KMeansTracker tracker(params);
  const auto in = circle_state({feature(kRed, 319.0, 234.0)}, Eigen::Vector2d(319.0, 234.0), 20.0,
                               test_j(99.0));
  const KMeansStepResult r = tracker.step(frame, in);
  ASSERT_EQ(r.status, TrackStatus::kOk);
  EXPECT_EQ(r.state.target_pixels, 9);
  // 3 x 3 block: variance (9 - 1) / 12 = 2/3 per axis, below 25 / J = 2.714: raised.
  EXPECT_NEAR(r.state.ellipse.covariance(0, 0), 25.0 / test_j(99.0), 1e-9);
  EXPECT_NEAR(r.state.ellipse.covariance(1, 1), 25.0 / test_j(99.0), 1e-9);
}

// Paper's initialisation: circle centred on the target centres' centroid through b.
TEST(KMeansTracker, InitialiseFromCentresAndBackgroundPoint) {
  cv::Mat frame = uniform_frame(kGreen);
  cv::rectangle(frame, cv::Rect(300, 220, 20, 30), scalar(kRed), cv::FILLED);
  cv::rectangle(frame, cv::Rect(320, 220, 20, 30), scalar(kBlue), cv::FILLED);
  const KMeansTracker tracker(KMeansTrackerParams{});
  const std::vector<Eigen::Vector2d> pts{{310.0, 230.0}, {330.0, 240.0}};
  const Eigen::Vector2d b(350.0, 275.0);  // centroid (320, 235): radius sqrt(900 + 1600) = 50
  const KMeansTrackerState s = tracker.initialise(frame, pts, b);
  EXPECT_EQ(s.n_target, 2);
  EXPECT_NEAR((s.target[0].head<3>() - yuv_of(kRed)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((s.target[1].head<3>() - yuv_of(kBlue)).norm(), 0.0, 1e-3);
  EXPECT_EQ(s.target[1].tail<2>(), Eigen::Vector2d(330.0, 240.0));
  EXPECT_NEAR(s.ellipse.centre.x(), 320.0, 1e-12);
  EXPECT_NEAR(s.ellipse.centre.y(), 235.0, 1e-12);
  const Eigen::Vector2d d = b - s.ellipse.centre;
  EXPECT_NEAR(d.dot(s.ellipse.covariance.inverse() * d), test_j(99.0), 1e-9);
  EXPECT_NEAR(s.ellipse.covariance(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(s.ellipse.covariance(0, 0), 2500.0 / test_j(99.0), 1e-9);
  // The first step then finds both halves.
  const KMeansStepResult r = tracker.step(frame, s);
  ASSERT_EQ(r.status, TrackStatus::kOk);
  EXPECT_EQ(r.state.target_pixels, 1200);
}

TEST(KMeansTracker, InitialiseRejectsBadInput) {
  const cv::Mat frame = uniform_frame(kGreen);
  const KMeansTracker tracker(KMeansTrackerParams{});
  const std::vector<Eigen::Vector2d> none;
  const std::vector<Eigen::Vector2d> one{{100.0, 100.0}};
  const std::vector<Eigen::Vector2d> outside{{700.0, 100.0}};
  EXPECT_THROW((void)tracker.initialise(frame, none, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW((void)tracker.initialise(frame, outside, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW((void)tracker.initialise(frame, one, {100.0, 100.0}), std::invalid_argument);
  EXPECT_THROW((void)tracker.initialise(cv::Mat(), one, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW((void)tracker.initialise_from_box(frame, cv::Rect(630, 10, 20, 20), 2),
               std::invalid_argument);
  EXPECT_THROW((void)tracker.initialise_from_box(frame, cv::Rect(10, 10, 20, 20), 0),
               std::invalid_argument);
  EXPECT_THROW((void)tracker.initialise_from_box(frame, cv::Rect(10, 10, 20, 20),
                                                 kMaxTargetCentres + 1),
               std::invalid_argument);
}

// Bounding-box initialisation: K-means with n = 2 on a red/blue box finds the two colours, and
// the search ellipse passes through the box corners (299.5, 219.5) etc.
TEST(KMeansTracker, InitialiseFromBox) {
  cv::Mat frame = uniform_frame(kGreen);
  cv::rectangle(frame, cv::Rect(300, 220, 20, 30), scalar(kRed), cv::FILLED);
  cv::rectangle(frame, cv::Rect(320, 220, 20, 30), scalar(kBlue), cv::FILLED);
  const KMeansTracker tracker(KMeansTrackerParams{});
  const KMeansTrackerState s = tracker.initialise_from_box(frame, cv::Rect(300, 220, 40, 30), 2);
  ASSERT_EQ(s.n_target, 2);
  const bool first_blue = (s.target[0].head<3>() - yuv_of(kBlue)).norm() < 1e-3;
  const Feature& blue = first_blue ? s.target[0] : s.target[1];
  const Feature& red = first_blue ? s.target[1] : s.target[0];
  EXPECT_NEAR((blue.head<3>() - yuv_of(kBlue)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((red.head<3>() - yuv_of(kRed)).norm(), 0.0, 1e-3);
  EXPECT_LT(red[3], 320.0);
  EXPECT_GT(blue[3], 319.0);
  EXPECT_NEAR(s.ellipse.centre.x(), 319.5, 1e-12);
  EXPECT_NEAR(s.ellipse.centre.y(), 234.5, 1e-12);
  const Eigen::Matrix2d inv = s.ellipse.covariance.inverse();
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(299.5, 219.5), Eigen::Vector2d(339.5, 249.5),
                                       Eigen::Vector2d(299.5, 249.5)}) {
    const Eigen::Vector2d d = corner - s.ellipse.centre;
    EXPECT_NEAR(d.dot(inv * d), test_j(99.0), 1e-9);
  }
}

TEST(KMeansTracker, RejectsBadParametersNamingTheField) {
  const auto expect_field = [](KMeansTrackerParams p, const std::string& field) {
    try {
      const KMeansTracker t(p);
      FAIL() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  KMeansTrackerParams p;
  p.non_target_centres = 0;
  expect_field(p, "non_target_centres");
  p = {};
  p.non_target_centres = kMaxNonTargetCentres + 1;
  expect_field(p, "non_target_centres");
  p = {};
  p.mass_percent = 100.0;
  expect_field(p, "mass_percent");
  p = {};
  p.colour_weights = Eigen::Vector3d(1.0, -1.0, 1.0);
  expect_field(p, "colour_weights");
  p = {};
  p.position_scale = -1.0;
  expect_field(p, "position_scale");
  p = {};
  p.min_target_pixels = 0;
  expect_field(p, "min_target_pixels");
  p = {};
  p.min_semi_axis_px = 0.0;
  expect_field(p, "min_semi_axis_px");
  p = {};
  p.box_kmeans_iterations = 0;
  expect_field(p, "box_kmeans_iterations");
  p = {};
  p.contour_sample_spacing_px = -1.0;
  expect_field(p, "contour_sample_spacing_px");
  p = {};
  p.max_non_target_centres = p.non_target_centres - 1;
  expect_field(p, "max_non_target_centres");
  p = {};
  p.max_non_target_centres = kMaxNonTargetCentres + 1;
  expect_field(p, "max_non_target_centres");
  p = {};
  p.interior_sectors = kMaxInteriorCentres + 1;
  expect_field(p, "interior_sectors");
  p = {};
  p.interior_sectors = -1;
  expect_field(p, "interior_sectors");
  p = {};
  p.interior_min_pixels = 0;
  expect_field(p, "interior_min_pixels");
  for (const double c : {0.49, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    p = {};
    p.interior_min_reliability = c;
    expect_field(p, "interior_min_reliability");
  }
}

// Contour length and the number of contour samples. A circle of radius r has perimeter 2 pi r
// (Ramanujan's formula is exact for it); the ellipse with semi-axes 2 and 1 has perimeter
// 8 E(sqrt(3)/2) = 9.688448220547675 (complete elliptic integral, tabulated), which Ramanujan's
// approximation matches to about 1e-4 relative.
TEST(KMeansTracker, ContourSampleCountFollowsContourLength) {
  const double j = test_j(99.0);
  SearchEllipse circle;
  circle.covariance = 40.0 * 40.0 / j * Eigen::Matrix2d::Identity();
  SearchEllipse ellipse;
  ellipse.covariance << 4.0 / j, 0.0, 0.0, 1.0 / j;
  KMeansTrackerParams p;
  EXPECT_EQ(KMeansTracker(p).contour_samples(circle), 16);  // spacing 0: the fixed m
  EXPECT_NEAR(KMeansTracker(p).contour_length(circle), 2.0 * std::numbers::pi * 40.0, 1e-9);
  EXPECT_NEAR(KMeansTracker(p).contour_length(ellipse), 9.688448220547675, 1e-3);
  p.contour_sample_spacing_px = 4.0;
  EXPECT_EQ(KMeansTracker(p).contour_samples(circle), 63);  // ceil(251.33 / 4)
  p.contour_sample_spacing_px = 1.0;
  EXPECT_EQ(KMeansTracker(p).contour_samples(circle), kMaxNonTargetCentres);  // capped
  p.max_non_target_centres = 40;
  EXPECT_EQ(KMeansTracker(p).contour_samples(circle), 40);
  p.contour_sample_spacing_px = 100.0;
  EXPECT_EQ(KMeansTracker(p).contour_samples(circle), 16);  // ceil(2.5) = 3, raised to m
}

// A 10 x 10 background patch whose colour is near the target's straddles the search circle
// (radius 40) between two of the 16 contour samples (at 0 and 22.5 degrees; the patch is
// centred at 11.25 degrees and misses both samples' pixels). The plain step has no non-target
// centre of that colour, so the patch's pixels inside the circle become target pixels. With one
// sample per 4 px of contour (63 samples, 4 px apart along the arc) a sample lands on the patch
// and the step finds exactly the 1200 rectangle pixels again.
TEST(KMeansTracker, DenseContourSamplingRejectsPatchBetweenSamples) {
  constexpr Bgr kOrange{40, 40, 190};  // 25 levels from kRed in YUV, > 150 from kGreen
  cv::Mat frame = uniform_frame(kGreen);
  cv::rectangle(frame, cv::Rect(300, 220, 40, 30), scalar(kRed), cv::FILLED);
  const cv::Rect patch(354, 238, 10, 10);  // around the contour point at 11.25 deg: (358.7, 242.3)
  cv::rectangle(frame, patch, scalar(kOrange), cv::FILLED);
  const Eigen::Vector2d c0(319.5, 234.5);
  int patch_inside = 0;
  for (int y = patch.y; y < patch.y + patch.height; ++y) {
    for (int x = patch.x; x < patch.x + patch.width; ++x) {
      patch_inside += ((x - c0.x()) * (x - c0.x()) + (y - c0.y()) * (y - c0.y()) <= 1600.0) ? 1 : 0;
    }
  }
  ASSERT_GT(patch_inside, 20);
  ASSERT_LT(patch_inside, 100);  // the patch crosses the contour
  const auto in = circle_state({feature(kRed, 319.5, 234.5)}, c0, 40.0, test_j(99.0));

  const KMeansStepResult plain = KMeansTracker(KMeansTrackerParams{}).step(frame, in);
  ASSERT_EQ(plain.status, TrackStatus::kOk);
  EXPECT_EQ(plain.state.target_pixels, 1200 + patch_inside);

  KMeansTrackerParams dense;
  dense.contour_sample_spacing_px = 4.0;
  const KMeansStepResult fixed = KMeansTracker(dense).step(frame, in);
  ASSERT_EQ(fixed.status, TrackStatus::kOk);
  EXPECT_EQ(fixed.state.m_non_target, 63);
  EXPECT_EQ(fixed.state.target_pixels, 1200);
  EXPECT_NEAR(fixed.state.ellipse.centre.x(), 319.5, 1e-9);
  EXPECT_NEAR(fixed.state.ellipse.centre.y(), 234.5, 1e-9);
}

// Interior non-target centres (the extension beyond the paper). Frame A: the red rectangle on a
// background of the near-target colour kOrange; with 4 sectors (the diamond-angle quarters are
// the image quadrants about c) each sector's centre is the mean feature of its non-target pixels:
// colour exactly kOrange, position the centroid of the quadrant's circle pixels outside the
// rectangle (counted here pixel by pixel). Frame B: green background and a 6 x 6 kOrange blob in
// the ring between the rectangle and the contour, off the contour, so no contour sample of any
// density sees it: the plain step counts it as target, the step given frame A's interior
// centres rejects it.
TEST(KMeansTracker, InteriorCentresRejectPatchInsideTheRing) {
  constexpr Bgr kOrange{40, 40, 190};
  const Eigen::Vector2d c0(319.5, 234.5);
  const cv::Rect rect(300, 220, 40, 30);
  const double j = test_j(99.0);
  KMeansTrackerParams interior;
  interior.interior_sectors = 4;
  interior.interior_min_reliability = 0.6;  // the head configs' clear-pixel rule (0.5 passes as well)
  const KMeansTracker tracker(interior);

  cv::Mat frame_a = uniform_frame(kOrange);
  cv::rectangle(frame_a, rect, scalar(kRed), cv::FILLED);
  const auto in_a = circle_state({feature(kRed, 319.5, 234.5)}, c0, 40.0, j);
  const KMeansStepResult a = tracker.step(frame_a, in_a);
  ASSERT_EQ(a.status, TrackStatus::kOk);
  EXPECT_EQ(a.state.target_pixels, 1200);
  ASSERT_EQ(a.state.m_interior, 4);
  // Quadrant q of (dx, dy) = pixel - c0: 0 (dx >= 0, dy >= 0), 1 (dx < 0, dy >= 0),
  // 2 (dx < 0, dy < 0), 3 (dx >= 0, dy < 0); c0 has half-integer coordinates, so no pixel is on an
  // axis.
  // Eigen vectors are not zeroed by value-initialisation of the array: fill explicitly.
  std::array<Eigen::Vector2d, 4> sum;
  sum.fill(Eigen::Vector2d::Zero());
  std::array<int, 4> count{};
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const double dx = x - c0.x();
      const double dy = y - c0.y();
      if (dx * dx + dy * dy > 1600.0 || rect.contains(cv::Point(x, y))) {
        continue;
      }
      const int q = dy > 0 ? (dx > 0 ? 0 : 1) : (dx < 0 ? 2 : 3);
      sum[static_cast<std::size_t>(q)] += Eigen::Vector2d(x, y);
      ++count[static_cast<std::size_t>(q)];
    }
  }
  for (std::size_t q = 0; q < 4; ++q) {
    const Feature& f = a.state.interior[q];
    EXPECT_NEAR((f.head<3>() - yuv_of(kOrange)).norm(), 0.0, 1e-3) << "sector " << q;
    EXPECT_NEAR(f[3], sum[q].x() / count[q], 1e-9) << "sector " << q;
    EXPECT_NEAR(f[4], sum[q].y() / count[q], 1e-9) << "sector " << q;
  }

  cv::Mat frame_b = uniform_frame(kGreen);
  cv::rectangle(frame_b, rect, scalar(kRed), cv::FILLED);
  // Blob pixels (342..347, 250..255): 22.5..27.5 px right of and 15.5..20.5 px below c0, at most
  // 34.3 px from it: outside the rectangle, inside the circle, > 5 px from the contour.
  cv::rectangle(frame_b, cv::Rect(342, 250, 6, 6), scalar(kOrange), cv::FILLED);
  auto in_b = circle_state({feature(kRed, 319.5, 234.5)}, c0, 40.0, j);
  KMeansTrackerParams dense;
  dense.contour_sample_spacing_px = 1.0;  // every contour pixel (up to the capacity)
  const KMeansStepResult plain = KMeansTracker(dense).step(frame_b, in_b);
  ASSERT_EQ(plain.status, TrackStatus::kOk);
  EXPECT_EQ(plain.state.target_pixels, 1200 + 36);

  in_b.m_interior = a.state.m_interior;
  in_b.interior = a.state.interior;
  const KMeansStepResult fixed = tracker.step(frame_b, in_b);
  ASSERT_EQ(fixed.status, TrackStatus::kOk);
  EXPECT_EQ(fixed.state.target_pixels, 1200);
  // The paper's contour-only step ignores interior centres in the state.
  const KMeansStepResult paper = KMeansTracker(KMeansTrackerParams{}).step(frame_b, in_b);
  EXPECT_EQ(paper.state.target_pixels, 1200 + 36);
}

// A three-band disc (red / blue / yellow, radius 24 px) moving 5 px per frame to the right and
// 3 px per frame down over a textured background of random green-grey 16 x 16 blocks. The disc is
// symmetric about its centre, so the target centroid c (eq. 8) must equal the true centre.
TEST(KMeansTracker, TracksMovingMultiColouredTarget) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> shade(40, 140);
  cv::Mat background(480, 640, CV_8UC3);
  for (int by = 0; by < 480; by += 16) {
    for (int bx = 0; bx < 640; bx += 16) {
      const int g = shade(rng);
      background(cv::Rect(bx, by, 16, 16)).setTo(cv::Scalar(g - 20, g + 30, g - 20));
    }
  }
  const Bgr yellow{30, 210, 230};
  const auto render = [&](double cx, double cy) {
    cv::Mat f = background.clone();
    for (int y = 0; y < 480; ++y) {
      for (int x = 0; x < 640; ++x) {
        const double dx = x - cx;
        const double dy = y - cy;
        if (dx * dx + dy * dy <= 24.0 * 24.0) {
          const Bgr& c = dy < -8.0 ? kRed : (dy <= 8.0 ? kBlue : yellow);
          f.at<cv::Vec3b>(y, x) = cv::Vec3b(c.b, c.g, c.r);
        }
      }
    }
    return f;
  };
  // Centre at integer coordinates so the pixel set is symmetric (its centroid is the centre).
  const KMeansTracker tracker(KMeansTrackerParams{});
  const cv::Mat first = render(200.0, 150.0);
  KMeansTrackerState s = tracker.initialise_from_box(first, cv::Rect(176, 126, 49, 49), 3);
  for (int k = 0; k < 40; ++k) {
    const double cx = 200.0 + 5.0 * k;
    const double cy = 150.0 + 3.0 * k;
    const KMeansStepResult r = tracker.step(render(cx, cy), s);
    ASSERT_EQ(r.status, TrackStatus::kOk) << "frame " << k;
    s = r.state;
    EXPECT_NEAR(s.ellipse.centre.x(), cx, 0.5) << "frame " << k;
    EXPECT_NEAR(s.ellipse.centre.y(), cy, 0.5) << "frame " << k;
  }
  EXPECT_GT(s.reliability, 0.9);
}

}  // namespace
}  // namespace saccade::estimation::kmeans
