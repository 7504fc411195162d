// The table form of eq. (8) must give the reference decision for 8-bit colours: hand-checked
// colours, and agreement with is_target_rgb over a lattice of the RGB cube for two windows
// (the paper's, and one across hue 0 in the standard convention).
#include "estimation/hue_decision_table.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace saccade::estimation {
namespace {

TEST(HueDecisionTable, HandCheckedColours) {
  const HueDecisionTable table(zhao2011_red_flower_thresholds());
  EXPECT_TRUE(table.accepts(200, 30, 40));
  EXPECT_TRUE(table.accepts(200, 40, 30));
  EXPECT_TRUE(table.accepts(200, 80, 30));
  EXPECT_FALSE(table.accepts(200, 30, 80));
  EXPECT_FALSE(table.accepts(40, 160, 60));
  EXPECT_FALSE(table.accepts(210, 205, 40));
  EXPECT_FALSE(table.accepts(0, 0, 0));
  EXPECT_FALSE(table.accepts(255, 255, 255));
  EXPECT_FALSE(table.accepts(76, 0, 0));  // v = 76 is not > 76
  EXPECT_TRUE(table.accepts(77, 0, 0));
}

void expect_matches_reference(const HueThresholds& t) {
  const HueDecisionTable table(t);
  int mismatches = 0;
  for (int r = 0; r < 256; r += 3) {
    for (int g = 0; g < 256; g += 3) {
      for (int b = 0; b < 256; b += 3) {
        mismatches += table.accepts(r, g, b) != is_target_rgb(r, g, b, t) ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(HueDecisionTable, MatchesReferenceForZhaoThresholds) {
  expect_matches_reference(zhao2011_red_flower_thresholds());
}

TEST(HueDecisionTable, MatchesReferenceForWindowAcrossZero) {
  expect_matches_reference(HueThresholds{355.0, 10.0, 0.2, 40.0, kStandardHueOffsetDeg});
  expect_matches_reference(HueThresholds{200.0, 180.0, 0.0, 0.0, kStandardHueOffsetDeg});
}

TEST(HueDecisionTable, RejectsInvalidThresholds) {
  HueThresholds t = zhao2011_red_flower_thresholds();
  t.hue_half_width_deg = -1.0;
  EXPECT_THROW(HueDecisionTable{t}, std::invalid_argument);
}

}  // namespace
}  // namespace saccade::estimation
