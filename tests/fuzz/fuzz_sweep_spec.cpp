// libFuzzer target: the campaign sweep spec, tl::Campaign (harness.h, CheckSweepSpec).
#include <cstdint>
#include <string>

#include "fuzz_main.h"
#include "harness.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tl::fuzz::BaseDir("fuzz_sweep_spec");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  tl::fuzz::AbortOnViolation("fuzz_sweep_spec", tl::fuzz::CheckSweepSpec(input, tl::fuzz::BaseDir("fuzz_sweep_spec")));
  return 0;
}
