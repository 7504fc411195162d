// The jittered command link: with no jitter it is the unit's fixed delay line; with jitter every
// command arrives N + j_c slots after it was issued (j_c in 0..M), first in, first out.
#include "model/imperfections/jittered_command_delay.hpp"

#include <gtest/gtest.h>

#include "tests/model/imperfections/sampled_block_support.hpp"

namespace saccade::model::imperfections {
namespace {

double step_block(const JitteredCommandDelay& b, BlockState& x, double t, double u_now) {
  const Eigen::VectorXd y = output_then_update(b, x, t, Eigen::Vector2d(u_now, -u_now));
  EXPECT_EQ(y[1], -y[0]);
  return y[0];
}

// h = 0.01 s, commands every 0.05 s (5 slots): command c holds the value c + 1 from step 5 c.
JitteredCommandDelayParams params(double jitter) {
  JitteredCommandDelayParams p;
  p.latency = 0.02;  // N = 2
  p.jitter = jitter;
  p.step = 0.01;
  p.command_period = 0.05;
  p.seed = 7;
  return p;
}

TEST(JitteredCommandDelay, WithoutJitterItIsTheFixedDelayLine) {
  const JitteredCommandDelay b(params(0.0));
  EXPECT_EQ(b.max_extra_slots(), 0);
  BlockState x = b.initial_state();
  for (int m = 0; m < 40; ++m) {
    const double y = step_block(b, x, 0.01 * m, m / 5 + 1.0);
    EXPECT_EQ(y, m >= 2 ? (m - 2) / 5 + 1.0 : 0.0) << m;
  }
}

// M = 3 extra slots. The value at step m is that of the newest command c with 5 c' + slots(c') <= m
// for every c' <= c (first in, first out), computed here from command_slots alone.
TEST(JitteredCommandDelay, EachCommandArrivesAfterItsOwnLatencyInOrder) {
  const JitteredCommandDelay b(params(0.03));
  ASSERT_EQ(b.max_extra_slots(), 3);
  bool varied = false;
  for (long long c = 0; c < 8; ++c) {
    EXPECT_GE(b.command_slots(c), 2);
    EXPECT_LE(b.command_slots(c), 5);
    varied = varied || b.command_slots(c) != b.command_slots(0);
  }
  EXPECT_TRUE(varied);
  BlockState x = b.initial_state();
  for (int m = 0; m < 40; ++m) {
    double expected = 0.0;
    for (long long c = 0; 5 * c <= m; ++c) {
      if (5 * c + b.command_slots(c) > m) break;  // not yet here, nor anything after it
      expected = static_cast<double>(c) + 1.0;
    }
    EXPECT_EQ(step_block(b, x, 0.01 * m, m / 5 + 1.0), expected) << m;
  }
}

}  // namespace
}  // namespace saccade::model::imperfections
