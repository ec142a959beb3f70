// Inputs CSV reader, issue 9: what kind of file it was given is said in one line (a
// directory, an unreadable file, a missing file each get their own message), and a value
// or row echoed into the error line is quoted, truncated and escaped, so a 2 MB row or
// binary bytes never reach the terminal whole and the error is always one line.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.h"

#include "tl/config/inputs_csv.h"
#include "tl/config/scenario.h"
#include "tl/config/yaml_reader.h"

namespace fs = std::filesystem;

namespace {

using tl::testing::TempDir;

constexpr const char* kHeader = "t,a,b,dcol,dped,F\n";
// A bound on an echoed excerpt: 60 characters of the value, quotes, "..." and a byte count.
constexpr size_t kMaxExcerpt = 100;

bool Contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

// The ConfigError message of LoadInputsCsv(path), or "" with a test failure when it loads.
std::string LoadError(const std::string& path) {
  try {
    tl::LoadInputsCsv(path);
  } catch (const tl::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for " << path;
  return "";
}

// One line of printable characters (no byte below 0x20, no DEL).
void ExpectOneCleanLine(const std::string& msg) {
  EXPECT_FALSE(msg.empty());
  for (const char c : msg) {
    const auto u = static_cast<unsigned char>(c);
    ASSERT_TRUE(u >= 0x20 && u != 0x7f) << "control byte " << int(u) << " in: " << msg.substr(0, 200);
  }
}

}  // namespace

// ---------------------------------------------------------------- what kind of file

TEST(InputsCsvFile, DirectoryIsRefusedAsADirectory) {
  TempDir dir;
  fs::create_directories(dir.path() / "u.csv");
  const std::string msg = LoadError((dir.path() / "u.csv").string());
  ExpectOneCleanLine(msg);
  EXPECT_TRUE(Contains(msg, "is a directory")) << msg;
  EXPECT_FALSE(Contains(msg, "empty")) << msg;
}

TEST(InputsCsvFile, DirectoryAsTheScenarioKeyIsRefusedAsADirectory) {
  TempDir dir;
  fs::create_directories(dir.path() / "in");
  try {
    tl::LoadScenarioText("open_loop:\n  inputs_csv: in\n", "scen.yaml", dir.path().string(), "t");
    FAIL() << "a directory as open_loop.inputs_csv was accepted";
  } catch (const tl::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(Contains(msg, "open_loop.inputs_csv")) << msg;
    EXPECT_TRUE(Contains(msg, "is a directory")) << msg;
  }
}

TEST(InputsCsvFile, MissingFileSaysSo) {
  TempDir dir;
  const std::string msg = LoadError((dir.path() / "missing.csv").string());
  ExpectOneCleanLine(msg);
  EXPECT_TRUE(Contains(msg, "cannot open")) << msg;
  EXPECT_TRUE(Contains(msg, "no such file")) << msg;
}

// A file that exists but cannot be read: its own message, not "no such file". Root reads
// any file, so as root the load runs in a child that has dropped to the user nobody.
TEST(InputsCsvFile, UnreadableFileHasItsOwnMessage) {
  TempDir dir;
  const std::string path = dir.Write("u.csv", std::string(kHeader) + "0,0,0,-1,0,50\n");
  ASSERT_EQ(::chmod(dir.path().c_str(), 0755), 0);
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  std::string msg;
  if (::geteuid() != 0) {
    msg = LoadError(path);
  } else {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // Child: become nobody, load, write the message to the pipe.
      ::close(fds[0]);
      if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(3);
      std::string m = "loaded";
      try {
        tl::LoadInputsCsv(path);
      } catch (const tl::ConfigError& e) {
        m = e.what();
      }
      const ssize_t n = ::write(fds[1], m.data(), m.size());
      ::_exit(n == static_cast<ssize_t>(m.size()) ? 0 : 4);
    }
    ::close(fds[1]);
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) msg.append(buf, static_cast<size_t>(n));
    ::close(fds[0]);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  }
  ExpectOneCleanLine(msg);
  EXPECT_TRUE(Contains(msg, path)) << msg;
  EXPECT_TRUE(Contains(msg, "permission denied")) << msg;
  EXPECT_FALSE(Contains(msg, "no such file")) << msg;
}

// ---------------------------------------------------------------- what is echoed

TEST(InputsCsvEcho, TwoMegabyteRowIsNotEchoedWhole) {
  TempDir dir;
  const std::string row(2 << 20, '7');
  const std::string path = dir.Write("u.csv", std::string(kHeader) + row + "\n");
  const std::string msg = LoadError(path);
  ExpectOneCleanLine(msg);
  EXPECT_TRUE(Contains(msg, path + ":2:")) << msg.substr(0, 300);
  EXPECT_LE(msg.size(), path.size() + 60 + kMaxExcerpt) << msg.substr(0, 300);
  EXPECT_TRUE(Contains(msg, "'777")) << "the excerpt is quoted: " << msg.substr(0, 300);
}

TEST(InputsCsvEcho, TwoMegabyteHeaderIsNotEchoedWhole) {
  TempDir dir;
  const std::string path = dir.Write("u.csv", std::string(2 << 20, 'h') + "\n0,0,0,-1,0,50\n");
  const std::string msg = LoadError(path);
  ExpectOneCleanLine(msg);
  EXPECT_LE(msg.size(), path.size() + 80 + kMaxExcerpt) << msg.substr(0, 300);
}

TEST(InputsCsvEcho, BinaryBytesAreEscaped) {
  TempDir dir;
  std::string row = "0,0,0,-1,0,";
  row += std::string("\x01\x1b[2J\x7f\xff\r\x00z", 10);
  const std::string path = dir.Write("u.csv", std::string(kHeader) + row + "\n");
  const std::string msg = LoadError(path);
  ExpectOneCleanLine(msg);
  EXPECT_TRUE(Contains(msg, "\\x01\\x1b[2J\\x7f\\xff\\x0d\\x00z")) << msg;
}

TEST(InputsCsvEcho, CarriageReturnInsideAHeaderIsEscaped) {
  TempDir dir;
  const std::string path = dir.Write("u.csv", "t,a,b\rdcol,dped,F\n0,0,0,-1,0,50\n");
  const std::string msg = LoadError(path);
  ExpectOneCleanLine(msg);
  EXPECT_TRUE(Contains(msg, "'t,a,b\\x0ddcol,dped,F'")) << msg;
}
