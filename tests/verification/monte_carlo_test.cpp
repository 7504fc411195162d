// Tests of the Monte Carlo sweep: the fraction passing on a case with a known stability
// boundary, shard + merge equal to the unsharded run, the distributions drawn, percentiles by
// hand, and the file and argument errors.
#include "verification/monte_carlo.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "verification/conversions.hpp"
#include "verification/interconnect.hpp"
#include "verification/stability_margins.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::verification {
namespace {

using ::testing::HasSubstr;

MonteCarloSpec gain_spec(int samples) {
  MonteCarloSpec s;
  s.samples = samples;
  s.seed = 42;
  s.ranges.push_back({"gain", Distribution::kUniform, 0.0, 12.0});
  return s;
}

// K / (s (s + 1) (s + 2)): stable for 0 < K < 6, gain margin 6 / K.
std::map<std::string, double> third_order(const ParameterSample& p) {
  const double k = p.at("gain");
  const StateSpace l = to_state_space(TransferFunction({k}, {1, 3, 2, 0}));
  bool stable = true;
  for (const auto& pole : feedback(l).poles()) stable = stable && pole.real() < -1e-9;
  const StabilityMargins m = stability_margins(LoopTransfer(l));
  return {{"stable", stable ? 1.0 : 0.0}, {"gain_margin", m.gain_margin}};
}

TEST(MonteCarlo, FractionPassingOfTheThirdOrderStabilityBoundary) {
  const int n = 400;
  const MonteCarloSpec spec = gain_spec(n);
  const auto lines = std::vector<SpecLine>{parse_spec_line("stable", "== 1")};
  const MonteCarloRun run = run_monte_carlo(spec, lines, third_order, {}, 2);
  int below = 0;
  for (const SampleResult& r : run.results) {
    const double k = r.parameters.at("gain");
    ASSERT_GE(k, 0.0);
    ASSERT_LT(k, 12.0);
    if (k < 6.0) ++below;
    EXPECT_EQ(r.passed, k < 6.0) << "K = " << k;
    EXPECT_NEAR(r.metrics.at("gain_margin"), 6.0 / k, 1e-8 * 6.0 / k);
  }
  const MonteCarloSummary s = summarise(run);
  EXPECT_EQ(s.samples, n);
  EXPECT_DOUBLE_EQ(s.fraction_passing, static_cast<double>(below) / n);
  // The uniform draw puts half the mass below K = 6: within 4 standard errors of 0.5.
  EXPECT_NEAR(s.fraction_passing, 0.5, 4.0 * std::sqrt(0.25 / n));
  EXPECT_EQ(s.failures.at("stable: == 1"), n - below);
}

TEST(MonteCarlo, ShardsMergeToTheUnshardedRun) {
  const MonteCarloSpec spec = gain_spec(37);
  const auto lines = std::vector<SpecLine>{parse_spec_line("gain_margin", ">= 1.5")};
  const std::string whole = to_json(run_monte_carlo(spec, lines, third_order, {}, 1)).dump(2);
  std::vector<MonteCarloRun> shards;
  for (int k = 0; k < 3; ++k) {
    // Through the JSON files a cluster job would write, with a different thread count each.
    const auto j = to_json(run_monte_carlo(spec, lines, third_order, {k, 3}, k + 1));
    shards.push_back(monte_carlo_run_from_json(nlohmann::json::parse(j.dump()), "shard"));
  }
  std::swap(shards[0], shards[2]);  // order of the arguments does not matter
  EXPECT_EQ(to_json(merge_runs(shards)).dump(2), whole);
}

TEST(MonteCarlo, SampleIDependsOnlyOnSeedAndI) {
  const MonteCarloSpec spec = gain_spec(10);
  const MonteCarloRun a = run_monte_carlo(spec, {}, third_order, {1, 2}, 3);
  ASSERT_EQ(a.results.size(), 5u);
  EXPECT_EQ(a.results[0].index, 5);
  EXPECT_EQ(a.results[0].parameters, draw_sample(spec, 5));
  MonteCarloSpec other = spec;
  other.seed = 43;
  EXPECT_NE(draw_sample(other, 5), draw_sample(spec, 5));
}

TEST(MonteCarlo, NonFiniteMetricsRoundTrip) {
  MonteCarloRun run;
  run.samples = 1;
  run.seed = 1;
  run.parameters = {"gain"};
  run.results.push_back({0, {{"gain", 0.1}}, {{"gm", INFINITY}, {"x", NAN}, {"y", -INFINITY}}, {}, true, ""});
  const MonteCarloRun back = monte_carlo_run_from_json(nlohmann::json::parse(to_json(run).dump()), "r");
  EXPECT_TRUE(std::isinf(back.results[0].metrics.at("gm")));
  EXPECT_TRUE(std::isnan(back.results[0].metrics.at("x")));
  EXPECT_EQ(back.results[0].metrics.at("y"), -INFINITY);
}

TEST(MonteCarlo, PercentilesInterpolateBetweenOrderStatistics) {
  MonteCarloRun run;
  run.samples = 6;
  for (int i = 0; i < 6; ++i) {
    // values 5, 4, 3, 2, 1 and one NaN
    const double v = i < 5 ? 5.0 - i : NAN;
    run.results.push_back({i, {}, {{"m", v}}, {}, i % 2 == 0, ""});
  }
  const MonteCarloSummary s = summarise(run);
  ASSERT_EQ(s.metrics.size(), 1u);
  const MetricDistribution& d = s.metrics[0];
  EXPECT_EQ(d.count, 5);
  EXPECT_EQ(d.nan_count, 1);
  EXPECT_DOUBLE_EQ(d.min, 1.0);
  EXPECT_DOUBLE_EQ(d.max, 5.0);
  EXPECT_DOUBLE_EQ(d.p50, 3.0);   // numpy.percentile([1..5], 50)
  EXPECT_DOUBLE_EQ(d.p05, 1.2);   // position 4 * 0.05 = 0.2
  EXPECT_DOUBLE_EQ(d.p95, 4.8);
  EXPECT_DOUBLE_EQ(d.mean, 3.0);
  EXPECT_EQ(s.passed, 3);
  EXPECT_DOUBLE_EQ(s.fraction_passing, 0.5);
}

std::string write(const std::string& name, const std::string& text) {
  const auto dir = saccade::test_support::scratch_root() / "saccade_monte_carlo_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

// Sigma = [[4, 2], [2, 5]] = L L^T with L = [[2, 0], [1, 2]] (4 = 2^2, 2 = 2 * 1, 5 = 1 + 2^2):
// for z = (0.5, -1) the draw is mean + L z = (1, -2) + (1, 0.5 - 2) = (2, -3.5).
TEST(ParameterCovarianceDraw, TwoByTwoWithAKnownCholeskyFactorGivesTheHandDraw) {
  ParameterCovariance c;
  c.names = {"a", "b"};
  c.mean = Eigen::Vector2d(1.0, -2.0);
  c.covariance = (Eigen::Matrix2d() << 4.0, 2.0, 2.0, 5.0).finished();
  const Eigen::MatrixXd L = covariance_factor(c.covariance);
  EXPECT_EQ(L, (Eigen::Matrix2d() << 2.0, 0.0, 1.0, 2.0).finished());
  const Eigen::VectorXd x = draw_from(c, Eigen::Vector2d(0.5, -1.0));
  EXPECT_EQ(x(0), 2.0);
  EXPECT_EQ(x(1), -3.5);
  EXPECT_THROW((void)draw_from(c, Eigen::Vector3d::Zero()), std::invalid_argument);
  // A semi-definite covariance (b = a): its factor still reproduces it, and every draw has b = a.
  c.covariance = (Eigen::Matrix2d() << 1.0, 1.0, 1.0, 1.0).finished();
  const Eigen::MatrixXd F = covariance_factor(c.covariance);
  EXPECT_LT((F * F.transpose() - c.covariance).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::VectorXd y = draw_from(c, Eigen::Vector2d(0.3, -1.7));
  EXPECT_NEAR(y(0) - c.mean(0), y(1) - c.mean(1), 1e-15);
}

TEST(MonteCarlo, CovarianceSamplesHaveTheFileMeanAndCovariance) {
  const std::string path = write("cov.yaml",
                                 "parameters: [resistance, torque_constant]\n"
                                 "mean: [4.0, 0.02]\n"
                                 "covariance: [0.04, 1.0e-4,\n"
                                 "             1.0e-4, 1.0e-6]\n");
  MonteCarloSpec spec;
  spec.samples = 20000;
  spec.covariance = load_parameter_covariance(path);
  spec.ranges.push_back({"load_inertia", Distribution::kUniform, 1.0, 3.0});
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  double lo = 10, hi = -10, umean = 0;
  for (int i = 0; i < spec.samples; ++i) {
    const ParameterSample p = draw_sample(spec, i);
    const Eigen::Vector2d x(p.at("resistance"), p.at("torque_constant"));
    mean += x;
    second += x * x.transpose();
    lo = std::min(lo, p.at("load_inertia"));
    hi = std::max(hi, p.at("load_inertia"));
    umean += p.at("load_inertia");
  }
  const double n = spec.samples;
  mean /= n;
  const Eigen::Matrix2d cov = second / n - mean * mean.transpose();
  // Standard errors: sd / sqrt(n) for the means, ~sd^2 sqrt(2 / n) for the (co)variances.
  EXPECT_NEAR(mean(0), 4.0, 4 * 0.2 / std::sqrt(n));
  EXPECT_NEAR(mean(1), 0.02, 4 * 1e-3 / std::sqrt(n));
  EXPECT_NEAR(cov(0, 0), 0.04, 4 * 0.04 * std::sqrt(2 / n));
  EXPECT_NEAR(cov(1, 1), 1e-6, 4 * 1e-6 * std::sqrt(2 / n));
  EXPECT_NEAR(cov(0, 1), 1e-4, 4 * 0.2 * 1e-3 * std::sqrt(2 / n));
  EXPECT_GE(lo, 1.0);
  EXPECT_LT(hi, 3.0);
  EXPECT_NEAR(umean / n, 2.0, 4 * (2.0 / std::sqrt(12.0)) / std::sqrt(n));
}

TEST(MonteCarlo, CovarianceFileErrorsNameTheKey) {
  auto error_of = [](const std::string& text) {
    try {
      (void)load_parameter_covariance(write("bad.yaml", text));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error_of("parameters: [a, b]\nmean: [1, 2]\ncovariance: [1, 0, 1]\n"),
              HasSubstr("covariance: must have 4 elements (got 3)"));
  EXPECT_THAT(error_of("parameters: [a, b]\nmean: [1, 2]\ncovariance: [1, 0.5, 0, 1]\n"),
              HasSubstr("covariance: must be symmetric"));
  EXPECT_THAT(error_of("parameters: [a, b]\nmean: [1, 2]\ncovariance: [1, 2, 2, 1]\n"),
              HasSubstr("covariance: must be positive semi-definite"));
  EXPECT_THAT(error_of("parameters: [a, a]\nmean: [1, 2]\ncovariance: [1, 0, 0, 1]\n"),
              HasSubstr("names a parameter twice"));
  EXPECT_THAT(error_of("parameters: [a]\nmean: [1]\ncovariance: [1]\nsigma: 2\n"), HasSubstr("sigma: unknown key"));
}

TEST(MonteCarlo, CovarianceTextIsCheckedAsTheFileIsNamingTheGivenName) {
  const std::string good = "parameters: [a, b]\nmean: [1, 2]\ncovariance: [1, 0.5, 0.5, 1]\n";
  const ParameterCovariance c = parse_parameter_covariance(good, "cov.yaml");
  const ParameterCovariance f = load_parameter_covariance(write("good.yaml", good));
  EXPECT_EQ(c.names, f.names);
  EXPECT_EQ(c.mean, f.mean);
  EXPECT_EQ(c.covariance, f.covariance);
  EXPECT_THAT([] { (void)parse_parameter_covariance("parameters: [a, b]\nmean: [1, 2]\ncovariance: [1, 2, 2, 1]\n", "to_write.yaml"); },
              ::testing::ThrowsMessage<model::config::ConfigError>(
                  HasSubstr("to_write.yaml: covariance: must be positive semi-definite")));
}

TEST(MonteCarlo, MergeRejectsMissingAndForeignShards) {
  const MonteCarloSpec spec = gain_spec(10);
  const MonteCarloRun a = run_monte_carlo(spec, {}, third_order, {0, 2}, 1);
  EXPECT_THAT([&] { (void)merge_runs({a}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("samples missing (a shard not given?): 5, 6, 7, 8, 9")));
  EXPECT_THAT([&] { (void)merge_runs({a, a}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("more than once: 0, 1, 2, 3, 4")));
  MonteCarloSpec other = spec;
  other.seed = 7;
  const MonteCarloRun b = run_monte_carlo(other, {}, third_order, {1, 2}, 1);
  EXPECT_THAT([&] { (void)merge_runs({a, b}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("different sweep")));
}

TEST(MonteCarlo, ShardParsingAndRanges) {
  EXPECT_EQ(parse_shard("2/5").index, 2);
  EXPECT_EQ(parse_shard("2/5").count, 5);
  for (const char* bad : {"5/5", "-1/3", "1", "a/b", "1/0", "1/3x"})
    EXPECT_THAT([&] { (void)parse_shard(bad); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("expected k/N"))) << bad;
  // 10 samples in 3 shards: [0, 3), [3, 6), [6, 10).
  EXPECT_EQ(shard_range(10, {0, 3}), std::make_pair(0, 3));
  EXPECT_EQ(shard_range(10, {1, 3}), std::make_pair(3, 6));
  EXPECT_EQ(shard_range(10, {2, 3}), std::make_pair(6, 10));
}

TEST(MonteCarlo, EvaluationErrorsCountAsFailures) {
  MonteCarloSpec spec = gain_spec(4);
  const MonteCarloRun run = run_monte_carlo(
      spec, {}, [](const ParameterSample&) -> std::map<std::string, double> { throw std::invalid_argument("bad R"); },
      {}, 2);
  const MonteCarloSummary s = summarise(run);
  EXPECT_EQ(s.errors, 4);
  EXPECT_EQ(s.passed, 0);
  EXPECT_EQ(run.results[2].error, "bad R");
}

}  // namespace
}  // namespace saccade::verification
