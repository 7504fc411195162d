// A condition variable (not a sleep) paces the thread so stop() returns at once.
#include "hw/run/run_status_line.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace saccade::hw {

RunStatusLine::RunStatusLine(bool enabled, std::function<std::string()> format) : format_(std::move(format)) {
  if (enabled && format_ && isatty(STDOUT_FILENO)) thread_ = std::thread([this] { loop(); });
}

RunStatusLine::~RunStatusLine() { stop(); }

void RunStatusLine::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  thread_.join();
  fmt::print("\n");
}

void RunStatusLine::loop() {
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::milliseconds(250), [this] { return done_; })) {
    fmt::print("\r{}", format_());
    std::fflush(stdout);
  }
}

}  // namespace saccade::hw
