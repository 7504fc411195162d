// Strict YAML reading: missing keys, wrong types and unknown keys name the key and the file.
#include "model/config/yaml_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "model/simulator_config.hpp"

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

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
            "axis.yaml: servo.kd: is missing");
}

TEST(YamlConfig, WrongTypeNamesKeyFileAndValue) {
  auto doc = ConfigDocument::load_string("servo:\n  kp: fast\n", "axis.yaml");
  EXPECT_EQ(error_of([&] { (void)doc.root().child("servo").get<double>("kp"); }),
            "axis.yaml: servo.kp: must be a number, got 'fast'");
}

TEST(YamlConfig, UnknownKeysAreErrors) {
  auto doc = ConfigDocument::load_string("servo:\n  kp: 2\n  kpp: 3\nextra: 1\n", "axis.yaml");
  (void)doc.root().child("servo").get<double>("kp");
  EXPECT_EQ(error_of([&] { doc.check_all_used(); }), "axis.yaml: servo.kpp: unknown key (also unknown: extra)");
}

// A key renamed by the config convention (docs/configs.md) is refused naming the new key; the
// new key reads as usual.
TEST(YamlConfig, RenamedKeyIsRefusedNamingTheNewOne) {
  auto old_doc = ConfigDocument::load_string("camera:\n  frame_rate_hz: 500\n", "zhao.yaml");
  EXPECT_EQ(error_of([&] { old_doc.root().child("camera").refuse_renamed("frame_rate_hz", "frame_rate"); }),
            "zhao.yaml: camera.frame_rate_hz: renamed to 'frame_rate' (docs/configs.md)");
  auto new_doc = ConfigDocument::load_string("camera:\n  frame_rate: 500\n", "zhao.yaml");
  const ConfigNode camera = new_doc.root().child("camera");
  camera.refuse_renamed("frame_rate_hz", "frame_rate");
  EXPECT_EQ(camera.get<double>("frame_rate"), 500.0);
  EXPECT_NO_THROW(new_doc.check_all_used());
}

// The one error shape, FILE: dotted.key: message, for what a constructor refuses: the reader that
// read the values names the node (issue 11 item 7).
TEST(YamlConfig, BuildReportsAConstructorsRefusalAgainstTheNode) {
  auto doc = ConfigDocument::load_string("servo:\n  kp: -1\n", "axis.yaml");
  const ConfigNode servo = doc.root().child("servo");
  EXPECT_EQ(error_of([&] { servo.build("kp", [] { throw std::invalid_argument("kp must be > 0"); }); }),
            "axis.yaml: servo.kp: kp must be > 0");
  EXPECT_EQ(error_of([&] { servo.build([] { throw std::invalid_argument("PidParams.kp must be > 0"); }); }),
            "axis.yaml: servo: PidParams.kp must be > 0");
  // A struct's refused field (model::FieldError) is reported as the key below the node, nested
  // fields dotted: the user reads the key to fix, not the struct's name.
  EXPECT_EQ(error_of([&] { servo.build([] { throw FieldError("PidParams", "kp", "must be > 0 (got -1)"); }); }),
            "axis.yaml: servo.kp: must be > 0 (got -1)");
  EXPECT_EQ(error_of([&] {
              servo.build("pan", [] { throw FieldError("DcMotorParams", "resistance", "must be > 0").within("Axis", "motor"); });
            }),
            "axis.yaml: servo.pan.motor.resistance: must be > 0");
  EXPECT_STREQ(FieldError("PidParams", "kp", "must be > 0").what(), "PidParams.kp must be > 0");
  EXPECT_EQ(error_of([&] { servo.build("trajectory", [] { throw std::runtime_error("t.csv: cannot open the file"); }); }),
            "axis.yaml: servo.trajectory: t.csv: cannot open the file");
  // A read inside that fails already names its own key and passes unchanged.
  EXPECT_EQ(error_of([&] { (void)servo.build("kp", [&] { return servo.get<double>("kd"); }); }), "axis.yaml: servo.kd: is missing");
  EXPECT_EQ(servo.build("kp", [&] { return servo.get<double>("kp"); }), -1.0);
  EXPECT_EQ(config_error_message("axis.yaml", "", "the top level must be a mapping"), "axis.yaml: the top level must be a mapping");
}

TEST(YamlConfig, MisspeltKeyIsNamedWithTheMissingOne) {
  auto doc = ConfigDocument::load_string("servo:\n  dampng: 2\n", "axis.yaml");
  EXPECT_EQ(error_of([&] { (void)doc.root().child("servo").get<double>("damping"); }),
            "axis.yaml: servo.damping: is missing; unknown key 'servo.dampng' looks like a misspelling of it");
}

TEST(YamlConfig, MatricesAreListsOfRowsWithElementErrors) {
  auto doc = ConfigDocument::load_string("K: [[1, 2], [3, 4.5]]\nbad: [[1, 2], [3]]\nword: [[1, x], [3, 4]]\n", "m.yaml");
  EXPECT_EQ(doc.root().get_matrix("K", 2, 2), (std::vector<double>{1, 2, 3, 4.5}));
  EXPECT_THAT(error_of([&] { (void)doc.root().get_matrix("bad", 2, 2); }), HasSubstr("m.yaml: bad[1]: must be a list of 2 numbers"));
  EXPECT_THAT(error_of([&] { (void)doc.root().get_matrix("word", 2, 2); }), HasSubstr("word[0][1]: must be a number, got 'x'"));
  EXPECT_THAT(error_of([&] { (void)doc.root().get_matrix("K", 3, 2); }), HasSubstr("K: must be a 3x2 matrix"));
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
  EXPECT_EQ(error_of([&] { doc.check_all_used(); }), "c.yaml: cams[1].fx: unknown key");
}

// Issue 18: what a lenient reader would quietly accept.
TEST(YamlConfig, DuplicateKeyNamesBothLines) {
  EXPECT_EQ(error_of([] { (void)ConfigDocument::load_string("safety:\n  pan:\n    max_velocity_rad_s: 2\n    max_velocity_rad_s: 1\n", "run.yaml"); }),
            "run.yaml: safety.pan.max_velocity_rad_s: is given twice (lines 3 and 4); remove one");
  EXPECT_THAT(error_of([] { (void)ConfigDocument::load_string("a: 1\nb: [{x: 1, x: 2}]\n", "f.yaml"); }),
              HasSubstr("b[0].x: is given twice (lines 2 and 2)"));
}

TEST(YamlConfig, SecondDocumentIsAnError) {
  EXPECT_EQ(error_of([] { (void)ConfigDocument::load_string("a: 1\n---\na: 2\n", "f.yaml"); }),
            "f.yaml: holds more than one YAML document (a second one starts at line 2); a config is one document");
}

// Fuzzer finding (docs/fuzzing.md): yaml-cpp 0.7's LoadAll never returns on this malformed
// text (it keeps producing documents); the reader asks for at most two and refuses it.
TEST(YamlConfig, MalformedTextThatLoadAllNeverFinishesIsRefused) {
  const std::string text = ",decpixe\xf5_pitch_sc,0.02\n2,1.0h\xaa\x92\xd3\x96mage,ki\x90\x90\x90\x90\x90\x90nd\n1,0.tch_m: 24.0e,6\n";
  EXPECT_THAT(error_of([&] { (void)ConfigDocument::load_string(text, "dataset.yaml"); }), HasSubstr("dataset.yaml: "));
}

TEST(YamlConfig, NonFiniteNumbersAreRefusedButInfiniteLimitsAllowed) {
  auto doc = ConfigDocument::load_string("kp: .nan\nkd: -.inf\nlimit: .inf\nbad_limit: .nan\nzero: 0\n", "f.yaml");
  EXPECT_EQ(error_of([&] { (void)doc.root().get<double>("kp"); }), "f.yaml: kp: must be a finite number, got '.nan'");
  EXPECT_EQ(error_of([&] { (void)doc.root().get<double>("kd"); }), "f.yaml: kd: must be a finite number, got '-.inf'");
  EXPECT_EQ(doc.root().get_limit_or("limit", 1.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(doc.root().get_limit_or("missing", 2.5), 2.5);
  EXPECT_THAT(error_of([&] { (void)doc.root().get_limit_or("bad_limit", 1.0); }), HasSubstr("bad_limit: must be a number > 0 or .inf"));
  EXPECT_THAT(error_of([&] { (void)doc.root().get_limit_or("zero", 1.0); }), HasSubstr("zero: must be a number > 0 or .inf"));
}

TEST(YamlConfig, BoundedReadsNameKeyValueAndBounds) {
  auto doc = ConfigDocument::load_string("n: 7\nx: 0\n", "f.yaml");
  EXPECT_EQ(doc.root().get_in<int>("n", 1, 10), 7);
  EXPECT_EQ(error_of([&] { (void)doc.root().get_in<int>("n", 1, 5); }), "f.yaml: n: must be in [1, 5], got 7");
  EXPECT_EQ(error_of([&] { (void)doc.root().get_positive<double>("x"); }), "f.yaml: x: must be > 0, got 0");
  EXPECT_EQ(error_of([&] { (void)doc.root().get_in<double>("x", 0.0, 1.0, Bound::kExclusive); }),
            "f.yaml: x: must be in (0, 1], got 0");
}

TEST(YamlConfig, FilesMustBeRegularAndSmall) {
  EXPECT_EQ(error_of([] { (void)ConfigDocument::load_file("/dev/zero"); }),
            "/dev/zero: is not a regular file (a device, pipe or socket); give a file");
  EXPECT_THAT(error_of([] { (void)ConfigDocument::load_file("/"); }), HasSubstr("/: is not a regular file (a directory)"));
  EXPECT_EQ(error_of([] { (void)ConfigDocument::load_file("/nonexistent/saccade.yaml"); }),
            "/nonexistent/saccade.yaml: cannot open the file");
}

TEST(YamlConfig, NonScalarKeysAndAliasBombsAreRefused) {
  EXPECT_THAT(error_of([] { (void)ConfigDocument::load_string("? [a, b]\n: 1\n", "f.yaml"); }),
              HasSubstr("f.yaml: line 1: a key must be a plain name"));
  // Ten levels of ten aliases each: 10^10 nodes if expanded.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 10; ++i) {  // appends, not +: GCC 12 warns falsely (-Wrestrict) on "a" + string
    const std::string n = std::to_string(i), p = std::string("*a").append(std::to_string(i - 1));
    bomb.append("a").append(n).append(": &a").append(n).append(" [").append(p);
    for (int k = 1; k < 10; ++k) bomb.append(", ").append(p);
    bomb.append("]\n");
  }
  EXPECT_THAT(error_of([&] { (void)ConfigDocument::load_string(bomb, "f.yaml"); }), HasSubstr("more than 1000000 YAML nodes"));
}

TEST(SimulatorConfig, ReadsMethodAndRejectsBadValues) {
  auto doc = ConfigDocument::load_string("simulator:\n  method: adams\n  rtol: 1e-6\n", "s.yaml");
  const auto c = SimulatorConfig::from_yaml(doc.root().child("simulator"));
  EXPECT_EQ(c.integrator.method, IntegrationMethod::kAdams);
  EXPECT_DOUBLE_EQ(c.integrator.rtol, 1e-6);
  auto bad = ConfigDocument::load_string("simulator:\n  method: euler\n", "s.yaml");
  EXPECT_THAT(error_of([&] { (void)SimulatorConfig::from_yaml(bad.root().child("simulator")); }),
              HasSubstr("s.yaml: simulator.method: unknown integration method 'euler'"));
}

}  // namespace
}  // namespace saccade::model::config
