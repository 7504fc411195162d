// Motor identification round trips on logs simulated by the DcMotorAxis block with encoder
// quantisation and current noise (fixed seeds). The truth is what the synthetic log was made
// from; which parameters a log can determine follows from the model's symmetries
// (docs/motor-identification.md, "What each log determines"), not from running the estimator.
// Logs are short and sampled at 1 kHz to keep the file fast (the replay restarts CVODES at
// every sample).
#include "identification/motor/identify_motor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "identification/motor/excitation_log.hpp"
#include "identification/motor/input_design.hpp"
#include "tests/identification/motor/motor_test_logs.hpp"

namespace saccade::identification::motor {
namespace {

using ::testing::HasSubstr;

model::plants::DcMotorParams truth() { return model::plants::DcMotorParams{}; }  // the RSF-5A class defaults

/// The initial guess: every estimated parameter 20-50 % off the truth, the fixed fields exact.
model::plants::DcMotorParams initial_guess() {
  auto p = truth();
  p.load_inertia = 1.3 * p.total_inertia() - p.gear_ratio * p.gear_ratio * p.rotor_inertia;
  p.viscous_friction *= 0.7;
  p.coulomb_friction *= 1.25;
  p.torque_constant *= 0.8;
  p.resistance *= 1.2;
  p.inductance *= 1.5;
  return p;
}

/// Steps between steady speeds (each level held 50 ms, 14 mechanical time constants), which
/// separate viscous from Coulomb friction and fix the speed per volt, then a log chirp
/// 2 -> 150 Hz at 2 V for the dynamics. Every jump is <= 2.5 V, so |i| <= 2.5 V / R = 0.63 A
/// stays below the 1 A current limit.
InputSignal excitation(double dt, double duration) {
  InputDesign steps;
  steps.kind = InputKind::kMultiStep;
  steps.levels = {1.5, 3.0, 0.5, -1.5, -3.0, -0.5, 1.0};
  steps.hold_time = 0.05;
  InputSignal s = design_input(steps, dt);
  InputDesign chirp;
  chirp.kind = InputKind::kChirp;
  chirp.sweep = ChirpSweep::kLog;
  chirp.amplitude = 2.0;
  chirp.f0 = 2.0;
  chirp.f1 = 150.0;
  chirp.duration = duration - s.duration();
  const auto c = design_input(chirp, dt);
  for (double v : c.values) s.values.push_back(1.0 + v);
  return s;
}

std::string describe(const MotorIdentificationResult& r) {
  std::string out;
  for (const auto& e : r.estimates) {
    out += std::string(parameter_name(e.parameter)) + " = " + std::to_string(e.estimate) + " +- " + std::to_string(e.std) + "\n";
  }
  for (const auto& w : r.warnings) out += "warning: " + w + "\n";
  out += "solver: " + r.solver.termination + " iterations " + std::to_string(r.solver.iterations) + "\n";
  return out;
}

using test_logs::kAngleNoise;
using test_logs::kCurrentNoise;
using test_logs::sensors;

double relative_error(double estimate, double true_value) { return std::abs(estimate / true_value - 1.0); }

const std::vector<MotorParameter> kAllButInductance = {MotorParameter::kInertia, MotorParameter::kViscousFriction,
                                                       MotorParameter::kCoulombFriction, MotorParameter::kTorqueConstant,
                                                       MotorParameter::kResistance};

bool warned_about(const MotorIdentificationResult& r, const std::string& parameter) {
  for (const auto& w : r.warnings) {
    if (w.find("parameter '" + parameter + "' is not identifiable") != std::string::npos) return true;
  }
  return false;
}

// With the current logged at 1 kHz, J, b, tau_c, K and R are determined (the current fixes the
// scale the angle alone leaves open); L is fixed here because its 75 us transient has died out
// (e^-13) by the next 1 ms sample (see InductanceIsFlagged...).
TEST(IdentifyMotor, VoltageAngleAndCurrentDetermineTheParametersWithinTwoPercent) {
  const auto record = simulate_excitation(truth(), excitation(1e-3, 0.5), sensors(true), {}, 7);
  MotorIdentificationRequest request{record.measured, initial_guess(), {}};
  request.options.free = kAllButInductance;
  request.initial.inductance = truth().inductance;
  const auto r = identify_motor(request);
  ASSERT_EQ(r.estimates.size(), 5U);
  for (const auto& e : r.estimates) {
    EXPECT_TRUE(e.identifiable) << parameter_name(e.parameter);
    EXPECT_LT(relative_error(e.estimate, parameter_value(truth(), e.parameter)), 0.02) << parameter_name(e.parameter) << "\n" << describe(r);
  }
  EXPECT_TRUE(r.covariance_available);
  for (const auto& w : r.warnings) {
    EXPECT_THAT(w, ::testing::Not(HasSubstr("not identifiable"))) << w;
  }
  // Estimated noise: the encoder's q / sqrt(12) and the 2 mA current noise, within 20 %.
  ASSERT_EQ(r.channels.size(), 2U);
  EXPECT_NEAR(r.channels[0].noise_std, kAngleNoise, 0.2 * kAngleNoise);
  EXPECT_NEAR(r.channels[1].noise_std, kCurrentNoise, 0.2 * kCurrentNoise);
  // The written parameters are the estimates plus the fixed fields.
  EXPECT_EQ(r.params.gear_ratio, truth().gear_ratio);
  EXPECT_EQ(r.params.rotor_inertia, truth().rotor_inertia);
  EXPECT_NEAR(r.params.total_inertia(), r.estimates[0].estimate, 1e-15);
}

// The same kind of log with L free: at 1 kHz the current still carries the electrical lag, so
// L is estimated, less precisely than the rest; the truth lies within 3 reported standard
// deviations of the estimate.
TEST(IdentifyMotor, InductanceFromAOneKilohertzLogComesWithAnHonestUncertainty) {
  const auto record = simulate_excitation(truth(), excitation(1e-3, 0.45), sensors(true), {}, 8);
  auto guess = truth();  // the fixed friction and torque constant exact, the free three off
  guess.load_inertia *= 1.3;
  guess.resistance *= 1.2;
  guess.inductance *= 1.5;
  MotorIdentificationRequest request{record.measured, guess, {}};
  request.options.free = {MotorParameter::kInertia, MotorParameter::kResistance, MotorParameter::kInductance};
  request.options.angle_noise_std = kAngleNoise;
  request.options.current_noise_std = kCurrentNoise;
  const auto r = identify_motor(request);
  ASSERT_EQ(r.estimates.size(), 3U);
  EXPECT_LT(relative_error(r.estimates[0].estimate, truth().total_inertia()), 0.02) << describe(r);
  EXPECT_LT(relative_error(r.estimates[1].estimate, truth().resistance), 0.02) << describe(r);
  EXPECT_LT(std::abs(r.estimates[2].estimate - truth().inductance), 3.0 * r.estimates[2].std) << describe(r);
}

// Voltage and angle only: the angle sees N K/(L J), b/J + R/L, (R b + N^2 K^2)/(L J) and
// tau_c/J, four combinations of six parameters, so the Jacobian has an (at least)
// two-dimensional null space (one direction is J, b, tau_c up by c and R, L down by c) and every parameter is flagged.
TEST(IdentifyMotor, WithoutCurrentTheRankDeficiencyIsFoundAndEveryParameterFlagged) {
  const auto record = simulate_excitation(truth(), excitation(1e-3, 0.45), sensors(false), {}, 9);
  MotorIdentificationRequest request{record.measured, initial_guess(), {}};
  request.options.angle_noise_std = kAngleNoise;
  const auto r = identify_motor(request);
  for (const char* name : {"inertia", "viscous_friction", "coulomb_friction", "torque_constant", "resistance", "inductance"}) {
    EXPECT_TRUE(warned_about(r, name)) << name << "\n" << describe(r);
  }
  int null_directions = 0;
  for (const auto& w : r.warnings) null_directions += w.find("rank deficient: the direction") != std::string::npos;
  // At least two (a third opens where the fit drives L towards 0, where L/R stops showing).
  EXPECT_GE(null_directions, 2) << describe(r);
  EXPECT_THAT(describe(r), HasSubstr("log the current"));
}

// Over 20 seeds the reported standard deviations match the spread of the estimates (reduced
// problem: J and R free from a 0.15 s log of the chirp alone; same code path).
TEST(IdentifyMotor, ReportedStandardDeviationsMatchTheSpreadOverTwentySeeds) {
  const auto input = test_logs::short_chirp();
  const std::vector<MotorParameter> free = {MotorParameter::kInertia, MotorParameter::kResistance};
  std::vector<std::vector<double>> estimates(free.size());
  std::vector<double> reported(free.size(), 0.0);
  const int seeds = 20;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto record = simulate_excitation(truth(), input, sensors(true), {}, 100 + static_cast<std::uint64_t>(seed));
    auto guess = truth();
    guess.load_inertia *= 1.2;
    guess.resistance *= 0.85;
    MotorIdentificationRequest request{record.measured, guess, {}};
    request.options.free = free;
    request.options.angle_noise_std = kAngleNoise;
    request.options.current_noise_std = kCurrentNoise;
    const auto r = identify_motor(request);
    for (size_t j = 0; j < free.size(); ++j) {
      estimates[j].push_back(r.estimates[j].estimate);
      reported[j] += r.estimates[j].std / seeds;
    }
  }
  for (size_t j = 0; j < free.size(); ++j) {
    double mean = 0.0, var = 0.0;
    for (double e : estimates[j]) mean += e / seeds;
    for (double e : estimates[j]) var += (e - mean) * (e - mean) / (seeds - 1);
    const double observed = std::sqrt(var);
    EXPECT_GT(reported[j], 0.5 * observed) << parameter_name(free[j]);
    EXPECT_LT(reported[j], 2.0 * observed) << parameter_name(free[j]);
    RecordProperty(std::string(parameter_name(free[j])) + "_reported_over_observed", std::to_string(reported[j] / observed));
  }
}

TEST(IdentifyMotor, RejectsAnEmptyFreeSet) {
  const auto record = simulate_excitation(truth(), excitation(1e-3, 0.4), sensors(true), {}, 1);
  MotorIdentificationRequest request{record.measured, truth(), {}};
  request.options.free = std::vector<MotorParameter>{};
  EXPECT_THAT([&] { (void)identify_motor(request); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no free parameter")));
}

}  // namespace
}  // namespace saccade::identification::motor
