// libFuzzer target: the strict YAML loading of every run's config (`saccade run`, `replay`):
// systems::load_loop_run on the input as a config file (loading checks device URIs and
// opens nothing but simulators on pseudo-terminals).
#include <cstddef>
#include <cstdint>

#include "systems/runs/loop_run.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = saccade::fuzz::write_input(data, size, "run.yaml");
  saccade::fuzz::expect_refusal_or_success([&] { (void)saccade::systems::load_loop_run(path); });
  return 0;
}
