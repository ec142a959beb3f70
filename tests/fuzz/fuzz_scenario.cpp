// libFuzzer target: the scenario loader with --set overrides (harness.h, CheckScenario).
// A contract violation prints one line and aborts, so libFuzzer saves the input.
#include <stdlib.h>

#include <cstdlib>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "harness.h"

namespace {
std::string* g_base_dir = nullptr;  // a fresh folder with the files inputs may name
// TL_FUZZ_SKIP_MESSAGES=1: error lines are not checked (to look past known echo defects).
bool g_check_message = true;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "tl_fuzz_XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    std::perror("fuzz_scenario: mkdtemp");
    std::abort();
  }
  g_base_dir = new std::string(tmpl);
  const char* skip = std::getenv("TL_FUZZ_SKIP_MESSAGES");
  g_check_message = skip == nullptr || std::string(skip) != "1";
  tl::fuzz::WriteBaseDirFiles(*g_base_dir);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(*g_base_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string why =
      tl::fuzz::CheckScenario({reinterpret_cast<const char*>(data), size}, *g_base_dir, g_check_message);
  if (!why.empty()) {
    std::fprintf(stderr, "==fuzz_scenario== CONTRACT VIOLATION: %s\n", why.c_str());
    std::abort();
  }
  return 0;
}
