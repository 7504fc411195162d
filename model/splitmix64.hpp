// splitmix64 (Steele, Lea, Flood 2014; the seeding generator of xoshiro): a 64-bit integer hash
// that gives every (seed, index) pair its own well-mixed bits, for draws that must be pure
// functions of their index (a command's latency, a frame's noise) rather than of a sequence.
#pragma once

#include <cstdint>

namespace saccade::model {

[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t z) noexcept {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace saccade::model
