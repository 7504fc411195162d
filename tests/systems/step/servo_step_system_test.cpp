// The joint-servo step is one system (systems/step/servo_step_system.hpp): the controller's
// blocks and connections, listed here by hand from its definition (reference -> servo, the
// servo's angle fed by the boundary), are exactly the controller inside the diagram `saccade
// simulate` runs and the one `saccade run` runs, each with only its own boundary around it.
// And the two executors agree: the lockstep run's log.csv equals simulate's sample by sample.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <typeinfo>

#include "controllers/joint_servo.hpp"
#include "model/config/yaml_config.hpp"
#include "model/plants/dc_motor.hpp"
#include "model/primitives/sources.hpp"
#include "systems/runs/loop_run.hpp"
#include "systems/step/servo_step_system.hpp"
#include "systems/step/step_response.hpp"
#include "../runs/run_test_support.hpp"
#include "../support/system_definition_support.hpp"

namespace saccade::systems {
namespace {

const std::string kConfigs = std::string(SACCADE_SOURCE_DIR) + "/configs/";
constexpr double kAngleTolerance = 5e-8;  // rad; see LockstepRunMatchesSimulateSampleBySample

// The controller by hand: its blocks with their types, every input of each with its source
// (another controller block's output, or "boundary" for what the boundary must feed).
const std::vector<testing::HandBlock>& hand_controller() {
  static const std::vector<testing::HandBlock> blocks = {
      {"reference", typeid(model::StepSource), {}},
      {"servo", typeid(controllers::JointServo), {{"reference", "reference.y"}, {"angle", "boundary"}}},
  };
  return blocks;
}

step::ServoStepConfig pan_step() {
  const auto doc = model::config::ConfigDocument::load_file(kConfigs + "step/pan_step.yaml");
  return step::ServoStepConfig::from_yaml(doc.root());
}

TEST(ServoStepSystem, BothExecutorsRunExactlyTheHandListedController) {
  const step::ServoStepConfig c = pan_step();
  const auto sim = step::servo_step_simulation_diagram(c);
  EXPECT_EQ(testing::check_controller(*sim, hand_controller(), {"motor", "load"}),
            (std::map<std::string, std::string>{{"servo.angle", "motor.angle"}}));
  EXPECT_TRUE(typeid(sim->block(sim->block_index("motor"))) == typeid(model::plants::DcMotorAxis));
  // The run's diagram is the one its LoopRun hands the loop (and `saccade replay`).
  const auto run = load_loop_run(kConfigs + "run/pan_step_sim.yaml");
  const auto hw = run->diagram();
  EXPECT_EQ(testing::check_controller(*hw, hand_controller(), {"load"}),
            (std::map<std::string, std::string>{{"servo.angle", "exported:angle"}}));
  EXPECT_EQ(hw->num_continuous_states(), 0);
}

// simulate (Simulator, CVODE BDF rtol 1e-8 / atol 1e-10, recorded every 0.1 ms) against the
// lockstep run (FixedRateLoop at 500 Hz on the world's clock, the SimulatedMotorDevice
// integrating the same DcMotorAxis with the same settings on the nominal instants): same
// columns, and at every loop instant of the simulated 0.15 s (the step at 0.01 s and its
// settling) the same reference, and the same angle to kAngleTolerance = 5e-8 rad (and the
// command to the servo gain times that). Not 1e-9: the two integrate the same ODE with the same
// CVODE settings (BDF, rtol 1e-8, atol 1e-10) but not the same step sequence (the recorder's
// 0.1 ms instants are CVODE stop times the device does not have), so they agree to CVODE's
// error control, rtol x 0.17 rad = 1.7e-9 rad per step accumulated over the step's transient:
// measured 2.7e-8 rad (1.2e-8 rad with simulate recording every 2 ms), recorded below.
TEST(ServoStepSystem, LockstepRunMatchesSimulateSampleBySample) {
  const auto dir = testing::scratch_dir("servo_step_equivalence");
  const auto doc = model::config::ConfigDocument::load_file(kConfigs + "step/pan_step.yaml");
  std::filesystem::create_directories(dir / "A");
  std::filesystem::create_directories(dir / "B");
  make_step_response_experiment(doc.root())->run(dir / "A");
  load_loop_run(kConfigs + "run/pan_step_sim.yaml", hw::RunClock::kLockstep)->run(dir / "B", 0.15);
  const auto a = testing::read_csv_columns(dir / "A" / "log.csv");
  const auto b = testing::read_csv_columns(dir / "B" / "log.csv");
  for (const std::string& column : step::servo_step_log_columns()) {
    ASSERT_TRUE(a.count(column)) << column;
    ASSERT_TRUE(b.count(column)) << column;
  }
  const auto& ta = a.at("t");
  const auto& tb = b.at("t");
  ASSERT_EQ(tb.size(), 75u) << "0.15 s at 500 Hz";
  size_t j = 0, compared = 0;
  double worst_angle = 0.0;
  for (size_t k = 0; k < tb.size(); ++k) {
    while (j < ta.size() && ta[j] < tb[k] - 1e-7) ++j;
    ASSERT_LT(j, ta.size());
    ASSERT_NEAR(ta[j], tb[k], 1e-7);
    EXPECT_NEAR(a.at("reference.y")[j], b.at("reference.y")[k], 1e-12) << tb[k];
    EXPECT_NEAR(a.at("servo.voltage")[j], b.at("servo.voltage")[k], 5e-5) << tb[k];
    const double e = std::abs(a.at("motor.angle")[j] - b.at("motor.angle")[k]);
    worst_angle = std::max(worst_angle, e);
    EXPECT_LE(e, kAngleTolerance) << "t = " << tb[k];
    ++compared;
  }
  EXPECT_EQ(compared, 75u);
  RecordProperty("worst_angle_difference_rad", std::to_string(worst_angle));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saccade::systems
