// Tests of the `saccade verify` configs this library reads itself (lti) and of the loader's
// config errors.
// The kinds built from system definitions are tested in tests/systems/*_verification_test.cpp.
#include "verification/verify_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "model/plants/dc_motor.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::verification {
namespace {

using ::testing::HasSubstr;

std::string write(const std::string& name, const std::string& text) {
  const auto dir = saccade::test_support::scratch_root() / "saccade_verify_config_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string lti_config(const std::string& extra) { return "system: lti\nnum: [1]\nden: [1, 3, 2, 0]\ndt: 0\n" + extra; }

TEST(VerifyConfig, ErrorsNameTheFileAndKey) {
  auto error_of = [](const std::string& text) {
    try {
      (void)load_verify_config(write("bad.yaml", text));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error_of("num: [1]\nden: [1, 0]\ndt: 0\n"), HasSubstr("system: is missing (lti; a bare LOOP.yaml is read by `saccade verify lti`)"));
  EXPECT_THAT(error_of("system: rocket\n"), HasSubstr("system: must be one of lti, got 'rocket'"));
  EXPECT_THAT(error_of(lti_config("monte_carlo:\n  samples: 4\n  parameters:\n    mass: {distribution: uniform, min: 1, max: 2}\n")),
              HasSubstr("monte_carlo.parameters.mass: this is not a parameter of system 'lti'"));
  EXPECT_THAT(error_of(lti_config("monte_carlo:\n  samples: 4\n  parameters:\n    gain: {distribution: beta, min: 1, max: 2}\n")),
              HasSubstr("monte_carlo.parameters.gain.distribution: must be 'uniform' or 'normal'"));
  EXPECT_THAT(error_of(lti_config("spek:\n  stable: \"== 1\"\n")), HasSubstr("bad.yaml: spek: unknown key"));
  EXPECT_THAT(error_of("system: lti\nnum: [1]\nden: [1, 0]\ndt: 0\nmonte_carlo:\n  samples: 3\n  parameters:\n    "
                       "gain: {distribution: uniform, min: 2, max: 1}\n"),
              HasSubstr("monte_carlo.parameters.gain.max: must be finite and > min"));
}

TEST(VerifyConfig, LtiGainSampleScalesTheLoop) {
  const VerifyConfig c =
      load_verify_config(write("lti.yaml", "system: lti\nnum: [1]\nden: [1, 3, 2, 0]\ndt: 0\n"));
  // K/(s(s+1)(s+2)) has gain margin 6/K.
  EXPECT_NEAR(c.system->evaluate({{"gain", 2.0}}).metrics.at("gain_margin"), 3.0, 1e-9);
  EXPECT_THAT([&] { (void)c.system->evaluate({{"mass", 2.0}}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("'mass' is not a parameter")));
}

TEST(VerifyConfig, CovarianceFileIsFoundNextToTheConfig) {
  write("gain_cov.yaml", "parameters: [gain]\nmean: [2.0]\ncovariance: [0.01]\n");
  const VerifyConfig c = load_verify_config(
      write("cov_sweep.yaml", "system: lti\nnum: [1]\nden: [1, 3, 2, 0]\ndt: 0\n"
                              "monte_carlo:\n  samples: 5\n  covariance: gain_cov.yaml\n"));
  const MonteCarloRun run = run_config_monte_carlo(c, {}, 1, 3);
  ASSERT_EQ(run.results.size(), 3u);  // --samples overrides the config's 5
  EXPECT_EQ(run.parameters, std::vector<std::string>{"gain"});
  for (const SampleResult& r : run.results) {
    const double k = r.parameters.at("gain");
    EXPECT_NEAR(r.metrics.at("gain_margin"), 6.0 / k, 1e-8 * 6.0 / k);  // K/(s(s+1)(s+2))
  }
}

}  // namespace
}  // namespace saccade::verification

namespace saccade::verification {
namespace {

// `inertia` is the identification's total J = N^2 J_m + J_L: the RSF-5A axis file's
// 9.16e-4 kg m^2 (N = 50, J_m = 1e-7: N^2 J_m = 2.5e-4) is J_L = 6.66e-4 on a bare axis and,
// with the 4.66e-4 kg m^2 head a platform adds itself, J_L = 2.0e-4 (configs/plants/rsf5a_axis.yaml).
TEST(VerifyConfig, SampledTotalInertiaSetsTheLoadInertiaNetOfRotorAndPlant) {
  const model::plants::DcMotorParams nominal;
  EXPECT_NEAR(with_motor_parameters(nominal, {{"inertia", 9.16e-4}}).load_inertia, 6.66e-4, 1e-12);
  EXPECT_NEAR(with_motor_parameters(nominal, {{"inertia", 9.16e-4}}, 4.66e-4).load_inertia, 2.0e-4, 1e-12);
  // A sampled gear ratio counts: N = 40 leaves N^2 J_m = 1.6e-4.
  EXPECT_NEAR(with_motor_parameters(nominal, {{"inertia", 9.16e-4}, {"gear_ratio", 40.0}}).load_inertia, 7.56e-4, 1e-12);
  EXPECT_THAT([&] { (void)with_motor_parameters(nominal, {{"inertia", 6.0e-4}}, 4.66e-4); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not above")));
  EXPECT_THAT([&] { (void)with_motor_parameters(nominal, {{"inertia", 9.16e-4}, {"load_inertia", 1e-4}}); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("give one")));
  const auto names = motor_parameter_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "inertia"), names.end());
}

}  // namespace
}  // namespace saccade::verification
