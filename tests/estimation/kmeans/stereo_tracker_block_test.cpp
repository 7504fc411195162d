// Stereo tracker block: visual-line triangulation against a known point, ports, one frame on a
// synthetic pair in which the constrained camera's centre is moved onto the epipolar line, the
// frame step computed once for output and update, and a first frame that neither allocates nor
// throws.
#include "estimation/kmeans/stereo_tracker_block.hpp"

#include "estimation/triangulation.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "model/diagram_builder.hpp"
#include "model/discrete_stepper.hpp"
#include "tests/hw/allocation_counter.hpp"

namespace saccade::estimation::kmeans {
namespace {

TEST(TriangulateMidpoint, RecoversAPointAndRejectsParallelLines) {
  const Eigen::Vector3d p(0.3, -0.2, 4.0), ol(-0.15, 0, 0), orr(0.15, 0, 0);
  const auto x = triangulate_midpoint(ol, (p - ol).normalized(), orr, (p - orr).normalized());
  ASSERT_TRUE(x.has_value());
  EXPECT_LT((*x - p).norm(), 1e-12);
  EXPECT_FALSE(triangulate_midpoint(ol, Eigen::Vector3d(0, 0, 1), orr, Eigen::Vector3d(0, 0, 1)).has_value());
  // Skew lines 0.02 m apart along y: the midpoint lies halfway.
  const auto m = triangulate_midpoint(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 1).normalized(),
                                          Eigen::Vector3d(2, 0.02, 0), Eigen::Vector3d(-1, 0, 1).normalized());
  ASSERT_TRUE(m.has_value());
  EXPECT_LT((*m - Eigen::Vector3d(1, 0.01, 1)).norm(), 1e-12);
}

// A uniform disc of radius r has Sigma = r^2/4 I: size 4 (r^4/16)^(1/4) = 2 r.
TEST(TargetImageSize, DiscDiameter) {
  KMeansTrackerState s;
  s.ellipse.covariance = Eigen::Matrix2d::Identity() * (10.0 * 10.0 / 4.0);
  EXPECT_NEAR(target_image_size(s), 20.0, 1e-12);
}

// The tracker keys of the Oike configs, including the non-target sampling options; omitted keys
// keep KMeansTrackerParams' defaults (the paper's contour-only sampling), bad values name the key.
TEST(KMeansTrackerParamsFromYaml, ReadsSamplingOptionsAndNamesBadValues) {
  const auto doc = model::config::ConfigDocument::load_string(
      "tracker:\n  non_target_centres: 12\n  contour_sample_spacing_px: 3.5\n  max_non_target_centres: 48\n"
      "  interior_sectors: 8\n  interior_min_pixels: 5\n  interior_min_reliability: 0.75\n",
      "t.yaml");
  const KMeansTrackerParams p = kmeans_tracker_params_from_yaml(doc.root().child("tracker"));
  EXPECT_EQ(p.non_target_centres, 12);
  EXPECT_EQ(p.contour_sample_spacing_px, 3.5);
  EXPECT_EQ(p.max_non_target_centres, 48);
  EXPECT_EQ(p.interior_sectors, 8);
  EXPECT_EQ(p.interior_min_pixels, 5);
  EXPECT_EQ(p.interior_min_reliability, 0.75);
  const auto empty = model::config::ConfigDocument::load_string("tracker:\n  mass_percent: 99.0\n", "e.yaml");
  const KMeansTrackerParams d = kmeans_tracker_params_from_yaml(empty.root().child("tracker"));
  EXPECT_EQ(d.contour_sample_spacing_px, 0.0);
  EXPECT_EQ(d.interior_sectors, 0);
  EXPECT_EQ(d.interior_min_reliability, 0.5);
  const auto bad = model::config::ConfigDocument::load_string("tracker:\n  interior_sectors: 17\n", "b.yaml");
  try {
    (void)kmeans_tracker_params_from_yaml(bad.root().child("tracker"));
    FAIL() << "no throw";
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("interior_sectors"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b.yaml"), std::string::npos) << e.what();
  }
}

StereoTrackerParams pair_params(CouplingMethod method) {
  StereoTrackerParams p;
  p.method = method;
  for (int i = 0; i < 2; ++i) {
    // f = 10 mm, delta = 10 um: fx = fy = 1000 px; principal point at the image centre.
    auto& c = p.cameras[static_cast<size_t>(i)];
    c.unit = std::make_shared<const model::optics::CameraHead>(model::optics::single_camera_unit(
        Eigen::Vector3d(i == 0 ? -0.15 : 0.15, 0, 0), model::optics::ThinLens(0.01, 2.0, 3.0),
        model::optics::CameraIntrinsics::from_lens(0.01, 1e-5, 160, 120)));
    c.reference_focal_length = 0.01;
    auto& init = p.initialisation[static_cast<size_t>(i)];
    init.mode = TrackerInitialisation::Mode::kPoints;
    init.target_points = {Eigen::Vector2d(80, 60)};
    init.background_point = Eigen::Vector2d(80, 85);
  }
  return p;
}

// Left: a red disc centred on row 60; right: the same disc centred on row 66. With parallel cameras
// (pan = tilt = 0, equal focal lengths, horizontal baseline) the epipolar lines are image rows, so
// the line of one camera's centre in the other is that centre's row and |y_d| = 6 px. Method 2
// (w = 1) moves the constrained camera's centre exactly onto it; Method 1 leaves both.
TEST(StereoTrackerBlock, Method2PutsTheConstrainedCentreOnTheEpipolarLine) {
  std::array<cv::Mat, 2> frames;
  for (int i = 0; i < 2; ++i) {
    frames[static_cast<size_t>(i)] = cv::Mat(120, 160, CV_8UC3, cv::Scalar(200, 160, 60));
  }
  cv::circle(frames[0], cv::Point(80, 60), 12, cv::Scalar(20, 20, 230), cv::FILLED);
  cv::circle(frames[1], cv::Point(80, 66), 12, cv::Scalar(20, 20, 230), cv::FILLED);
  const StereoTrackerBlock m2(pair_params(CouplingMethod::kFullConstraint));
  const std::array<Eigen::Vector2d, 2> angles = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  const auto r = m2.process(false, {}, frames, angles, {0.01, 0.01});
  const size_t c = r.decision.constrained == StereoCamera::kLeft ? 0 : 1;
  EXPECT_EQ(r.decision.weight, 1.0);
  const double y_ref = r.states[1 - c].ellipse.centre.y();
  EXPECT_NEAR(r.states[c].ellipse.centre.y(), y_ref, 1e-9);
  EXPECT_NEAR(std::abs(r.shift.y_d), 6.0, 0.5);

  const StereoTrackerBlock m1(pair_params(CouplingMethod::kIndependent));
  const auto r1 = m1.process(false, {}, frames, angles, {0.01, 0.01});
  EXPECT_EQ(r1.decision.weight, 0.0);
  EXPECT_NEAR(r1.states[1].ellipse.centre.y() - r1.states[0].ellipse.centre.y(), 6.0, 0.5);
}

// The two computers (partner_delay_frames 1): each camera is constrained by the partner's
// observation of the previous frame, not the partner's centre now. The left frame's disc is on
// row 60 and the right's on row 66 as above, but the left computer last sent row 50 with R = 1
// (above any R of eq. 10, a mean of r(u) < 1), and the right computer last sent R = 0. So the
// right computer constrains itself (Method 2, w = 1) onto the stale line, row 50 (parallel
// cameras: the line is the row), and the left computer, seeing R_r = 0, does not constrain
// itself. Without a partner observation (the first frames), nothing is constrained.
TEST(StereoTrackerBlock, TwoComputersConstrainWithThePartnersStaleObservation) {
  std::array<cv::Mat, 2> frames;
  for (int i = 0; i < 2; ++i) frames[static_cast<size_t>(i)] = cv::Mat(120, 160, CV_8UC3, cv::Scalar(200, 160, 60));
  cv::circle(frames[0], cv::Point(80, 60), 12, cv::Scalar(20, 20, 230), cv::FILLED);
  cv::circle(frames[1], cv::Point(80, 66), 12, cv::Scalar(20, 20, 230), cv::FILLED);
  auto p = pair_params(CouplingMethod::kFullConstraint);
  p.partner_delay_frames = 1;
  const StereoTrackerBlock b(p);
  EXPECT_EQ(b.num_discrete_states(), 1 + 2 * KMeansTrackerState::kPackedSize + 2 * PartnerObservation::kPackedSize);
  const std::array<Eigen::Vector2d, 2> angles = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  std::array<PartnerObservation, 2> stale;
  stale[0] = {true, Eigen::Vector2d(80, 50), Eigen::Vector2d::Zero(), 0.01, 1.0};
  stale[1] = {true, Eigen::Vector2d(80, 66), Eigen::Vector2d::Zero(), 0.01, 0.0};
  const auto r = b.process(false, {}, frames, angles, {0.01, 0.01}, stale);
  EXPECT_NEAR(r.states[1].ellipse.centre.y(), 50.0, 1e-9);
  EXPECT_NEAR(r.states[0].ellipse.centre.y(), 60.0, 0.5);
  EXPECT_EQ(r.decision.constrained, StereoCamera::kRight);
  EXPECT_EQ(r.decision.weight, 1.0);
  // What this frame sends: the final centres.
  EXPECT_TRUE(r.observed[1].valid);
  EXPECT_NEAR(r.observed[1].centre.y(), 50.0, 1e-9);

  const auto none = b.process(false, {}, frames, angles, {0.01, 0.01});
  EXPECT_EQ(none.decision.weight, 0.0);
  EXPECT_NEAR(none.states[1].ellipse.centre.y() - none.states[0].ellipse.centre.y(), 6.0, 0.5);
}

TEST(StereoTrackerBlock, PortsAndBadParameters) {
  const StereoTrackerBlock b(pair_params(CouplingMethod::kRelativeReliability));
  EXPECT_EQ(b.num_inputs(), 6);
  EXPECT_EQ(b.output_ports()[b.output_index("target")].size, 3);
  EXPECT_EQ(b.output_ports()[b.output_index("distance")].unit, "m");
  EXPECT_EQ(b.num_discrete_states(), 1 + 2 * KMeansTrackerState::kPackedSize);
  auto p = pair_params(CouplingMethod::kRelativeReliability);
  p.cameras[1].unit = p.cameras[0].unit;
  try {
    (void)StereoTrackerBlock(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("baseline"), std::string::npos);
  }
}


std::array<cv::Mat, 2> disc_pair(int right_row) {
  std::array<cv::Mat, 2> frames;
  for (int i = 0; i < 2; ++i) frames[static_cast<size_t>(i)] = cv::Mat(120, 160, CV_8UC3, cv::Scalar(200, 160, 60));
  cv::circle(frames[0], cv::Point(80, 60), 12, cv::Scalar(20, 20, 230), cv::FILLED);
  cv::circle(frames[1], cv::Point(80, right_row), 12, cv::Scalar(20, 20, 230), cv::FILLED);
  return frames;
}

// Both cameras initialised by points (the disc's centre) or by a box around the disc.
StereoTrackerParams initialised_by(TrackerInitialisation::Mode mode) {
  auto p = pair_params(CouplingMethod::kRelativeReliability);
  for (auto& init : p.initialisation) {
    init.mode = mode;
    init.box = cv::Rect(66, 46, 28, 28);
  }
  return p;
}

// The block alone in a diagram, its inputs exported (frames, zero angles, f = 10 mm).
std::shared_ptr<const model::Diagram> tracker_diagram(const StereoTrackerParams& p) {
  model::DiagramBuilder b;
  b.add<StereoTrackerBlock>("tracker", p);
  for (const char* in : {"frame_left", "frame_right", "angles_left", "angles_right", "focal_length_left",
                         "focal_length_right"}) {
    b.export_input(in, std::string("tracker.") + in);
  }
  b.export_output("centre_left", "tracker.centre_left");
  return b.build();
}

void feed(model::DiagramContext& ctx, const std::array<cv::Mat, 2>& frames) {
  ctx.exported_input(0).frame = frames[0];
  ctx.exported_input(1).frame = frames[1];
  ctx.exported_input(4).vector[0] = 0.01;
  ctx.exported_input(5).vector[0] = 0.01;
}

// output_and_update (one frame step for both) gives exactly what output() and update() give,
// on the first frame (initialisation) and on the next.
TEST(StereoTrackerBlock, OneStepForOutputAndUpdateEqualsTheTwoCalls) {
  for (const auto mode : {TrackerInitialisation::Mode::kPoints, TrackerInitialisation::Mode::kBox}) {
    const StereoTrackerParams p = initialised_by(mode);
    auto d = tracker_diagram(p);
    const StereoTrackerBlock& block = dynamic_cast<const StereoTrackerBlock&>(d->block(0));
    model::DiagramContext ctx = d->create_context();
    model::BlockState x = block.initial_state();
    for (const int row : {66, 68}) {
      feed(ctx, disc_pair(row));
      const model::InputPorts u = ctx.inputs(0);
      std::vector<model::PortValue> y1(static_cast<size_t>(block.num_outputs())), y2(y1.size());
      for (size_t o = 0; o < y1.size(); ++o) {
        y1[o].vector = Eigen::VectorXd::Zero(block.output_ports()[o].size);
        y2[o].vector = y1[o].vector;
      }
      model::OutputPorts out1(std::span<model::PortValue>(y1.data(), y1.size()));
      model::OutputPorts out2(std::span<model::PortValue>(y2.data(), y2.size()));
      Eigen::VectorXd next1 = x.xd, next2 = x.xd;
      block.output(0.0, x, u, out1);
      block.update(0.0, x, u, next1);
      block.output_and_update(0.0, x, u, out2, next2);
      for (size_t o = 0; o < y1.size(); ++o) {
        for (Eigen::Index k = 0; k < y1[o].vector.size(); ++k) {
          const double a = y1[o].vector[k], b = y2[o].vector[k];
          EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << block.output_ports()[o].name << "[" << k << "]";
        }
      }
      // The state's meaningful part: the flag, and per camera the counts, the ellipse, the
      // last frame's outputs and the valid centres (a KMeansTrackerState leaves its unused
      // entries uninitialised, so those are not compared).
      EXPECT_EQ(next1[0], next2[0]);
      constexpr int n = KMeansTrackerState::kPackedSize;
      for (int cam = 0; cam < 2; ++cam) {
        const auto a = KMeansTrackerState::unpack(next1.segment(1 + cam * n, n));
        const auto b = KMeansTrackerState::unpack(next2.segment(1 + cam * n, n));
        EXPECT_EQ(a.n_target, b.n_target);
        EXPECT_EQ(a.m_non_target, b.m_non_target);
        EXPECT_EQ(a.ellipse.centre, b.ellipse.centre);
        EXPECT_EQ(a.ellipse.covariance, b.ellipse.covariance);
        EXPECT_EQ(a.target_pixels, b.target_pixels);
        EXPECT_EQ(a.reliability, b.reliability);
        for (int i = 0; i < a.n_target; ++i) EXPECT_EQ(a.target[static_cast<size_t>(i)], b.target[static_cast<size_t>(i)]);
        for (int j = 0; j < a.m_non_target; ++j) {
          EXPECT_EQ(a.non_target[static_cast<size_t>(j)], b.non_target[static_cast<size_t>(j)]);
        }
      }
      x.xd = next1;
    }
  }
}

// Everything the first frame's initialisation would refuse is refused when the block is built,
// so the loop's first step cannot throw.
TEST(StereoTrackerBlock, InitialisationTheFirstFrameWouldRefuseIsRefusedAtConstruction) {
  auto box = pair_params(CouplingMethod::kRelativeReliability);
  box.initialisation[1].mode = TrackerInitialisation::Mode::kBox;
  box.initialisation[1].box = cv::Rect(150, 10, 20, 20);  // past the 160-pixel width
  EXPECT_THROW((void)StereoTrackerBlock(box), std::invalid_argument);
  box.initialisation[1].box = cv::Rect(10, 10, 20, 20);
  box.initialisation[1].box_target_centres = 0;
  EXPECT_THROW((void)StereoTrackerBlock(box), std::invalid_argument);
  auto points = pair_params(CouplingMethod::kRelativeReliability);
  points.initialisation[0].target_points = {Eigen::Vector2d(200, 60)};
  EXPECT_THROW((void)StereoTrackerBlock(points), std::invalid_argument);
  points.initialisation[0].target_points = {Eigen::Vector2d(80, 85)};  // on the background point
  EXPECT_THROW((void)StereoTrackerBlock(points), std::invalid_argument);
}

// The loop's first cycle runs DiscreteStepper::start (every output once) and the first instant
// (output_and_update) on the first frame pair: the trackers' initialisation included, nothing
// allocates. A frame of the wrong size is a bad frame, not an exception.
TEST(StereoTrackerBlock, FirstFrameInitialisationAndStepDoNotAllocate) {
  SACCADE_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  for (const auto mode : {TrackerInitialisation::Mode::kPoints, TrackerInitialisation::Mode::kBox}) {
    const StereoTrackerParams p = initialised_by(mode);
    auto d = tracker_diagram(p);
    model::DiagramContext ctx = d->create_context();
    model::DiscreteStepper stepper(*d);
    const std::vector<char> fresh(static_cast<size_t>(d->num_blocks()), 1);
    const auto frames = disc_pair(66), later = disc_pair(68);
    const cv::Mat small(60, 80, CV_8UC3, cv::Scalar::all(0));
    long count = -1;
    {
      hw::testing::AllocationCounter counting;
      feed(ctx, frames);
      stepper.start(0.0, ctx);
      stepper.step(0.0, ctx, fresh);
      feed(ctx, later);
      stepper.step(p.period, ctx, fresh);
      ctx.exported_input(0).frame = small;
      stepper.step(2 * p.period, ctx, fresh);
      count = counting.count();
    }
    EXPECT_EQ(count, 0) << (mode == TrackerInitialisation::Mode::kBox ? "box" : "points");
    EXPECT_NEAR(ctx.output({0, 0}).vector.x(), 80.0, 1.0);
    EXPECT_EQ(stepper.update_count(0), 3);
  }
}

}  // namespace
}  // namespace saccade::estimation::kmeans
