// `saccade verify` of Oike et al.'s PTU velocity loop from the system's own blocks: the
// linearised loop against the paper's difference equations with the PTU's command delay
// integrated by hand, the shipped config's margins against its spec at every operating point
// and over the PTU's Monte Carlo, the small step against the nonlinear simulation, and config
// errors naming file and key.
#include "systems/oike2007/oike_verification.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "systems/verify_systems.hpp"
#include "tests/support/instrumented_build.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::systems::oike2007 {
namespace {

namespace v = verification;
using ::testing::HasSubstr;

std::string source_file(const std::string& rel) { return std::string(SACCADE_SOURCE_DIR) + "/" + rel; }

std::string write(const std::string& name, const std::string& text) {
  const auto dir = test_support::scratch_root() / "oike_verification_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string verify_config(const std::string& system_config) {
  return "system: oike2007\nsystem_config: " + system_config +
         "\noperating_points:\n  - {name: ahead, target_position_m: [0.0, 0.0, 4.0]}\n"
         "step_comparison: {target_offset_m: 0.01, duration_s: 2.0}\n";
}

TEST(OikeVerification, LinearisedLoopFollowsEquations14To18WithTheCommandDelay) {
  // The pendulum system with a zero exposure (no motion blur), so that the measurement is the
  // camera's pan at the frame instant: s_k = -theta_k for the target on the optical axis; the
  // gains of the verify config's `pid:` (not the system config's), K_p < 1 so that the P term
  // does not cancel the camera's rate exactly.
  const std::string text = read(source_file("configs/oike2007/pendulum.yaml"));
  const std::string system = write("pendulum_no_blur.yaml", replaced(text, "exposure: 0.0166667", "exposure: 0.0"));
  const auto config = load_system_verify_config(
      write("oike_hand.yaml", verify_config(system) + "pid: {pan: {kp: 0.9, ki: 0.3, kd: 0.05}, tilt: {kp: 0.9, ki: 0.3, kd: 0.05}}\n"));
  const v::VerifyOutcome o = config.system->evaluate({});
  const v::StateSpace& l = o.loop.rational();
  ASSERT_NEAR(l.dt(), 1.0 / 30.0, 1e-15);

  // By hand: the loop cut at the left unit's pan command w (held over a frame), read at the
  // command eq. (18) computes. The PTU velocity servo v' = (u_delayed - v) / tau, theta' = v
  // with the command delayed by d = 20 ms: in frame k it sees w_(k-1) for d, then w_k. v_cam is
  // the unit's mean rate between the exposures of frames k-1 and k (here the frame instants).
  const double T = 1.0 / 30.0, tau = 0.03, d = 0.02, kp = 0.9, ki = 0.3, kd = 0.05;
  auto piece = [&](double& theta, double& vel, double u, double dt) {  // exact over dt
    const double a = std::exp(-dt / tau);
    theta += u * dt + (vel - u) * tau * (1.0 - a);
    vel = u + (vel - u) * a;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(l.num_states());
  double theta = 0.0, vel = 0.0, w_prev = 0.0, s_prev = 0.0, v_obj_prev = 0.0, theta_prev = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double w = k == 0 ? 1.0 : 0.0;
    const double s = -theta;                        // the target's angle from the optical axis
    const double v_robj = k == 0 ? 0.0 : (s - s_prev) / T;  // eq. (15)
    const double v_cam = (theta - theta_prev) / T;  // the unit's mean rate over the frame
    const double v_obj = v_robj + v_cam;            // eq. (14)
    const double v_dx = s / T;                      // eq. (16)
    const double acc = k == 0 ? 0.0 : (v_obj - v_obj_prev) / T;  // eq. (17)
    const double command = kp * v_obj + ki * v_dx + kd * acc * T;  // eq. (18)
    const double h = (l.c() * x)(0) + l.d()(0, 0) * w;
    EXPECT_NEAR(h, -command, 1e-7) << "k = " << k;
    x = l.a() * x + l.b().col(0) * w;
    s_prev = s;
    v_obj_prev = v_obj;
    theta_prev = theta;
    piece(theta, vel, w_prev, d);
    piece(theta, vel, w, T - d);
    w_prev = w;
  }
}

TEST(OikeVerification, ShippedConfigMeetsTheMarginSpecAtEveryOperatingPoint) {
  // Issue 14: >= 6 dB gain margin and >= 45 deg phase margin at every operating point the
  // pendulum and head-walk experiments visit, the worst of them being the unprefixed metric.
  const auto config = load_system_verify_config(source_file("configs/verification/oike2007.yaml"));
  const v::Verification r = v::verify(config);
  EXPECT_TRUE(r.passed);
  EXPECT_TRUE(r.outcome.analysis.stable);
  const auto& m = r.outcome.metrics;
  EXPECT_GE(m.at("gain_margin_db"), 6.0);
  EXPECT_GE(m.at("phase_margin_deg"), 45.0);
  int points = 0;
  for (const char* name :
       {"pendulum_bottom", "pendulum_right", "pendulum_left", "head_start", "head_closest", "head_end"}) {
    const std::string p(name);
    EXPECT_GE(m.at(p + ".gain_margin_db"), 6.0) << p;
    EXPECT_GE(m.at(p + ".phase_margin_deg"), 45.0) << p;
    EXPECT_EQ(m.at(p + ".stable"), 1.0) << p;
    EXPECT_LE(m.at("gain_margin_db"), m.at(p + ".gain_margin_db")) << p;
    EXPECT_LE(m.at("phase_margin_deg"), m.at(p + ".phase_margin_deg")) << p;
    ++points;
  }
  EXPECT_EQ(points, 6);
  // The design rule of docs/oike2007.md: with v_cam the unit's mean rate between exposures the
  // P and D terms are feed-forward of the target's rate, so the margins are those of the I term
  // alone: K_i / (j w T) e^{-j w (T/2 + e/2 + L)} / (1 + j w tau), whose phase crossover
  // w (T/2 + e/2 + L) + atan(w tau) = pi/2 lies at 21.9 rad/s for T = 1/30 s, e = 1/60 s, L = 20 ms,
  // tau = 30 ms (solved by bisection below).
  const double T = 1.0 / 30.0, D = T / 2 + 1.0 / 120 + 0.02, tau = 0.03;
  double lo = 1.0, hi = 90.0;
  for (int i = 0; i < 100; ++i) {
    const double w = 0.5 * (lo + hi);
    (w * D + std::atan(w * tau) < M_PI / 2 ? lo : hi) = w;
  }
  EXPECT_NEAR(r.outcome.analysis.margins.phase_crossover_frequency, lo, 0.05 * lo);
}

TEST(OikeVerification, ShippedConfigMonteCarloOverThePtuCovariancePasses) {
  // The first 8 samples of the shipped sweep (the PTU's servo time constant and latency drawn
  // from configs/identification/oike_ptu_covariance.yaml, `saccade identify ptu`'s output); the
  // full 64 are in docs/oike2007.md. The instrumented build runs the same code on the first 2:
  // each sample there takes minutes, and more samples add no code path.
  const int samples = test_support::kInstrumentedBuild ? 2 : 8;
  const auto config = load_system_verify_config(source_file("configs/verification/oike2007.yaml"));
  ASSERT_TRUE(config.monte_carlo);
  ASSERT_TRUE(config.min_fraction_passing);
  const v::MonteCarloRun run = v::run_config_monte_carlo(config, {}, 2, samples);
  const v::MonteCarloSummary s = v::summarise(run);
  EXPECT_EQ(s.errors, 0);
  EXPECT_GE(s.fraction_passing, *config.min_fraction_passing);
  // The samples do differ: the PTU parameters move the phase crossover.
  std::set<double> latencies;
  for (const auto& r : run.results) latencies.insert(r.parameters.at("latency"));
  EXPECT_EQ(latencies.size(), static_cast<std::size_t>(samples));
}

TEST(OikeVerification, ShippedConfigSmallStepAgreesWithinFivePercent) {
  const auto config = load_system_verify_config(source_file("configs/verification/oike2007.yaml"));
  const v::VerifyOutcome o = config.system->evaluate({});
  ASSERT_TRUE(o.step_comparison);
  // 1 cm at 4 m seen from the left unit at x = -0.15 m: the pan step that re-aims it.
  // (The first operating point, pendulum_bottom, is 0.2 m below the cameras: aim_at's pan is the
  // same atan2 of x over z.)
  EXPECT_NEAR(o.step_comparison->amplitude, std::atan2(0.16, 4.0) - std::atan2(0.15, 4.0), 1e-12);
  EXPECT_EQ(o.step_comparison->samples, 91);  // 3 s at 30 Hz, both ends
  EXPECT_LT(o.step_comparison->max_abs_error_fraction, 0.05);
  EXPECT_TRUE(o.analysis.stable);
}

TEST(OikeVerification, BadConfigsNameFileAndKey) {
  const std::string bad = write("bad.yaml", "");
  auto error_of = [&](const std::string& text) {
    write("bad.yaml", text);
    try {
      (void)load_system_verify_config(bad);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string system = source_file("configs/oike2007/pendulum.yaml");
  EXPECT_THAT(error_of(replaced(verify_config(system), "[0.0, 0.0, 4.0]", "[0.0, 0.0, -1.0]")),
              HasSubstr(bad + ": operating_points[0].target_position_m: must be in front of both units"));
  EXPECT_THAT(error_of(replaced(verify_config(system), "name: ahead", "name: Ahead")),
              HasSubstr(bad + ": operating_points[0].name: must be a non-empty name"));
  EXPECT_THAT(error_of(replaced(verify_config(system), "  - {name: ahead, target_position_m: [0.0, 0.0, 4.0]}\n",
                                "  - {name: a, target_position_m: [0.0, 0.0, 4.0]}\n  - {name: a, target_position_m: [0.0, 0.0, 3.0]}\n")),
              HasSubstr(bad + ": operating_points[1].name: 'a' is given twice"));
  EXPECT_THAT(error_of(verify_config(system) + "loop_break: ptu_left.nothing\n"), HasSubstr(bad + ": loop_break"));
  EXPECT_THAT(error_of(replaced(verify_config(system), "duration_s: 2.0", "duration_s: 0.1")),
              HasSubstr(bad + ": step_comparison.duration_s: must exceed ten frames"));
  // The imperfect world has no linearisation (docs/imperfections.md).
  EXPECT_THAT(error_of(verify_config(source_file("configs/oike2007/pendulum_realistic.yaml"))),
              HasSubstr(bad + ": system_config: "));
  EXPECT_THAT(error_of(verify_config(source_file("configs/oike2007/pendulum_realistic.yaml"))),
              HasSubstr("world.imperfections cannot be verified"));
}

}  // namespace
}  // namespace saccade::systems::oike2007
