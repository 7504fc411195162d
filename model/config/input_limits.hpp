// Upper bounds on what a config file or the command line may ask for, checked where the value
// is read so the error names the key (docs/input-limits.md lists them and why each is where it
// is). Without them a typo such as `record_period_s: 1e-12` or `--duration 1e7` runs until the
// machine runs out of memory and ends in a bare std::bad_alloc.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "model/config/yaml_config.hpp"

namespace saccade::model::config {

/// Samples a simulation or verification records per signal (duration / record period).
inline constexpr std::size_t kMaxRecordSamples = 5'000'000;
/// Cycles of one fixed-rate-loop run (duration / loop period): 5.5 h at 500 Hz. Each run
/// keeps a row per cycle for log.csv.
inline constexpr std::size_t kMaxLoopCycles = 10'000'000;
/// Shortest fixed-rate-loop period [s] (100 kHz): no device here answers faster.
inline constexpr double kMinLoopPeriod = 1e-5;
/// Longest run or simulated duration [s] (a day).
inline constexpr double kMaxDuration = 86'400.0;
/// Image width or height [px], and pixels of one image (64 Mpx).
inline constexpr int kMaxImageSide = 16'384;
inline constexpr long long kMaxImagePixels = 1LL << 26;
/// Order of a transfer-function polynomial / states of a state-space loop in `verify lti`.
inline constexpr int kMaxLtiOrder = 40;
/// Delay line of a discrete loop (latency in samples): each sample is a state of the dense
/// linearised loop, so this bounds its size too.
inline constexpr int kMaxDelaySamples = 100;
/// A camera's number in a dataset index (lens datasets: `camera`); heads have a handful, the
/// bound keeps the number an int (fuzzing: an 87-digit number overflowed the cast).
inline constexpr int kMaxCameraNumber = 1'000;
/// Monte Carlo samples of one verification run.
inline constexpr int kMaxMonteCarloSamples = 1'000'000;

/// The number of samples `duration` / `period` (+1 for t = 0); fails naming `key` of `node`
/// when above `max`: "gives 1e+12 record samples (duration 1 s / period 1e-12 s), above the
/// limit of 5000000".
inline std::size_t checked_samples(const ConfigNode& node, std::string_view key, double duration, double period,
                                   std::size_t max, std::string_view what) {
  const double n = std::floor(duration / period) + 1.0;
  if (!(n <= static_cast<double>(max))) {
    node.fail(key, fmt::format("gives {:g} {} (duration {:g} s / period {:g} s), above the limit of {} (docs/input-limits.md)",
                               n, what, duration, period, max));
  }
  return static_cast<std::size_t>(n);
}

}  // namespace saccade::model::config
