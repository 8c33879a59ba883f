#pragma once
// Shared helpers for the tests that run the snakesim program itself
// (SNAKESIM_BINARY, SNAKESIM_TEST_TMP come from tests/CMakeLists.txt):
// a scratch folder per test, running the binary with its stdout/stderr
// captured, and small file helpers.
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace snakesim::clitest {

/// The program's exit codes (apps/main.cpp): ok, other error, bad input, a run or cases that did not complete.
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitIncomplete = 3;

/// 3 links, 0.1 s: a run of a few milliseconds.
inline constexpr const char* kShort = R"(name: short_run
robot: {links: 3}
gait: {type: serpenoid, alpha: 0.3, speed: 0.2}
run: {duration: 0.1}
output: {rate: 100}
)";

/// A fresh folder SNAKESIM_TEST_TMP/suite/TestSuite.TestName, so ctest may
/// run the tests in parallel.
inline std::filesystem::path scratch(const std::string& suite) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(SNAKESIM_TEST_TMP) / suite / fmt::format("{}.{}", info->test_suite_name(), info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The whole file (empty when it does not exist).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `s` quoted for the shell.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline void writeFile(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

inline size_t countLines(const std::string& s) {
  size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

struct CliResult {
  int code = -1;  // the exit status; -1 when the program did not exit normally
  std::string out, err;
  double wall_s = 0.0;
};

/// Runs the binary in `cwd` with `args` (already quoted as needed) and stdin
/// from /dev/null. Its stdout and stderr go through two files in `cwd` that
/// are removed again, so the folder holds only what the program wrote.
inline CliResult runCli(const std::filesystem::path& cwd, const std::string& args) {
  const std::filesystem::path out = cwd / "stdout.txt", err = cwd / "stderr.txt";
  const std::string cmd = fmt::format("cd {} && {} {} > {} 2> {} < /dev/null", quote(cwd.string()),
                                      quote(SNAKESIM_BINARY), args, quote(out.string()), quote(err.string()));
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace snakesim::clitest
