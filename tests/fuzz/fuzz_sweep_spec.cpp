// libFuzzer target: the campaign sweep spec, tl::Campaign (harness.h, CheckSweepSpec).
#include <stdlib.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fuzz_main.h"
#include "harness.h"

namespace {
std::string* g_base_dir = nullptr;  // a fresh folder with the files inputs may name
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "tl_fuzz_XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    std::perror("fuzz_sweep_spec: mkdtemp");
    std::abort();
  }
  g_base_dir = new std::string(tmpl);
  tl::fuzz::WriteBaseDirFiles(*g_base_dir);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(*g_base_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tl::fuzz::AbortOnViolation("fuzz_sweep_spec",
                             tl::fuzz::CheckSweepSpec({reinterpret_cast<const char*>(data), size}, *g_base_dir));
  return 0;
}
