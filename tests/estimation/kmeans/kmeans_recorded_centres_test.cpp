// The K-means tracker keeps its centres through the issue 12 speed-up: its run over the bench
// sequence (bench/kmeans_bench_sequence.hpp: a three-band disc of radius 30 and 60 px over a
// textured background, 124 steps) is compared with the run of the code before the change,
// recorded by `kmeans_tracker_bench --write_centres=tests/estimation/kmeans/data/kmeans_bench_centres.txt`
// on that code. The independent source is that earlier implementation; the fixture was written by
// it, never by hand.
#include <gtest/gtest.h>

#include <string>

#include "bench/kmeans_bench_sequence.hpp"

namespace saccade::estimation::kmeans {
namespace {

namespace seq = saccade::bench::kmeans_sequence;

TEST(KMeansRecordedCentres, BenchSequenceRunMatchesTheRecordedRun) {
  const auto recorded =
      seq::read_fixture(std::string(SACCADE_SOURCE_DIR) + "/tests/estimation/kmeans/data/kmeans_bench_centres.txt");
  ASSERT_EQ(recorded.size(), seq::recorded_cases().size());
  for (const seq::RecordedCase& c : seq::recorded_cases()) {
    const std::string key = c.variant + "/" + std::to_string(c.radius);
    SCOPED_TRACE(key);
    ASSERT_EQ(recorded.count(key), 1u);
    const std::vector<seq::StepRecord>& want = recorded.at(key);
    const std::vector<seq::StepRecord> got = seq::recorded_run(seq::params_of(c.variant), c.radius);
    ASSERT_EQ(got.size(), want.size());
    ASSERT_EQ(got.size(), static_cast<std::size_t>(seq::kRecordedSteps));
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_NEAR(got[i].cx, want[i].cx, 1e-6) << "step " << i;
      EXPECT_NEAR(got[i].cy, want[i].cy, 1e-6) << "step " << i;
      EXPECT_NEAR(got[i].reliability, want[i].reliability, 1e-9) << "step " << i;
      EXPECT_EQ(got[i].target_pixels, want[i].target_pixels) << "step " << i;
      EXPECT_EQ(got[i].ellipse_pixels, want[i].ellipse_pixels) << "step " << i;
    }
    // The run tracks: the recorded centres follow the disc (a fixture of a lost track would
    // hold the tracker to nothing useful).
    const seq::Sequence& s = seq::sequence(c.radius);
    const cv::Point2d truth = s.truth[static_cast<std::size_t>(seq::frame_index(seq::kRecordedSteps - 1))];
    EXPECT_LT(std::hypot(want.back().cx - truth.x, want.back().cy - truth.y), 2.0);
  }
}

}  // namespace
}  // namespace saccade::estimation::kmeans
