// The pan-tilt readout against hand calculations: quantisation to the resolution's steps, a
// readout delay that shows as exactly that lag, and the delay line's start at the initial angles.
#include "model/imperfections/angle_readout.hpp"

#include <gtest/gtest.h>

#include "tests/model/imperfections/sampled_block_support.hpp"

namespace saccade::model::imperfections {
namespace {

Eigen::Vector2d step_block(const AngleReadout& b, BlockState& x, double t, const Eigen::Vector2d& a) {
  return output_then_update(b, x, t, a);
}

// q = 0.004 rad: 0.0059 -> 0.004, 0.0061 -> 0.008, -0.0101 -> -0.012 (round to the nearest step).
TEST(AngleReadout, QuantisesToTheResolution) {
  AngleReadoutParams p;
  p.resolution = 0.004;
  const AngleReadout b(p);
  EXPECT_EQ(b.slots(), 0);
  EXPECT_TRUE(b.direct_feedthrough(0, 0));
  BlockState x = b.initial_state();
  const Eigen::Vector2d y = step_block(b, x, 0.0, Eigen::Vector2d(0.0059, -0.0101));
  EXPECT_DOUBLE_EQ(y[0], 0.004);
  EXPECT_DOUBLE_EQ(y[1], -0.012);
  EXPECT_DOUBLE_EQ(b.quantise(0.0061), 0.008);
}

// delay 0.03 s on the 0.01 s grid: 3 slots; the reading at step k is the quantised angle of step
// k - 3, the initial angles before that.
TEST(AngleReadout, ADelayShowsAsThatLag) {
  AngleReadoutParams p;
  p.resolution = 0.001;
  p.delay = 0.03;
  p.step = 0.01;
  p.initial_angles = Eigen::Vector2d(0.2, -0.1);
  const AngleReadout b(p);
  ASSERT_EQ(b.slots(), 3);
  EXPECT_FALSE(b.direct_feedthrough(0, 0));
  BlockState x = b.initial_state();
  for (int k = 0; k < 8; ++k) {
    const auto a = [](int j) { return Eigen::Vector2d(0.2 + 0.0123 * j, -0.1 - 0.0071 * j); };
    const Eigen::Vector2d y = step_block(b, x, 0.01 * k, a(k));
    const Eigen::Vector2d expected = k >= 3 ? a(k - 3) : Eigen::Vector2d(0.2, -0.1);
    EXPECT_NEAR(y[0], 0.001 * std::round(expected[0] / 0.001), 1e-15) << k;
    EXPECT_NEAR(y[1], 0.001 * std::round(expected[1] / 0.001), 1e-15) << k;
  }
}

TEST(AngleReadout, RefusesADelayOffTheGrid) {
  AngleReadoutParams p;
  p.delay = 0.025;
  p.step = 0.01;
  EXPECT_THROW((void)AngleReadout(p), std::invalid_argument);
  p.delay = 0.0;
  p.resolution = -1.0;
  EXPECT_THROW((void)AngleReadout(p), std::invalid_argument);
}

}  // namespace
}  // namespace saccade::model::imperfections
