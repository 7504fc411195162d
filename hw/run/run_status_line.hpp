// The live status line of a `saccade run`: a thread that redraws one terminal line four times
// a second with the text a run's formatter builds from atomics its cycle observer updates
// (the loop thread never prints). Enabled only when stdout is a terminal.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace saccade::hw {

class RunStatusLine {
 public:
  /// @param format  called on the status thread every 250 ms; returns the line (no newline)
  RunStatusLine(bool enabled, std::function<std::string()> format);
  ~RunStatusLine();
  RunStatusLine(const RunStatusLine&) = delete;
  RunStatusLine& operator=(const RunStatusLine&) = delete;
  /// Stops the thread and ends the line; idempotent.
  void stop();

 private:
  void loop();
  std::function<std::string()> format_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
};

}  // namespace saccade::hw
