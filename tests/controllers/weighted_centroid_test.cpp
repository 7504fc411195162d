// Tests of the weighted-centroid gaze controller (Zhao et al. eq. (15)-(16)): the eq. (16)
// weights at hand-computed depths and at the breakpoints, the Gauss-Newton step against a hand
// computation with two cameras and known Jacobians, the block's topology and bad parameters,
// and convergence of repeated steps to the closed-form angles that put a point on camera 4's
// optical axis.
#include "controllers/weighted_centroid.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "model/optics/camera_head.hpp"

namespace saccade::controllers {
namespace {

// The paper's breakpoints, eq. (17)-(20): 96, 334, 592.5, 871.5 mm.
const std::vector<double> kPaperD = {0.096, 0.334, 0.5925, 0.8715};

void expect_weights(double z, const std::array<double, 4>& expected) {
  const std::vector<double> w = centroid_weights(z, kPaperD);
  ASSERT_EQ(w.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(w[static_cast<size_t>(k)], expected[static_cast<size_t>(k)], 1e-12) << "z " << z << " camera " << k + 1;
}

TEST(CentroidWeights, Eq16AtHandComputedDepths) {
  expect_weights(0.05, {1, 0, 0, 0});
  expect_weights(0.2, {(0.334 - 0.2) / (0.334 - 0.096), (0.2 - 0.096) / (0.334 - 0.096), 0, 0});
  expect_weights(0.35, {0, (0.5925 - 0.35) / (0.5925 - 0.334), (0.35 - 0.334) / (0.5925 - 0.334), 0});
  expect_weights(0.7, {0, 0, (0.8715 - 0.7) / (0.8715 - 0.5925), (0.7 - 0.5925) / (0.8715 - 0.5925)});
  expect_weights(1.2, {0, 0, 0, 1});
  // 0.134 / 0.238 and 0.104 / 0.238 written out.
  EXPECT_NEAR(centroid_weights(0.2, kPaperD)[0], 0.5630252100840336, 1e-12);
}

TEST(CentroidWeights, Eq16AtTheBreakpointsIsOneCameraAndContinuous) {
  // z = D_k belongs to the interval below it (eq. (16): D_{k-1} < z <= D_k), where camera k's
  // weight is 1; just above D_k camera k's weight starts to fall.
  expect_weights(0.096, {1, 0, 0, 0});
  expect_weights(0.334, {0, 1, 0, 0});
  expect_weights(0.5925, {0, 0, 1, 0});
  expect_weights(0.8715, {0, 0, 0, 1});
  for (double d : kPaperD) {
    const auto below = centroid_weights(d - 1e-9, kPaperD), above = centroid_weights(d + 1e-9, kPaperD);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(below[static_cast<size_t>(k)], above[static_cast<size_t>(k)], 1e-7);
  }
}

TEST(CentroidWeights, SumToOneAndNaNGivesCameraOne) {
  for (double z = 0.01; z < 1.5; z += 0.0137) {
    double s = 0.0;
    for (double w : centroid_weights(z, kPaperD)) {
      EXPECT_GE(w, 0.0);
      s += w;
    }
    EXPECT_NEAR(s, 1.0, 1e-12);
  }
  expect_weights(std::numeric_limits<double>::quiet_NaN(), {1, 0, 0, 0});
}

TEST(CentroidWeights, RejectsBadBreakpoints) {
  EXPECT_THROW((void)centroid_weights(0.3, {0.1}), std::invalid_argument);
  try {
    (void)centroid_weights(0.3, {0.1, 0.3, 0.2, 0.9});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ascend"), std::string::npos) << e.what();
  }
}

// Two cameras, known Jacobians and centroids, target (255.5, 255.5):
//   J_A = [-600 20; 10 600], w_A = 0.25, c_A = (260, 250);  J_B = [-1200 0; -30 1190], w_B = 0.75, c_B = (250, 262)
//   N = sum w J^T J = [1170700 -28275; -28275 1152175],  g = sum w J^T e = (4115, 4998.75)
//   delta = -N^-1 g = (-0.0036219229799392795, -0.004427417599112794) rad;  F = 67 px^2.
TEST(WeightedCentroidStep, TwoCamerasAgainstAHandComputedStep) {
  std::array<CentroidTerm, 2> terms{};
  terms[0] = {{260, 250}, {255.5, 255.5}, (Eigen::Matrix2d() << -600, 20, 10, 600).finished(), 0.25};
  terms[1] = {{250, 262}, {255.5, 255.5}, (Eigen::Matrix2d() << -1200, 0, -30, 1190).finished(), 0.75};
  const GazeCorrection s = weighted_centroid_step(terms);
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.delta[0], -0.0036219229799392795, 1e-15);
  EXPECT_NEAR(s.delta[1], -0.004427417599112794, 1e-15);
  EXPECT_NEAR(s.cost, 67.0, 1e-12);
  EXPECT_LT(s.predicted_cost, s.cost);
}

TEST(WeightedCentroidStep, OneCameraIsAnExactLinearSolve) {
  std::array<CentroidTerm, 1> t{};
  t[0] = {{300, 200}, {255.5, 255.5}, (Eigen::Matrix2d() << -350, 0, 0, 350).finished(), 1.0};
  const GazeCorrection s = weighted_centroid_step(t);
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.delta[0], 44.5 / 350.0, 1e-15);   // u falls by 350 px/rad of pan
  EXPECT_NEAR(s.delta[1], 55.5 / 350.0, 1e-15);
  EXPECT_NEAR(s.predicted_cost, 0.0, 1e-18);
}

TEST(WeightedCentroidStep, RefusesWithoutWeightOrWithASingularJacobian) {
  std::array<CentroidTerm, 1> t{};
  t[0] = {{300, 200}, {255.5, 255.5}, (Eigen::Matrix2d() << -350, 0, 0, 350).finished(), 0.0};
  EXPECT_FALSE(weighted_centroid_step(t).ok);
  t[0].weight = 1.0;
  t[0].jacobian << -350, 350, -350, 350;  // rank 1
  EXPECT_FALSE(weighted_centroid_step(t).ok);
}

WeightedCentroidParams paper_params() {
  WeightedCentroidParams p;
  p.breakpoints = kPaperD;
  return p;
}

TEST(WeightedCentroidController, Topology) {
  const WeightedCentroidController c(model::optics::zhao2011_camera_head(), paper_params());
  ASSERT_EQ(c.num_inputs(), 6);
  EXPECT_EQ(c.input_ports()[0].name, "centroids");
  EXPECT_EQ(c.input_ports()[0].size, 8);
  EXPECT_EQ(c.input_ports()[0].unit, "px");
  EXPECT_EQ(c.input_ports()[1].name, "frame_angles");
  EXPECT_EQ(c.input_ports()[2].name, "angles");
  EXPECT_EQ(c.input_ports()[3].name, "target");
  EXPECT_EQ(c.input_ports()[3].unit, "m");
  EXPECT_EQ(c.input_ports()[4].name, "target_valid");
  EXPECT_EQ(c.input_ports()[5].name, "target_velocity");
  EXPECT_EQ(c.input_ports()[5].unit, "m/s");
  ASSERT_EQ(c.num_outputs(), 3);
  EXPECT_EQ(c.output_ports()[2].name, "reference_rate");
  EXPECT_EQ(c.output_ports()[2].unit, "rad/s");
  EXPECT_EQ(c.output_ports()[0].name, "reference");
  EXPECT_EQ(c.output_ports()[0].unit, "rad");
  EXPECT_EQ(c.output_ports()[1].name, "weights");
  EXPECT_EQ(c.output_ports()[1].size, 4);
  EXPECT_EQ(c.output_ports()[1].unit, "1");
  EXPECT_EQ(c.num_discrete_states(), 2);
  ASSERT_TRUE(c.period());
  EXPECT_EQ(c.period()->T, 0.002);
  EXPECT_TRUE(c.direct_feedthrough(0, 0));
}

TEST(WeightedCentroidController, RejectsBadParameters) {
  auto p = paper_params();
  p.breakpoints = {0.1, 0.2, 0.3};
  try {
    const WeightedCentroidController c(model::optics::zhao2011_camera_head(), p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WeightedCentroidParams.breakpoints"), std::string::npos) << e.what();
  }
  p = paper_params();
  p.period = 0.0;
  EXPECT_THROW(WeightedCentroidController(model::optics::zhao2011_camera_head(), p), std::invalid_argument);
}

struct Inputs {
  Eigen::VectorXd centroids = Eigen::VectorXd::Constant(8, std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXd frame_angles = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd angles = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd valid = Eigen::VectorXd::Ones(1);
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(3);
  std::array<model::PortValue, 6> values;
  std::array<const model::PortValue*, 6> ptrs{};
  model::InputPorts ports() {
    values[0].vector = centroids;
    values[1].vector = frame_angles;
    values[2].vector = angles;
    values[3].vector = target;
    values[4].vector = valid;
    values[5].vector = velocity;
    for (size_t i = 0; i < 6; ++i) ptrs[i] = &values[i];
    return model::InputPorts(std::span<const model::PortValue* const>(ptrs.data(), ptrs.size()));
  }
};

// Closed form: camera 4 sits at o = (a, a, 0) in H (a = 11.5 mm, zero mount offsets). The point
// p lies on its optical axis when R_y(psi) R_x(phi) (a, a, s) = p for some s > 0:
//   p_x cos psi - p_z sin psi = a            -> psi
//   (p_y, r) = R_x(phi) applied to (a, s) in the (y, z) plane, r = p_x sin psi + p_z cos psi,
//   s = sqrt(p_y^2 + r^2 - a^2)              -> phi = atan2(a r - s p_y, a p_y + s r)
Eigen::Vector2d camera_four_aim(const Eigen::Vector3d& p) {
  const double a = 0.0115;
  const double rho = std::hypot(p.x(), p.z()), base = std::atan2(p.x(), p.z());
  const double psi = base - std::asin(a / rho);  // p_x cos psi - p_z sin psi = rho sin(base - psi) = a
  const double r = p.x() * std::sin(psi) + p.z() * std::cos(psi);
  const double s = std::sqrt(p.y() * p.y() + r * r - a * a);
  return {psi, std::atan2(a * r - s * p.y(), a * p.y() + s * r)};
}

TEST(WeightedCentroidController, RepeatedStepsPutTheTargetOnCameraFoursAxis) {
  const auto head = model::optics::zhao2011_camera_head();
  const WeightedCentroidController c(head, paper_params());
  const Eigen::Vector3d p(0.08, -0.05, 1.1);  // beyond D_4: camera 4 alone (eq. (16))
  const double a = 0.0115;
  const double psi = camera_four_aim(p)[0], phi = camera_four_aim(p)[1];
  ASSERT_NEAR(p.x() * std::cos(psi) - p.z() * std::sin(psi), a, 1e-15);

  for (const bool predict : {false, true}) {
    auto params = paper_params();
    params.use_prediction = predict;
    const WeightedCentroidController ctl(head, params);
    Eigen::Vector2d q(0.0, 0.0);
    Inputs in;
    in.target = p;
    for (int k = 0; k < 6; ++k) {
      for (int i = 1; i <= 4; ++i) {
        in.centroids.segment<2>(2 * (i - 1)) = *head.camera(i).intrinsics.project(head.X_WC(i, q[0], q[1]).inverse() * p);
      }
      in.frame_angles = q;
      in.angles = q;
      q = ctl.reference(in.ports(), q);
    }
    EXPECT_NEAR(q[0], psi, 1e-9) << "prediction " << predict;
    EXPECT_NEAR(q[1], phi, 1e-9) << "prediction " << predict;
  }
}

TEST(WeightedCentroidController, MeasuredModeBaseIsTheFrameAnglesAndItHoldsWhenBlind) {
  const auto head = model::optics::zhao2011_camera_head();
  const WeightedCentroidController c(head, paper_params());
  Inputs in;
  in.valid[0] = 0.0;
  const Eigen::Vector2d held(0.3, -0.2);
  EXPECT_EQ(c.reference(in.ports(), held), held);  // nothing seen: hold
  // Camera 2 sees the object exactly at its principal point at frame angles (0.1, 0.05): the
  // reference is the frame angles, whatever the current angles are.
  in.centroids.segment<2>(2) = Eigen::Vector2d(255.5, 255.5);
  in.frame_angles = Eigen::Vector2d(0.1, 0.05);
  in.angles = Eigen::Vector2d(0.4, 0.4);
  const Eigen::Vector2d q = c.reference(in.ports(), held);
  EXPECT_NEAR(q[0], 0.1, 1e-12);
  EXPECT_NEAR(q[1], 0.05, 1e-12);
}

// weights: selected (not in the paper): eq. (16)'s ramps collapsed onto eq. (7)'s switching
// points; at 350 mm (between D_2 and D_3, the paper's z_23 = 453 mm above it) camera 2 alone,
// and repeated steps centre camera 2 exactly on the target.
TEST(WeightedCentroidController, SelectedWeightingCentresTheEq7Camera) {
  const auto head = model::optics::zhao2011_camera_head();
  auto params = paper_params();
  params.use_prediction = true;
  params.weighting = CentroidWeighting::kSelected;
  params.switching_points = {0.215, 0.453, 0.732};  // the paper's (IV)
  const WeightedCentroidController c(head, params);
  const Eigen::Vector3d p(0.01, 0.005, 0.35);
  Inputs in;
  in.target = p;
  Eigen::Vector2d q(0.0, 0.0);
  std::array<double, 4> w{};
  for (int k = 0; k < 6; ++k) {
    in.angles = q;
    q = c.reference(in.ports(), q, w);
  }
  EXPECT_EQ(w[0], 0.0);
  EXPECT_EQ(w[1], 1.0);
  EXPECT_EQ(w[2], 0.0);
  EXPECT_EQ(w[3], 0.0);
  const auto c2 = head.camera(2).intrinsics.project(head.X_WC(2, q[0], q[1]).inverse() * p);
  ASSERT_TRUE(c2.has_value());
  EXPECT_NEAR(c2->x(), head.camera(2).intrinsics.cx(), 1e-6);
  EXPECT_NEAR(c2->y(), head.camera(2).intrinsics.cy(), 1e-6);
  params.switching_points.pop_back();
  EXPECT_THROW(WeightedCentroidController(head, params), std::invalid_argument);
}

// The reference-rate feed-forward (not in the paper): with camera 4 alone (beyond D_4) and the
// head on camera 4's aim, the rate along v is the time derivative of the closed-form aim angles
// psi(p), phi(p): pan analytically, d psi/dt = (p_z v_x - p_x v_z) / rho^2 + a (p_x v_x + p_z v_z)
// / (rho^2 sqrt(rho^2 - a^2)); tilt by a fine central difference of the closed form. Off by
// default, and zero without a target.
TEST(WeightedCentroidController, ReferenceRateIsTheTimeDerivativeOfTheAimAlongTheVelocity) {
  const auto head = model::optics::zhao2011_camera_head();
  auto params = paper_params();
  params.use_prediction = true;
  params.feed_forward = true;
  const WeightedCentroidController c(head, params);
  const Eigen::Vector3d p(0.08, -0.05, 1.1), v(0.9, 0.3, -2.0);
  Inputs in;
  in.target = p;
  in.velocity = v;
  in.angles = camera_four_aim(p);
  const Eigen::Vector2d rate = c.reference_rate(in.ports());
  const double a = 0.0115, rho2 = p.x() * p.x() + p.z() * p.z();
  const double pan_rate = (p.z() * v.x() - p.x() * v.z()) / rho2 + a * (p.x() * v.x() + p.z() * v.z()) / (rho2 * std::sqrt(rho2 - a * a));
  const double h = 1e-6;
  const double tilt_rate = (camera_four_aim(p + h * v)[1] - camera_four_aim(p - h * v)[1]) / (2.0 * h);
  // The block's central difference over +-T/2 has a truncation error O((|v| T / 2 / rho)^2), 3e-6
  // relative here (2 mm of a 1.1 m range).
  EXPECT_NEAR(rate[0], pan_rate, 1e-5 * std::abs(pan_rate));
  EXPECT_NEAR(rate[1], tilt_rate, 1e-5 * std::abs(tilt_rate) + 1e-9);
  in.valid[0] = 0.0;
  EXPECT_EQ(c.reference_rate(in.ports()), Eigen::Vector2d::Zero());
  params.feed_forward = false;
  in.valid[0] = 1.0;
  EXPECT_EQ(WeightedCentroidController(head, params).reference_rate(in.ports()), Eigen::Vector2d::Zero());
}

// The weights output: eq. (16) at the target's depth when every camera sees it, renormalised
// over the cameras left when one is dropped, all zero when the reference is held.
TEST(WeightedCentroidController, WeightsOutputIsEq16RenormalisedOverTheUsableCameras) {
  const auto head = model::optics::zhao2011_camera_head();
  const WeightedCentroidController c(head, paper_params());
  const Eigen::Vector3d p(0.0, 0.0, 0.35);  // on the head's axis at q = 0: z = 0.35 m, between D_2 and D_3
  Inputs in;
  in.target = p;
  for (int i = 1; i <= 4; ++i) in.centroids.segment<2>(2 * (i - 1)) = *head.camera(i).intrinsics.project(head.X_WC(i, 0.0, 0.0).inverse() * p);
  std::array<double, 4> w{};
  (void)c.reference(in.ports(), Eigen::Vector2d::Zero(), w);
  const double w2 = (0.5925 - 0.35) / (0.5925 - 0.334), w3 = (0.35 - 0.334) / (0.5925 - 0.334);  // eq. (16), by hand
  EXPECT_NEAR(w[0], 0.0, 1e-12);
  EXPECT_NEAR(w[1], w2, 1e-12);
  EXPECT_NEAR(w[2], w3, 1e-12);
  EXPECT_NEAR(w[3], 0.0, 1e-12);
  in.centroids.segment<2>(4).setConstant(std::numeric_limits<double>::quiet_NaN());  // camera 3 lost
  (void)c.reference(in.ports(), Eigen::Vector2d::Zero(), w);
  EXPECT_NEAR(w[1], 1.0, 1e-12);
  EXPECT_NEAR(w[0] + w[2] + w[3], 0.0, 1e-12);
  in.centroids.setConstant(std::numeric_limits<double>::quiet_NaN());
  in.valid[0] = 0.0;
  const Eigen::Vector2d held(0.3, -0.2);
  EXPECT_EQ(c.reference(in.ports(), held, w), held);
  for (const double wi : w) EXPECT_EQ(wi, 0.0);
}

}  // namespace
}  // namespace saccade::controllers
