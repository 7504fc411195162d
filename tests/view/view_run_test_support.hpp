// For the tests that watch a real `saccade run` (or `saccade view`) through its live view: the
// Oike et al. simulated-device run (configs/hw/oike2007_sim.yaml) rewritten so that the target
// leaves the view partway (a straight walk to the right, x = 3 t m at 4 m, while the supervisor
// holds pan within +-0.4 rad: the unit stops at its limit and the target walks out of the
// image), started as a child process whose printed address the test reads; and a small
// recorded output folder for `saccade view`.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tests/hw/eventually.hpp"
#include "tests/support/scratch_dir.hpp"

extern char** environ;

namespace saccade::view::testing {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

/// Writes the escaping-target run config into `dir` and returns its path.
inline std::filesystem::path write_escape_config(const std::filesystem::path& dir) {
  const std::filesystem::path source(SACCADE_SOURCE_DIR);
  std::string scene = read_text(source / "configs/oike2007/pendulum.yaml");
  const std::regex trajectory(R"(  trajectory:\n(    .*\n)+)");
  scene = std::regex_replace(scene, trajectory,
                             "  trajectory:\n    kind: linear\n    start: [0.0, -0.2, 4.0]\n    velocity: [3.0, 0.0, 0.0]\n",
                             std::regex_constants::format_first_only);
  const auto scene_path = dir / "escape_scene.yaml";
  write_text(scene_path, scene);
  std::string run = read_text(source / "configs/hw/oike2007_sim.yaml");
  run = std::regex_replace(run, std::regex(R"(\.\./oike2007/pendulum\.yaml)"), scene_path.string());
  run = std::regex_replace(run, std::regex(R"(min_rad: -1\.2)"), "min_rad: -0.4");
  run = std::regex_replace(run, std::regex(R"(max_rad: 1\.2)"), "max_rad: 0.4");
  run = std::regex_replace(run, std::regex(R"(status_line: true)"), "status_line: false");
  const auto run_path = dir / "oike2007_sim_escape.yaml";
  write_text(run_path, run);
  return run_path;
}

/// A recorded output folder: 3 s at 10 Hz, LOST from 2 s on, a red frame at 0 s and a blue one
/// at 2 s, one PNG plot.
inline std::filesystem::path write_recorded_folder(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "frames/left");
  std::string csv = "t,angle_left_pan,lost\n";
  for (int k = 0; k < 30; ++k) csv += std::to_string(k * 0.1) + "," + std::to_string(0.01 * k) + "," + (k >= 20 ? "1" : "0") + "\n";
  write_text(dir / "log.csv", csv);
  write_text(dir / "summary.json", R"({"title": "a recorded test run"})");
  cv::imwrite((dir / "frames/left/0.000.png").string(), cv::Mat(60, 80, CV_8UC3, cv::Scalar(0, 0, 255)));
  cv::imwrite((dir / "frames/left/2.000.png").string(), cv::Mat(60, 80, CV_8UC3, cv::Scalar(255, 0, 0)));
  cv::imwrite((dir / "plot.png").string(), cv::Mat(40, 40, CV_8UC3, cv::Scalar(0, 255, 0)));
  return dir;
}

/// A `saccade` child process with its stdout and stderr in a file.
class CliProcess {
 public:
  CliProcess(const std::vector<std::string>& args, const std::filesystem::path& output) : output_(output) {
    std::vector<std::string> argv_text{SACCADE_CLI};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~CliProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  [[nodiscard]] bool started() const { return pid_ > 0; }
  [[nodiscard]] std::string output() const { return read_text(output_); }
  /// The port of the "live view: http://HOST:PORT/" line, or -1 before it is printed.
  [[nodiscard]] int view_port() const {
    std::smatch m;
    const std::string text = output();
    if (std::regex_search(text, m, std::regex(R"(http://127\.0\.0\.1:(\d+)/)"))) return std::stoi(m[1]);
    return -1;
  }
  /// Whether the process has exited (then exit_code() is its status).
  bool exited() {
    if (exited_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return exited_;
  }
  void interrupt() const { kill(pid_, SIGINT); }
  [[nodiscard]] int exit_code() const { return exit_code_; }

 private:
  std::filesystem::path output_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
};

/// Waits until `p` printed its live view's address; false if it exited first (or hung).
inline bool serving(CliProcess& p, std::chrono::milliseconds bound) {
  return hw::testing::eventually([&] { return p.view_port() > 0 || p.exited(); }, bound) && !p.exited();
}

}  // namespace saccade::view::testing
