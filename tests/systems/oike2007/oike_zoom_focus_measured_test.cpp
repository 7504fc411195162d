// Oike et al. 6.3 (Fig. 12) measured in the rendered frames (issue 13 item 5): a short run of
// the shipped configs/oike2007/zoom_focus.yaml (four frames); in the first frame both cameras
// see the ball at 2 m with the lens focused at 8 m, so the truth is the pinhole size and the
// thin lens's blur disc computed by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "systems/experiment.hpp"
#include "tests/support/scratch_dir.hpp"

namespace saccade::systems::oike2007 {
namespace {

TEST(OikeZoomFocusMeasured, FirstFrameSizeAndBlurMatchThePinholeAndTheThinLens) {
  const auto dir = saccade::test_support::scratch_root() / "oike_zoom_focus_measured";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "out");
  std::ifstream in(std::string(SACCADE_SOURCE_DIR) + "/configs/oike2007/zoom_focus.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"frames: 90", "frames: 4"},
                                 {"strip_frames: [0, 15, 30, 45, 60, 89]", "strip_frames: [0, 3]"}}) {
    const auto at = text.find(from);
    if (at == std::string::npos) ADD_FAILURE() << "'" << from << "' is not in zoom_focus.yaml";
    else text.replace(at, from.size(), to);
  }
  std::ofstream(dir / "zoom_focus_short.yaml") << text;
  load_experiment((dir / "zoom_focus_short.yaml").string())->run(dir / "out");
  std::ifstream s(dir / "out" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(s);
  // Ball of 0.12 m at 2 m, f = 12 mm, 7.4 um pixels: size f D / (z delta) = 97.30 px (the summary's
  // analytic value, 96.90, takes z from the optical centre: sqrt(2^2 + 0.15^2 + 0.1^2) = 2.008 m).
  // Thin lens focused at a = 8 m (focus position 0.9146): D = 6 mm, b = 1 / (1/12 mm - 1/8 m)
  // = 12.018 mm, c = D b |1/a - 1/z| = 6 * 12.018e-3 * |0.125 - 0.498| = 26.9 um = 3.63 px.
  for (const char* side : {"left", "right"}) {
    EXPECT_NEAR(j["size_px"][side]["first"].get<double>(), 96.9, 0.1) << side;
    EXPECT_NEAR(j["blur_px"][side]["first"].get<double>(), 3.63, 0.02) << side;
    // The tracker's ellipse: within 1 px of the pinhole size.
    EXPECT_NEAR(j["tracker_size_px"][side]["first"].get<double>(), 96.9, 1.0) << side;
    // Edge spread on the shaded ball over the textured background: the rim within 3 px (the
    // Lambertian limb darkening pulls it inwards), the blur within 1 px of the thin lens.
    EXPECT_NEAR(j["edge_size_px"][side]["first"].get<double>(), 96.9, 3.0) << side;
    EXPECT_NEAR(j["edge_blur_px"][side]["first"].get<double>(), 3.63, 1.0) << side;
    EXPECT_EQ(j["measured_vs_analytic"][side]["edge_blur"]["frames"].get<int>(), 4) << side;
  }
}

}  // namespace
}  // namespace saccade::systems::oike2007
