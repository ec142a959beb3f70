// libFuzzer target: the inputs CSV reader (harness.h, CheckInputsCsv). A contract
// violation prints one line and aborts, so libFuzzer saves the input.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string why = tl::fuzz::CheckInputsCsv({reinterpret_cast<const char*>(data), size});
  if (!why.empty()) {
    std::fprintf(stderr, "==fuzz_inputs_csv== CONTRACT VIOLATION: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
