// Zhao et al.'s head is one system (systems/zhao2011/zhao2011_definition.hpp): the controller,
// listed here once by hand from the paper's flowchart (Zhao et al., Fig. 7: (1) hue extraction,
// (2) centroids, (3) borderline inspection and pair -> vision; (4) triangulation and (5) the
// well-focused camera -> stereo; (6) active vision control -> controller; plus the predictor
// and the halt/restart rule on the reference), is exactly the controller inside the diagram
// `saccade simulate configs/zhao2011/*.yaml` runs and the one `saccade run
// configs/hw/zhao2011*.yaml` runs, each with only its own boundary around it.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <typeinfo>

#include "controllers/joint_servo.hpp"
#include "controllers/target_loss_gate.hpp"
#include "controllers/weighted_centroid.hpp"
#include "estimation/target_kalman_filter.hpp"
#include "estimation/velocity_observer.hpp"
#include "estimation/zhao_stereo_block.hpp"
#include "estimation/zhao_vision_block.hpp"
#include "model/config/yaml_config.hpp"
#include "model/plants/pan_tilt_platform.hpp"
#include "model/scene/camera_render_block.hpp"
#include "systems/runs/loop_run.hpp"
#include "systems/zhao2011/zhao2011_definition.hpp"
#include "../support/system_definition_support.hpp"

namespace saccade::systems::zhao2011 {
namespace {

const std::string kConfigs = std::string(SACCADE_SOURCE_DIR) + "/configs/";

// By hand, from Fig. 7 and the blocks' port tables: every input of every controller block.
const std::vector<testing::HandBlock>& hand_controller() {
  static const std::vector<testing::HandBlock> blocks = {
      {"vision", typeid(estimation::ZhaoVisionBlock),
       {{"frame_1", "boundary"}, {"frame_2", "boundary"}, {"frame_3", "boundary"}, {"frame_4", "boundary"},
        {"angles", "boundary"}}},
      {"stereo", typeid(estimation::ZhaoStereoBlock),
       {{"centroids", "vision.centroids"}, {"pair", "vision.pair"}, {"frame_angles", "vision.frame_angles"}}},
      {"target_filter", typeid(estimation::TargetFilterBlock), {{"position", "stereo.position"}, {"valid", "stereo.valid"}}},
      {"controller", typeid(controllers::WeightedCentroidController),
       {{"centroids", "vision.centroids"},
        {"frame_angles", "vision.frame_angles"},
        {"angles", "boundary"},
        {"target", "target_filter.prediction"},
        {"target_valid", "target_filter.valid"},
        {"target_velocity", "target_filter.velocity"}}},
      {"lost_target", typeid(controllers::TargetLossGate),
       {{"command", "controller.reference"}, {"angles", "boundary"}, {"valid", "stereo.valid"}}},
  };
  return blocks;
}

Zhao2011Config shipped(const std::string& name) {
  const auto doc = model::config::ConfigDocument::load_file(kConfigs + "zhao2011/" + name);
  return parse_zhao2011_config(doc.root());
}

TEST(Zhao2011Definition, SimulateRunsExactlyTheHandListedControllerInItsSimulationBoundary) {
  for (const char* name : {"rotation.yaml", "back_and_forth.yaml"}) {
    const Zhao2011Config c = shipped(name);
    for (const bool prediction : {true, false}) {
      ControllerOptions o = controller_options(c);
      o.use_prediction = prediction;
      const SimulationDiagram sim = zhao2011_simulation_diagram(c, o);
      const model::Diagram& d = *sim.diagram;
      const auto sources = testing::check_controller(
          d, hand_controller(), {"camera_1", "camera_2", "camera_3", "camera_4", "velocity_observer", "servo", "platform"});
      EXPECT_EQ(sources, (std::map<std::string, std::string>{{"vision.frame_1", "camera_1.frame"},
                                                             {"vision.frame_2", "camera_2.frame"},
                                                             {"vision.frame_3", "camera_3.frame"},
                                                             {"vision.frame_4", "camera_4.frame"},
                                                             {"vision.angles", "platform.angles"},
                                                             {"controller.angles", "platform.angles"},
                                                             {"lost_target.angles", "platform.angles"}}))
          << name;
      // The boundary closes the loop through the actuator: reference -> servo -> platform.
      EXPECT_EQ(testing::source_of(d, d.block_index("servo"), d.input_locator("servo.reference").port), "lost_target.command");
      EXPECT_TRUE(typeid(d.block(d.block_index("servo"))) == typeid(controllers::JointServo));
      EXPECT_TRUE(typeid(d.block(d.block_index("platform"))) == typeid(model::plants::PanTiltPlatform));
      EXPECT_TRUE(typeid(d.block(d.block_index("camera_1"))) == typeid(model::scene::CameraRenderBlock));
      EXPECT_TRUE(typeid(d.block(d.block_index("velocity_observer"))) == typeid(estimation::VelocityObserverBlock));
      EXPECT_EQ(d.num_exported_inputs(), 0);
    }
  }
}

TEST(Zhao2011Definition, RunRunsExactlyTheHandListedControllerInItsHardwareBoundary) {
  for (const char* name : {"zhao2011_sim.yaml", "zhao2011_sim_fast_servo.yaml", "zhao2011.yaml"}) {
    const auto run = load_loop_run(kConfigs + "hw/" + name);
    const auto d = run->diagram();
    const auto sources = testing::check_controller(*d, hand_controller(), {});
    EXPECT_EQ(sources, (std::map<std::string, std::string>{{"vision.frame_1", "exported:cam1"},
                                                           {"vision.frame_2", "exported:cam2"},
                                                           {"vision.frame_3", "exported:cam3"},
                                                           {"vision.frame_4", "exported:cam4"},
                                                           {"vision.angles", "exported:angle"},
                                                           {"controller.angles", "exported:angle"},
                                                           {"lost_target.angles", "exported:angle"}}))
        << name;
    ASSERT_EQ(d->num_exported_outputs(), 2);
    EXPECT_EQ(d->output_name(d->exported_output(d->exported_output_index("angle_command"))), "lost_target.command");
    EXPECT_EQ(d->output_name(d->exported_output(d->exported_output_index("lost_state"))), "lost_target.state");
    EXPECT_EQ(d->num_continuous_states(), 0) << "the unit's own loop closes the reference on hardware";
  }
}

// The controller's initial reference is where the head starts in both executors: simulate
// places its platform at start_angles(); the run places the simulated servos there (in their
// counts) and holds the same angles. Aim at p(0) = (0.03, 0, 0.35) m of the rotation from the
// pan-axis origin: pan = atan2(0.03, 0.35) = 0.08550529 rad, tilt 0 (hand calculation).
TEST(Zhao2011Definition, BothExecutorsStartFromTheSameReference) {
  const Zhao2011Config c = shipped("rotation.yaml");
  EXPECT_NEAR(start_angles(c)[0], 0.0855052937, 1e-9);
  EXPECT_NEAR(start_angles(c)[1], 0.0, 1e-12);
  EXPECT_EQ(controller_options(c).initial_reference, start_angles(c));
  EXPECT_TRUE(controller_options(c).use_prediction);
  const auto run = load_loop_run(kConfigs + "hw/zhao2011_sim.yaml");
  const auto d = run->diagram();
  const model::DiagramContext ctx = d->create_context();
  const Eigen::VectorXd& held = ctx.state(d->block_index("controller")).xd;
  EXPECT_NEAR(held[0], start_angles(c)[0], 1e-12);
  EXPECT_NEAR(held[1], start_angles(c)[1], 1e-12);
}

}  // namespace
}  // namespace saccade::systems::zhao2011
