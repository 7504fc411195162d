// libFuzzer target: the PTU velocity-step log CSV (`saccade identify ptu`).
#include <cstddef>
#include <cstdint>

#include "identification/ptu/ptu_log.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = saccade::fuzz::write_input(data, size, "ptu_log.csv");
  saccade::fuzz::expect_refusal_or_success([&] { (void)saccade::identification::ptu::load_ptu_log(path); });
  return 0;
}
