// The libFuzzer entry shared by the fuzz targets: runs a harness check (harness.h) and, on
// a contract violation, prints it in one line and aborts, so libFuzzer saves the input.
// TL_FUZZ_IGNORE="text|text..." lets a hunting run look past known defects: a violation
// containing one of the texts is not a crash (scripts/fuzz.sh never sets it).
#pragma once

#include <stdlib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "harness.h"

namespace tl::fuzz {

inline const std::vector<std::string>& IgnoredViolations() {
  static const std::vector<std::string> texts = [] {
    std::vector<std::string> v;
    const char* env = std::getenv("TL_FUZZ_IGNORE");
    std::string s = env != nullptr ? env : "";
    for (size_t start = 0; start <= s.size();) {
      const size_t bar = std::min(s.find('|', start), s.size());
      if (bar > start) v.push_back(s.substr(start, bar - start));
      start = bar + 1;
    }
    return v;
  }();
  return texts;
}

inline void AbortOnViolation(const char* harness, const std::string& why) {
  if (why.empty()) return;
  for (const std::string& t : IgnoredViolations()) {
    if (why.find(t) != std::string::npos) return;
  }
  std::fprintf(stderr, "==%s== CONTRACT VIOLATION: %s\n", harness, why.c_str());
  std::abort();
}

// A fresh folder with the files inputs may name (WriteBaseDirFiles), made once and
// removed at exit; aborts when it cannot be made (libFuzzer's initialization).
inline const std::string& BaseDir(const char* harness) {
  static const std::string* dir = [harness] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "tl_fuzz_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      std::fprintf(stderr, "%s: mkdtemp failed\n", harness);
      std::abort();
    }
    const std::string* d = new std::string(tmpl);
    WriteBaseDirFiles(*d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(BaseDir(""), ec);
    });
    return d;
  }();
  return *dir;
}

}  // namespace tl::fuzz
