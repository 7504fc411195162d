// The unit's state at a frame's exposure: ExposureAngles against hand values (and a negative
// age as 0); ExposureRate on a hand-computed sequence of frames (the measured rate before two
// frames exist, the mean rate between two exposures, a reused frame holding it, an uneven
// frame interval), and a unit turning at a constant rate seen through late frames: the rate
// at the exposures is exact while the rate at the read is not.
#include "estimation/exposure_state.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace saccade::estimation {
namespace {

// Evaluates `block` with vector inputs `in` (one output of size 2) and advances its state.
class Harness {
 public:
  explicit Harness(const model::Block& block) : block_(block), x_(block.initial_state()) {}
  Eigen::Vector2d step(std::initializer_list<Eigen::VectorXd> in) {
    std::array<model::PortValue, 4> values;
    std::array<const model::PortValue*, 4> ptrs{};
    size_t n = 0;
    for (const auto& v : in) {
      values[n].vector = v;
      ptrs[n] = &values[n];
      ++n;
    }
    const model::InputPorts u(std::span<const model::PortValue* const>(ptrs.data(), n));
    model::PortValue out;
    out.vector = Eigen::VectorXd::Zero(2);
    model::OutputPorts y(std::span<model::PortValue>(&out, 1));
    block_.output(0.0, x_, u, y);
    if (block_.period()) {
      Eigen::VectorXd next = x_.xd;
      block_.update(0.0, x_, u, next);
      x_.xd = next;
    }
    return out.vector;
  }

 private:
  const model::Block& block_;
  model::BlockState x_;
};

Eigen::VectorXd vec(double a) { return Eigen::VectorXd::Constant(1, a); }
Eigen::VectorXd vec(double a, double b) { return Eigen::Vector2d(a, b); }

TEST(ExposureAngles, SubtractsTheMotionSinceTheStamp) {
  const ExposureAngles block;
  Harness h(block);
  // age = 10.050 - 10.000 = 0.05 s; angles = (0.2, -0.1) - 0.05 (1.0, -0.4) = (0.15, -0.08).
  const Eigen::Vector2d a = h.step({vec(0.2, -0.1), vec(1.0, -0.4), vec(10.05), vec(10.0)});
  EXPECT_NEAR(a[0], 0.15, 1e-12);
  EXPECT_NEAR(a[1], -0.08, 1e-12);
  // A stamp after the read (clock skew) is an age of 0, not a look into the future.
  const Eigen::Vector2d b = h.step({vec(0.2, -0.1), vec(1.0, -0.4), vec(10.0), vec(10.01)});
  EXPECT_EQ(b, Eigen::Vector2d(0.2, -0.1));
}

TEST(ExposureRate, HandComputedSequence) {
  const ExposureRate block(1.0 / 30.0);
  ASSERT_TRUE(block.period().has_value());
  EXPECT_NEAR(block.period()->T, 1.0 / 30.0, 1e-15);
  Harness h(block);
  // inputs: exposure angles, stamp, measured rate
  // frame 0 (nothing before it): the measured rate.
  EXPECT_EQ(h.step({vec(0.10, 0.00), vec(1.000), vec(0.7, -0.2)}), Eigen::Vector2d(0.7, -0.2));
  // frame 1, 0.04 s later: ((0.13 - 0.10) / 0.04, (-0.01 - 0) / 0.04) = (0.75, -0.25).
  Eigen::Vector2d v = h.step({vec(0.13, -0.01), vec(1.040), vec(9.0, 9.0)});
  EXPECT_NEAR(v[0], 0.75, 1e-12);
  EXPECT_NEAR(v[1], -0.25, 1e-12);
  // the same frame again (a reused frame; the exposure angles may shift with the read): held.
  v = h.step({vec(0.50, 0.50), vec(1.040), vec(9.0, 9.0)});
  EXPECT_NEAR(v[0], 0.75, 1e-12);
  EXPECT_NEAR(v[1], -0.25, 1e-12);
  // next distinct frame 0.06 s after frame 1 (uneven interval): (0.19 - 0.13) / 0.06 = 1.0,
  // (-0.022 - (-0.01)) / 0.06 = -0.2. The reused frame's angles did not become the reference.
  v = h.step({vec(0.19, -0.022), vec(1.100), vec(9.0, 9.0)});
  EXPECT_NEAR(v[0], 1.0, 1e-12);
  EXPECT_NEAR(v[1], -0.2, 1e-12);
}

// A unit accelerating at a = 3 rad/s^2 from rest, frames exposed every 1/30 s and handed to
// the cycles 0.05 s late. The mean rate between two exposures is the rate at their midpoint,
// a (t_k + t_{k-1}) / 2, exactly (the angle is quadratic); the unit's rate at the read is
// a (t_k + 0.05), the a * age error that made the hardware PID see a target velocity.
TEST(ExposureRate, AcceleratingUnitThroughLateFrames) {
  const double T = 1.0 / 30.0, a = 3.0, age = 0.05;
  const ExposureRate rate_block(T);
  const ExposureAngles angle_block;
  Harness rate(rate_block), angles(angle_block);
  auto theta = [&](double t) { return 0.5 * a * t * t; };
  for (int k = 0; k < 10; ++k) {
    const double stamp = k * T, now = stamp + age;
    // ExposureAngles' first-order correction of the read angle, theta(now) - a now age, misses
    // the quadratic term a age^2 / 2; the test feeds it exactly so only ExposureRate is tested.
    const Eigen::Vector2d at_exposure =
        angles.step({vec(theta(now), 0.0), vec(a * now, 0.0), vec(now), vec(stamp)}) + Eigen::Vector2d(0.5 * a * age * age, 0.0);
    EXPECT_NEAR(at_exposure[0], theta(stamp), 1e-12) << k;
    const Eigen::Vector2d v = rate.step({at_exposure, vec(stamp), vec(a * now, 0.0)});
    if (k == 0) {
      EXPECT_NEAR(v[0], a * now, 1e-12);  // the measured rate until two frames exist
    } else {
      EXPECT_NEAR(v[0], a * (stamp - 0.5 * T), 1e-9) << k;  // the read rate a now is a (age + T/2) ahead
    }
  }
}

TEST(ExposureRate, RejectsABadPeriod) {
  EXPECT_THROW(ExposureRate(0.0), std::invalid_argument);
  EXPECT_THROW(ExposureRate(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

}  // namespace
}  // namespace saccade::estimation
