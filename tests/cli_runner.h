// Test support: the tetherland command line run as a subprocess, with its exit status,
// stdout and stderr; and the "one line on stderr" check of bad input.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tl::testing {

inline const std::string kBinary = TL_BINARY_DIR "/tetherland";

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// s quoted for the shell.
inline std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct CliResult {
  int rc = -1;
  std::string out, err;
};

// Runs tetherland with args in folder cwd; stdout and stderr captured in files beside it.
inline CliResult RunCli(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  static int counter = 0;
  const std::filesystem::path cap =
      cwd.parent_path() / (cwd.filename().string() + ".cap" + std::to_string(counter++));
  std::string cmd = "cd ";
  cmd += Quote(cwd.string());
  cmd += " && ";
  cmd += Quote(kBinary);
  for (const std::string& a : args) {
    cmd += ' ';
    cmd += Quote(a);
  }
  cmd += " >";
  cmd += Quote(cap.string() + ".out");
  cmd += " 2>";
  cmd += Quote(cap.string() + ".err");
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(cap.string() + ".out");
  r.err = ReadFile(cap.string() + ".err");
  std::filesystem::remove(cap.string() + ".out");
  std::filesystem::remove(cap.string() + ".err");
  return r;
}

inline int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// stderr of a bad-input run: exactly one non-empty line.
inline void ExpectOneLine(const std::string& err) {
  EXPECT_EQ(CountLines(err), 1) << "stderr must be exactly one line, got:\n" << err;
  EXPECT_TRUE(!err.empty() && err.back() == '\n' && err.size() > 1) << "stderr: '" << err << "'";
}

}  // namespace tl::testing
