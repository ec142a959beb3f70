// libFuzzer target: the inputs CSV reader (harness.h, CheckInputsCsv).
#include <cstdint>

#include "fuzz_main.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tl::fuzz::AbortOnViolation("fuzz_inputs_csv",
                             tl::fuzz::CheckInputsCsv({reinterpret_cast<const char*>(data), size}));
  return 0;
}
