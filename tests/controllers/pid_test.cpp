// Tests of the discrete PID: each anti-windup mode against sequences computed by hand from the
// difference equations in pid.hpp, velocity form against position form, the derivative filter
// against its closed form, the block's topology and sample-and-hold output, and bad parameters.
#include "controllers/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "model/diagram_builder.hpp"
#include "model/recorder.hpp"
#include "model/simulator.hpp"
#include "tests/support/one_step_check.hpp"

namespace saccade::controllers {
namespace {

// The saturation scenario of the hand sequences: T = 0.1 s, K_p = 0.5, K_i = 2 (so
// dI = K_i T e = 0.2 e), no D, limits [-1, 1]; error +1 for four samples, then -0.5.
PidParams saturation_case(AntiWindup mode) {
  PidParams p;
  p.period = 0.1;
  p.kp = 0.5;
  p.ki = 2.0;
  p.output_min = -1.0;
  p.output_max = 1.0;
  p.anti_windup = mode;
  p.tracking_time = 0.1;  // a = T / T_t = 1
  return p;
}
const std::vector<double> kErrors = {1.0, 1.0, 1.0, 1.0, -0.5, -0.5, -0.5};

std::vector<double> run(const PidParams& p, const std::vector<double>& errors) {
  std::vector<double> u;
  PidState s;
  for (double e : errors) {
    const PidStep step = pid_step(p, s, e, 0.0);  // r = e, y = 0
    u.push_back(step.output);
    s = step.next;
  }
  return u;
}

void expect_sequence(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-12) << "k = " << k;
}

// none:  I = 0.2, 0.4, 0.6, 0.8, 0.7, 0.6, 0.5;  v = P + I with P = 0.5 e
//        v = 0.7, 0.9, 1.1, 1.3, -0.25 + 0.7, -0.25 + 0.6, -0.25 + 0.5
TEST(PidStep, NoAntiWindupWindsUp) {
  expect_sequence(run(saturation_case(AntiWindup::kNone), kErrors), {0.7, 0.9, 1.0, 1.0, 0.45, 0.35, 0.25});
}

// clamping: k = 2: v_free = 0.5 + 0.4 + 0.2 = 1.1 > 1 with dI > 0 -> integrate only the
//           headroom 1 - (0.5 + 0.4) = 0.1: I = 0.5, u = 1.0
//           k = 3: v_free = 0.5 + 0.5 + 0.2 = 1.2, headroom 0 -> I = 0.5, u = 1.0
//           k = 4..6: I = 0.4, 0.3, 0.2; u = -0.25 + I = 0.15, 0.05, -0.05
TEST(PidStep, ClampingStopsIntegrationAtTheLimit) {
  expect_sequence(run(saturation_case(AntiWindup::kClamping), kErrors), {0.7, 0.9, 1.0, 1.0, 0.15, 0.05, -0.05});
}

// back_calculation, a = 1 so a/(1+a) = 1/2:
//   k = 2: v_free = 1.1 -> dI = 0.2 - 0.5 * 0.1 = 0.15, I = 0.55 (v = 1.05), u = 1
//   k = 3: v_free = 0.5 + 0.55 + 0.2 = 1.25 -> dI = 0.2 - 0.5 * 0.25 = 0.075, I = 0.625, u = 1
//   k = 4..6: I = 0.525, 0.425, 0.325; u = -0.25 + I = 0.275, 0.175, 0.075
TEST(PidStep, BackCalculationTracksTheLimit) {
  expect_sequence(run(saturation_case(AntiWindup::kBackCalculation), kErrors),
                  {0.7, 0.9, 1.0, 1.0, 0.275, 0.175, 0.075});
}

TEST(PidStep, BackCalculationUnsaturatedValueHalvesTheExcess) {
  // v_k - u_max = (v_free - u_max) / (1 + a) at k = 2: (1.1 - 1) / 2 = 0.05.
  const PidParams p = saturation_case(AntiWindup::kBackCalculation);
  PidState s;
  for (int k = 0; k < 2; ++k) s = pid_step(p, s, 1.0, 0.0).next;
  EXPECT_NEAR(pid_step(p, s, 1.0, 0.0).unsaturated, 1.05, 1e-12);
}

TEST(PidStep, ClampingNeverUnwindsWhenProportionalAloneSaturates) {
  PidParams p = saturation_case(AntiWindup::kClamping);
  PidState s;
  s.integral = 0.3;
  s.primed = true;
  // e = 3: P = 1.5 already beyond the limit; headroom 1 - (1.5 + 0.3) < 0 -> dI = 0, I stays 0.3.
  const PidStep step = pid_step(p, s, 3.0, 0.0);
  EXPECT_EQ(step.next.integral, 0.3);
  EXPECT_EQ(step.output, 1.0);
}

// A deterministic test signal: reference steps and a measurement that wanders.
struct Signal {
  std::vector<double> r, y;
};
Signal test_signal(int n) {
  Signal s;
  for (int k = 0; k < n; ++k) {
    s.r.push_back(k < 5 ? 0.0 : (k < 20 ? 1.0 : -0.5));
    s.y.push_back(0.3 * std::sin(0.37 * k) + 0.01 * k);
  }
  return s;
}

std::vector<double> run_signal(const PidParams& p, const Signal& sig) {
  std::vector<double> u;
  PidState s;
  for (size_t k = 0; k < sig.r.size(); ++k) {
    const PidStep step = pid_step(p, s, sig.r[k], sig.y[k]);
    u.push_back(step.output);
    s = step.next;
  }
  return u;
}

TEST(PidStep, VelocityFormEqualsPositionFormWhileUnsaturated) {
  PidParams p;
  p.period = 0.01;
  p.kp = 2.0;
  p.ki = 5.0;
  p.kd = 0.05;
  p.derivative_filter_time = 0.02;
  p.output_min = -100.0;  // never reached by this signal
  p.output_max = 100.0;
  const Signal sig = test_signal(40);
  for (DerivativeInput d : {DerivativeInput::kError, DerivativeInput::kMeasurement}) {
    p.derivative_input = d;
    p.form = PidForm::kPosition;
    const auto position = run_signal(p, sig);
    p.form = PidForm::kVelocity;
    const auto velocity = run_signal(p, sig);
    for (size_t k = 0; k < position.size(); ++k) {
      ASSERT_LT(std::abs(position[k]), 100.0);
      EXPECT_NEAR(velocity[k], position[k], 1e-12) << "k = " << k;
    }
  }
}

TEST(PidStep, VelocityFormKeepsTheSaturationSequences) {
  // Documented in pid.hpp: the velocity form stores c_{k-1}, so it reproduces the hand
  // sequences of every mode.
  for (AntiWindup mode : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    PidParams p = saturation_case(mode);
    const auto position = run(p, kErrors);
    p.form = PidForm::kVelocity;
    expect_sequence(run(p, kErrors), position);
  }
}

// Derivative filter, backward Euler: D_k = (T_f D_{k-1} + K_d (e_k - e_{k-1})) / (T_f + T).
// For a unit error step at k = 1 (e_0 = 0): D_1 = K_d / (T_f + T), D_k = D_1 q^{k-1},
// q = T_f / (T_f + T). With K_d = 1, T_f = 0.05, T = 0.01: D_1 = 16.6667, q = 5/6. Its area
// sum_k D_k T = K_d T / (T_f + T) / (1 - q) = K_d, the area of K_d times the impulse de/dt.
TEST(PidStep, DerivativeFilterStepResponseMatchesClosedForm) {
  PidParams p;
  p.period = 0.01;
  p.kp = 0.0;
  p.kd = 1.0;
  p.derivative_filter_time = 0.05;
  PidState s;
  s = pid_step(p, s, 0.0, 0.0).next;  // k = 0, e = 0
  double area = 0.0;
  for (int k = 1; k <= 400; ++k) {
    const PidStep step = pid_step(p, s, 1.0, 0.0);
    EXPECT_NEAR(step.output, (1.0 / 0.06) * std::pow(5.0 / 6.0, k - 1), 1e-10) << "k = " << k;
    area += step.output * 0.01;
    s = step.next;
  }
  EXPECT_NEAR(area, 1.0, 1e-12);
}

TEST(PidStep, UnfilteredDerivativeIsABackwardDifference) {
  PidParams p;
  p.period = 0.01;
  p.kp = 0.0;
  p.kd = 0.2;
  PidState s = pid_step(p, PidState{}, 0.0, 0.0).next;
  const PidStep a = pid_step(p, s, 0.5, 0.0);  // K_d (0.5 - 0) / T = 10
  EXPECT_NEAR(a.output, 10.0, 1e-12);
  EXPECT_NEAR(pid_step(p, a.next, 0.5, 0.0).output, 0.0, 1e-12);
}

TEST(PidStep, FirstStepAndMeasurementDerivativeHaveNoKick) {
  PidParams p;
  p.period = 0.01;
  p.kp = 0.0;
  p.kd = 1.0;
  // Primed from the first sample: a nonzero error at k = 0 gives no derivative.
  EXPECT_EQ(pid_step(p, PidState{}, 1.0, 0.0).output, 0.0);
  // Derivative on the measurement: a reference step gives none, a measurement step does.
  p.derivative_input = DerivativeInput::kMeasurement;
  PidState s = pid_step(p, PidState{}, 0.0, 0.0).next;
  EXPECT_EQ(pid_step(p, s, 1.0, 0.0).output, 0.0);
  EXPECT_NEAR(pid_step(p, s, 0.0, 0.1).output, -0.1 / 0.01, 1e-12);  // -K_d (y_k - y_{k-1}) / T
}

TEST(PidStep, AdditiveTermIsInsideTheLimit) {
  PidParams p = saturation_case(AntiWindup::kClamping);
  // e = 1, w = 0.6: v_free = 0.5 + 0.2 + 0.6 = 1.3; headroom 1 - 1.1 < 0 -> dI = 0, u = 1.
  const PidStep step = pid_step(p, PidState{}, 1.0, 0.0, 0.6);
  EXPECT_EQ(step.output, 1.0);
  EXPECT_EQ(step.next.integral, 0.0);
}

// ---- block ------------------------------------------------------------------------------

TEST(PidBlock, PortsPeriodAndFeedthrough) {
  PidParams p;
  p.period = 0.002;
  p.input_unit = "rad";
  p.output_unit = "V";
  const PidBlock b(p, 0.001);
  ASSERT_EQ(b.num_inputs(), 2);
  ASSERT_EQ(b.num_outputs(), 1);
  EXPECT_EQ(b.input_ports()[0].name, "reference");
  EXPECT_EQ(b.input_ports()[1].name, "measurement");
  EXPECT_EQ(b.output_ports()[0].name, "command");
  EXPECT_EQ(b.input_ports()[0].unit, "rad");
  EXPECT_EQ(b.input_ports()[1].unit, "rad");
  EXPECT_EQ(b.output_ports()[0].unit, "V");
  EXPECT_EQ(b.input_ports()[0].size, 1);
  EXPECT_EQ(b.output_ports()[0].size, 1);
  EXPECT_EQ(b.num_discrete_states(), PidState::kSize);
  EXPECT_EQ(b.num_continuous_states(), 0);
  ASSERT_TRUE(b.period().has_value());
  EXPECT_EQ(b.period()->T, 0.002);
  EXPECT_EQ(b.period()->offset, 0.001);
  EXPECT_TRUE(b.direct_feedthrough(0, 0));
  EXPECT_TRUE(b.direct_feedthrough(1, 0));
}

// Sample and hold: with K_p = 0, K_i = 1, T = 0.1 and e = 1 the command at t_k is
// u_k = K_i T (k + 1) (the backward-Euler integral includes e_k), held until t_{k+1}. A monitor
// every 0.05 s sees 0.1, 0.1, 0.2, 0.2, 0.3, ...
TEST(PidBlock, CommandIsSampledAndHeld) {
  PidParams p;
  p.period = 0.1;
  p.kp = 0.0;
  p.ki = 1.0;
  model::DiagramBuilder builder;
  builder.add<PidBlock>("pid", p);
  builder.export_input("r", "pid.reference");
  builder.export_input("y", "pid.measurement");
  const auto diagram = builder.build();
  model::Simulator sim(diagram);
  sim.context().exported_input(diagram->exported_input_index("r")).vector << 1.0;
  sim.context().exported_input(diagram->exported_input_index("y")).vector << 0.0;
  model::Recorder rec(sim, model::Period{0.05, 0.0}, {"pid.command"});
  sim.advance_to(0.5 + 1e-9);
  const auto& u = rec.column("pid.command");
  ASSERT_EQ(u.size(), 11u);
  for (size_t n = 0; n < u.size(); ++n) {
    EXPECT_NEAR(u[n], 0.1 * static_cast<double>(n / 2 + 1), 1e-12) << "t = " << rec.times()[n];
  }
  EXPECT_EQ(sim.update_count(diagram->block_index("pid")), 6);
}

std::string rejection(const PidParams& p) {
  try {
    PidBlock b(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PidBlock, BadParametersNameTheField) {
  PidParams p;
  p.period = 0.0;
  EXPECT_NE(rejection(p).find("PidParams.period"), std::string::npos);
  p = {};
  p.kp = -1.0;
  EXPECT_NE(rejection(p).find("PidParams.kp"), std::string::npos);
  p = {};
  p.ki = std::nan("");
  EXPECT_NE(rejection(p).find("PidParams.ki"), std::string::npos);
  p = {};
  p.kd = -0.1;
  EXPECT_NE(rejection(p).find("PidParams.kd"), std::string::npos);
  p = {};
  p.derivative_filter_time = -1.0;
  EXPECT_NE(rejection(p).find("PidParams.derivative_filter_time"), std::string::npos);
  p = {};
  p.output_min = 1.0;
  p.output_max = 1.0;
  EXPECT_NE(rejection(p).find("PidParams.output_max"), std::string::npos);
  p = {};
  p.anti_windup = AntiWindup::kBackCalculation;
  EXPECT_NE(rejection(p).find("PidParams.tracking_time"), std::string::npos);
  p = {};
  p.input_unit = "";
  EXPECT_NE(rejection(p).find("PidParams.input_unit"), std::string::npos);
}

TEST(PidParams, YamlReadsModesAndNamesBadKeys) {
  const auto doc = model::config::ConfigDocument::load_string(
      "kp: 3\nki: 0.5\nanti_windup: back_calculation\ntracking_time: 0.01\nform: velocity\n"
      "derivative_input: measurement\noutput_min: -24\noutput_max: 24\n",
      "pid.yaml");
  const PidParams p = PidParams::from_yaml(doc.root());
  doc.check_all_used();
  EXPECT_EQ(p.kp, 3.0);
  EXPECT_EQ(p.anti_windup, AntiWindup::kBackCalculation);
  EXPECT_EQ(p.form, PidForm::kVelocity);
  EXPECT_EQ(p.derivative_input, DerivativeInput::kMeasurement);
  EXPECT_EQ(p.output_max, 24.0);

  auto error = [](const std::string& text) -> std::string {
    try {
      const auto d = model::config::ConfigDocument::load_string(text, "pid.yaml");
      (void)PidParams::from_yaml(d.root());
      d.check_all_used();
    } catch (const model::config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("anti_windup: clamp\n").find("pid.yaml: anti_windup:"), std::string::npos);
  EXPECT_NE(error("anti_windup: back_calculation\n").find(": tracking_time: "), std::string::npos);
  EXPECT_NE(error("kp: high\n").find("pid.yaml: kp: must be a number"), std::string::npos);
  EXPECT_NE(error("kq: 1\n").find("pid.yaml: kq: unknown key"), std::string::npos);
}

// The block's single step gives what output() then update() give: the saturation case's errors,
// anti-windup included.
TEST(PidBlock, OneStepEqualsOutputThenUpdate) {
  const PidBlock block(saturation_case(AntiWindup::kBackCalculation));
  std::vector<std::vector<Eigen::VectorXd>> inputs;
  for (double e : kErrors) inputs.push_back({Eigen::VectorXd::Constant(1, e), Eigen::VectorXd::Zero(1)});
  test_support::expect_one_step_equals_output_then_update(block, inputs, 0.1);
}

}  // namespace
}  // namespace saccade::controllers
