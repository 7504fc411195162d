// The pendulum study: the runs' figures aggregated (means, Student-t intervals) against a hand
// calculation, the release draws, where Method 2 becomes the worst, the sweep's key check, and
// a sharded sweep whose merged summary equals the unsharded one (a tiny study: 6 frames at
// 160 x 120, two methods, two runs, two sweep values).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "systems/experiment.hpp"
#include "systems/oike2007/oike_pendulum_study.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::systems::oike2007 {
namespace {

// Two runs with avg 1 and 3, dev 0.5 and 0.7: avg 2, dev 0.6, interval 2 -/+ t_{0.975,1} s / sqrt 2
// with s = sqrt(2): 2 -/+ 12.706205.
TEST(PendulumStudy, AggregatesRunsAsMeansWithStudentTIntervals) {
  const nlohmann::json a = {{"table1", {{"avg_deg", 1.0}, {"dev_deg", 0.5}}}, {"central_third_fraction", 1.0}};
  const nlohmann::json b = {{"table1", {{"avg_deg", 3.0}, {"dev_deg", 0.7}}}, {"central_third_fraction", 0.5}};
  const nlohmann::json m = aggregate_runs({a, b});
  EXPECT_DOUBLE_EQ(m["table1"]["avg_deg"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(m["table1"]["dev_deg"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(m["central_third_fraction"].get<double>(), 0.75);
  EXPECT_NEAR(m["table1"]["avg_deg_ci95"][0].get<double>(), 2.0 - 12.706205, 1e-6);
  EXPECT_NEAR(m["table1"]["avg_deg_ci95"][1].get<double>(), 2.0 + 12.706205, 1e-6);
  EXPECT_EQ(aggregate_runs({a}), a);  // one run: its figures, no interval
  EXPECT_THROW((void)aggregate_runs({}), std::invalid_argument);
}

TEST(PendulumStudy, ReleasesAreDeterministicPerRunAndOffWithoutAVariation) {
  EXPECT_EQ(draw_release({}, 3).theta0_offset, 0.0);
  ReleaseVariation v;
  v.enabled = true;
  v.theta0 = 0.01;
  v.phase = 0.03;
  const Release r1 = draw_release(v, 1), r1b = draw_release(v, 1), r2 = draw_release(v, 2);
  EXPECT_EQ(r1.theta0_offset, r1b.theta0_offset);
  EXPECT_NE(r1.theta0_offset, r2.theta0_offset);
  EXPECT_GE(r1.lead, 0.0);
  EXPECT_LT(r1.lead, 0.03);
}

TEST(PendulumStudy, Method2WorstFromTheFirstValueAfterWhichItStaysWorst) {
  const std::vector<double> x = {0, 1, 2, 3};
  EXPECT_EQ(method2_worst_from(x, {1, 1, 1, 1}, {0.5, 2, 0.9, 3}, {0.8, 0.8, 0.8, 0.8}), 3.0);
  EXPECT_EQ(method2_worst_from(x, {1, 1, 1, 1}, {0.5, 2, 1.1, 3}, {0.8, 0.8, 0.8, 0.8}), 1.0);
  EXPECT_TRUE(std::isnan(method2_worst_from(x, {1, 1, 1, 1}, {0.5, 2, 1.1, 0.9}, {0.8, 0.8, 0.8, 0.8})));
}

std::string tiny_study(const std::string& sweep_key) {
  std::ifstream in(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/pendulum_realistic.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string t = ss.str();
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
  };
  replace("methods: [1, 2, 3]", "methods: [1, 2]");
  replace("frames: 120 ", "frames: 6 ");
  replace("strip_frames: [0, 20, 40, 60, 80, 100]", "strip_frames: [0]");
  replace("width: 640 ", "width: 160 ");
  replace("height: 480", "height: 120");
  replace("pixel_pitch: 7.4e-6 ", "pixel_pitch: 29.6e-6 ");
  replace("runs: 3 ", "runs: 2 ");
  return t + "\nsweep:\n  name: tiny\n  key: " + sweep_key + "\n  values: [0.0, 1.0]\n";
}

std::filesystem::path write_config(const std::string& text, const std::string& name) {
  const auto dir = test_support::scratch_root() / "pendulum_study_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(PendulumStudy, SweepRefusesAKeyTheConfigDoesNotHave) {
  const auto path = write_config(tiny_study("world.imperfections.calibration.scael"), "bad_key.yaml");
  try {
    (void)load_experiment(path.string());
    FAIL() << "no throw";
  } catch (const model::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.key"), std::string::npos) << e.what();
  }
}

// The sweep run whole, and as shards 0/3, 1/3, 2/3 merged: the same figures.
TEST(PendulumStudy, MergedShardsEqualTheUnshardedSweep) {
  const auto path = write_config(tiny_study("world.imperfections.calibration.scale"), "tiny.yaml");
  const auto experiment = load_experiment(path.string());
  ASSERT_TRUE(experiment->supports_shards());
  const auto base = path.parent_path();
  std::filesystem::remove_all(base / "whole");
  std::filesystem::create_directories(base / "whole");
  experiment->run(base / "whole");
  std::vector<nlohmann::json> shards;
  for (int k = 0; k < 3; ++k) {
    const auto dir = base / ("shard" + std::to_string(k));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    experiment->run_shard(dir, k, 3);
    shards.push_back(read_json(dir / "shard.json"));
  }
  std::filesystem::remove_all(base / "merged");
  std::filesystem::create_directories(base / "merged");
  EXPECT_THROW(experiment->merge_shards({shards[0], shards[2]}, base / "merged"), std::runtime_error);  // unit missing
  experiment->merge_shards(shards, base / "merged");
  nlohmann::json whole = read_json(base / "whole" / "summary.json");
  nlohmann::json merged = read_json(base / "merged" / "summary.json");
  auto& fw = whole.contains("figures") ? whole["figures"] : whole;
  auto& fm = merged.contains("figures") ? merged["figures"] : merged;
  ASSERT_TRUE(fw.contains("sweep"));
  EXPECT_EQ(fw["sweep"], fm["sweep"]);
  EXPECT_EQ(fw["sweep"]["table1"]["method1"].size(), 2u);
  EXPECT_TRUE(fw["sweep"]["table1"]["method2"][0].contains("avg_deg_ci95"));
  std::ifstream a(base / "whole" / "sweep_tiny.csv"), b(base / "merged" / "sweep_tiny.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

}  // namespace
}  // namespace saccade::systems::oike2007
