// The view page in a real browser (Debian's chromium-headless-shell, or chromium, headless,
// driven over the DevTools pipe: headless_browser.hpp):
//   - during a lockstep `saccade run` of configs/hw/oike2007_sim.yaml: both cameras' images
//     arrive (a screenshot of each image element has non-blank pixels), every plot receives
//     data, and the page shows "tracking" (the screenshot is written to $SACCADE_VIEW_SCREENSHOT
//     when set: docs/images/live-view.png comes from here);
//   - during the same run with the target made to leave the view: the state text goes from
//     tracking to LOST;
//   - `saccade view OUT_DIR` of a recorded folder: the scrubber moves the state and the frame.
// Skipped, saying so, where no browser is installed. Every wait is on a condition.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/hw/eventually.hpp"
#include "tests/view/headless_browser.hpp"
#include "tests/view/view_run_test_support.hpp"

namespace saccade::view {
namespace {

using hw::testing::eventually;
constexpr std::chrono::minutes kBound{5};  // a hung run or browser only

#define SKIP_WITHOUT_BROWSER()                                                                                  \
  if (testing::find_browser().empty())                                                                          \
  GTEST_SKIP() << "no headless browser: install Debian's chromium-headless-shell (apt-get install -y "          \
                  "chromium-headless-shell, listed in deps/debian-packages.txt) to run the live view's browser tests"

cv::Mat decode(const std::vector<unsigned char>& png) { return cv::imdecode(png, cv::IMREAD_COLOR); }

/// A screenshot of the element with id `id`.
cv::Mat element_screenshot(testing::HeadlessBrowser& b, const std::string& id) {
  const auto rect = b.evaluate("(() => { const r = document.getElementById('" + id +
                               "').getBoundingClientRect(); return {x: r.x, y: r.y, width: r.width, height: r.height, scale: 1}; })()");
  // Not laid out yet (an image not decoded has no height): nothing to capture, and the caller's
  // eventually() asks again. (Chrome refuses a zero-height capture; seen on a loaded machine.)
  if (rect.is_null() || rect["width"].get<double>() < 1.0 || rect["height"].get<double>() < 1.0) return {};
  return decode(b.screenshot(rect));
}

/// Non-blank: the pixels vary (a blank or single-colour element has a standard deviation ~0).
double pixel_spread(const cv::Mat& image) {
  cv::Scalar mean, spread;
  cv::meanStdDev(image, mean, spread);
  return (spread[0] + spread[1] + spread[2]) / 3.0;
}

bool truthy(testing::HeadlessBrowser& b, const std::string& expression) { return b.evaluate(expression) == true; }

std::string state_text(testing::HeadlessBrowser& b) {
  const auto s = b.evaluate("document.getElementById('state').textContent");
  return s.is_string() ? s.get<std::string>() : "";
}

constexpr const char* kEveryPlotHasData =
    "Object.values(Chart.instances).length > 0 && Object.values(Chart.instances).every("
    "c => c.data.datasets.some(d => d.data.some(p => p.y !== null)))";

struct WatchedRun {
  WatchedRun(const std::filesystem::path& dir, const std::filesystem::path& config)
      : run({"run", config.string(), "--clock", "lockstep", "--duration", "600", "--out", (dir / "out").string(), "--view",
             "127.0.0.1:0"},
            dir / "run_output.txt") {}
  testing::CliProcess run;
};

TEST(ViewBrowser, TheOikeSimRunShowsBothCamerasAndThePlots) {
  SKIP_WITHOUT_BROWSER();
  const auto dir = test_support::scratch_root() / "browser_oike_sim";
  std::filesystem::create_directories(dir);
  WatchedRun w(dir, std::filesystem::path(SACCADE_SOURCE_DIR) / "configs/hw/oike2007_sim.yaml");
  ASSERT_TRUE(testing::serving(w.run, kBound)) << w.run.output();
  testing::HeadlessBrowser browser(testing::find_browser(), dir / "profile");
  browser.navigate("http://127.0.0.1:" + std::to_string(w.run.view_port()) + "/");
  // Images of both cameras, a few seconds of samples in every plot, the head tracking.
  ASSERT_TRUE(eventually(
      [&] {
        return truthy(browser, "window.saccadeView && saccadeView.images.left > 2 && saccadeView.images.right > 2 && "
                               "saccadeView.samples > 90") &&
               truthy(browser, kEveryPlotHasData);
      },
      kBound))
      << browser.evaluate("JSON.stringify(window.saccadeView)").dump();
  EXPECT_EQ(state_text(browser), "tracking");
  for (const char* camera : {"camera-left", "camera-right"}) {
    const cv::Mat shot = element_screenshot(browser, camera);
    ASSERT_FALSE(shot.empty()) << camera;
    EXPECT_GT(shot.cols, 100);
    EXPECT_GT(pixel_spread(shot), 10.0) << camera << ": the image element looks blank";
  }
  const auto page = browser.screenshot();
  cv::imwrite((dir / "live-view.png").string(), decode(page));
  if (const char* out = std::getenv("SACCADE_VIEW_SCREENSHOT")) {
    std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char*>(page.data()), static_cast<std::streamsize>(page.size()));
  }
  w.run.interrupt();
  ASSERT_TRUE(eventually([&] { return w.run.exited(); }, kBound));
  EXPECT_EQ(w.run.exit_code(), 0) << w.run.output();
}

TEST(ViewBrowser, TheStateTextChangesWhenTheTargetLeavesTheView) {
  SKIP_WITHOUT_BROWSER();
  const auto dir = test_support::scratch_root() / "browser_escape";
  std::filesystem::create_directories(dir);
  WatchedRun w(dir, testing::write_escape_config(dir));
  ASSERT_TRUE(testing::serving(w.run, kBound)) << w.run.output();
  testing::HeadlessBrowser browser(testing::find_browser(), dir / "profile");
  browser.navigate("http://127.0.0.1:" + std::to_string(w.run.view_port()) + "/");
  ASSERT_TRUE(eventually([&] { return state_text(browser) == "LOST"; }, kBound))
      << browser.evaluate("JSON.stringify(window.saccadeView)").dump();
  // The page showed tracking, then LOST.
  const auto states = browser.evaluate("saccadeView.states");
  ASSERT_TRUE(states.is_array());
  const auto tracking = std::find(states.begin(), states.end(), "tracking");
  ASSERT_NE(tracking, states.end()) << states.dump();
  EXPECT_NE(std::find(tracking, states.end(), "LOST"), states.end()) << states.dump();
  w.run.interrupt();
  ASSERT_TRUE(eventually([&] { return w.run.exited(); }, kBound));
  EXPECT_EQ(w.run.exit_code(), 0) << w.run.output();
}

TEST(ViewBrowser, TheScrubberOfARecordedRunMovesStateAndFrame) {
  SKIP_WITHOUT_BROWSER();
  const auto dir = test_support::scratch_root() / "browser_recorded";
  const auto folder = testing::write_recorded_folder(dir / "out");
  testing::CliProcess view({"view", folder.string(), "--view", "127.0.0.1:0"}, dir / "view_output.txt");
  ASSERT_TRUE(testing::serving(view, kBound)) << view.output();
  testing::HeadlessBrowser browser(testing::find_browser(), dir / "profile");
  browser.navigate("http://127.0.0.1:" + std::to_string(view.view_port()) + "/");
  ASSERT_TRUE(eventually([&] { return truthy(browser, "window.saccadeView && saccadeView.samples === 30 && saccadeView.images.left > 0"); },
                         kBound));
  EXPECT_EQ(state_text(browser), "tracking");
  EXPECT_TRUE(truthy(browser, kEveryPlotHasData));
  EXPECT_TRUE(truthy(browser, "document.querySelectorAll('#files img').length === 1"));
  // The first frame is red (blue below 100, red above 150), once the image element is laid out.
  EXPECT_TRUE(eventually([&] {
    const cv::Mat shot = element_screenshot(browser, "camera-left");
    if (shot.empty()) return false;
    const cv::Scalar bgr = cv::mean(shot);
    return bgr[2] > 150.0 && bgr[0] < 100.0;
  }, kBound));
  const long long before = browser.evaluate("saccadeView.images.left");
  browser.evaluate("(() => { const s = document.getElementById('time'); s.value = 2.5; s.dispatchEvent(new Event('input')); })()");
  ASSERT_TRUE(eventually([&] { return state_text(browser) == "LOST" && browser.evaluate("saccadeView.images.left") > before; }, kBound));
  ASSERT_TRUE(eventually([&] {
    const cv::Mat shot = element_screenshot(browser, "camera-left");
    return !shot.empty() && cv::mean(shot)[0] > 150.0;
  }, kBound));
  view.interrupt();
  ASSERT_TRUE(eventually([&] { return view.exited(); }, kBound));
  EXPECT_EQ(view.exit_code(), 0) << view.output();
}

}  // namespace
}  // namespace saccade::view
