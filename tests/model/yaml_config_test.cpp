// Strict YAML reading: missing keys, wrong types and unknown keys name the key and the file.
#include "model/config/yaml_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/simulator_config.hpp"

namespace saccade::model::config {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlConfig, MissingKeyNamesKeyAndFile) {
  auto doc = ConfigDocument::load_string("servo:\n  kp: 2\n", "axis.yaml");
  EXPECT_EQ(error_of([&] { (void)doc.root().child("servo").get<double>("kd"); }),
            "axis.yaml: key 'servo.kd' is missing");
}

TEST(YamlConfig, WrongTypeNamesKeyFileAndValue) {
  auto doc = ConfigDocument::load_string("servo:\n  kp: fast\n", "axis.yaml");
  EXPECT_EQ(error_of([&] { (void)doc.root().child("servo").get<double>("kp"); }),
            "axis.yaml: key 'servo.kp' must be a number, got 'fast'");
}

TEST(YamlConfig, UnknownKeysAreErrors) {
  auto doc = ConfigDocument::load_string("servo:\n  kp: 2\n  kpp: 3\nextra: 1\n", "axis.yaml");
  (void)doc.root().child("servo").get<double>("kp");
  EXPECT_EQ(error_of([&] { doc.check_all_used(); }), "axis.yaml: unknown keys 'servo.kpp', 'extra'");
}

TEST(YamlConfig, MisspeltKeyIsNamedWithTheMissingOne) {
  auto doc = ConfigDocument::load_string("servo:\n  dampng: 2\n", "axis.yaml");
  EXPECT_EQ(error_of([&] { (void)doc.root().child("servo").get<double>("damping"); }),
            "axis.yaml: key 'servo.damping' is missing; unknown key 'servo.dampng' looks like a misspelling of it");
}

TEST(YamlConfig, MatricesAreListsOfRowsWithElementErrors) {
  auto doc = ConfigDocument::load_string("K: [[1, 2], [3, 4.5]]\nbad: [[1, 2], [3]]\nword: [[1, x], [3, 4]]\n", "m.yaml");
  EXPECT_EQ(doc.root().get_matrix("K", 2, 2), (std::vector<double>{1, 2, 3, 4.5}));
  EXPECT_THAT(error_of([&] { (void)doc.root().get_matrix("bad", 2, 2); }), HasSubstr("m.yaml: key 'bad[1]' must be a list of 2 numbers"));
  EXPECT_THAT(error_of([&] { (void)doc.root().get_matrix("word", 2, 2); }), HasSubstr("key 'word[0][1]' must be a number, got 'x'"));
  EXPECT_THAT(error_of([&] { (void)doc.root().get_matrix("K", 3, 2); }), HasSubstr("key 'K' must be a 3x2 matrix"));
}

TEST(YamlConfig, MalformedYamlNamesTheFileAndLine) {
  EXPECT_THAT(error_of([] { (void)ConfigDocument::load_string("a: [1, 2\nb: 3\n", "broken.yaml"); }),
              HasSubstr("broken.yaml: malformed YAML at line"));
}

TEST(YamlConfig, SequencesOfMappingsTrackTheirKeys) {
  auto doc = ConfigDocument::load_string("cams:\n  - {name: left, f: 0.01}\n  - {name: right, fx: 0.01}\n", "c.yaml");
  for (const auto& cam : doc.root().children("cams")) {
    (void)cam.get<std::string>("name");
    (void)cam.get_or<double>("f", 0.0);
  }
  EXPECT_EQ(error_of([&] { doc.check_all_used(); }), "c.yaml: unknown key 'cams[1].fx'");
}

TEST(SimulatorConfig, ReadsMethodAndRejectsBadValues) {
  auto doc = ConfigDocument::load_string("simulator:\n  method: adams\n  rtol: 1e-6\n", "s.yaml");
  const auto c = SimulatorConfig::from_yaml(doc.root().child("simulator"));
  EXPECT_EQ(c.integrator.method, IntegrationMethod::kAdams);
  EXPECT_DOUBLE_EQ(c.integrator.rtol, 1e-6);
  auto bad = ConfigDocument::load_string("simulator:\n  method: euler\n", "s.yaml");
  EXPECT_THAT(error_of([&] { (void)SimulatorConfig::from_yaml(bad.root().child("simulator")); }),
              HasSubstr("s.yaml: key 'simulator.method' unknown integration method 'euler'"));
}

}  // namespace
}  // namespace saccade::model::config
