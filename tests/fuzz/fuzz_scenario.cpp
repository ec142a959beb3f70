// libFuzzer target: the scenario loader with --set overrides (harness.h, CheckScenario).
#include <cstdint>
#include <string>

#include "fuzz_main.h"
#include "harness.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tl::fuzz::BaseDir("fuzz_scenario");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  tl::fuzz::AbortOnViolation("fuzz_scenario", tl::fuzz::CheckScenario(input, tl::fuzz::BaseDir("fuzz_scenario")));
  return 0;
}
