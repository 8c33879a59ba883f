// The study commands of the snakesim program (issue 18 item 6): integer
// keys refused by search and optimise before anything runs, and the count
// of failed evaluations.
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.hpp"

namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;

using namespace snakesim::clitest;  // runCli, slurp, quote, ... (cli_util.hpp)

fs::path scratch() { return snakesim::clitest::scratch("studies_cli_test"); }

// 3 links, 0.1 s: a run of a few milliseconds.
const char* kShort = R"(name: short_run
robot: {links: 3}
gait: {type: serpenoid, alpha: 0.3, speed: 0.2}
run: {duration: 0.1}
output: {rate: 100}
)";

// The last line of stderr.
std::string lastLine(const std::string& err) {
  std::string s = err;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const size_t nl = s.rfind('\n');
  return nl == std::string::npos ? s : s.substr(nl + 1);
}

// ---- item 6: integer keys ---------------------------------------------------------

TEST(CliIntegerKeys, SearchAndOptimiseRefuseThemBeforeAnyCase) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  const std::vector<std::pair<std::string, std::string>> calls = {
      {"search s.yaml --key robot.links --bracket 4,12 --maximise forward_velocity_m_per_s --out out",
       "snakesim: error: --key: robot.links: is an integer key (schema type integer 2..100000): golden-section search "
       "searches a continuous interval"},
      {"optimise s.yaml --key robot.links=4:12 --maximise forward_velocity_m_per_s --budget 6 --out out",
       "snakesim: error: --key: robot.links: is an integer key (schema type integer 2..100000): bobyqa (NLopt) "
       "searches a continuous interval"},
      {"optimise s.yaml --method neldermead --key gait.alpha=0.2:0.6 --key robot.links=4:12 "
       "--maximise forward_velocity_m_per_s --out out",
       "snakesim: error: --key: robot.links: is an integer key (schema type integer 2..100000): neldermead (NLopt) "
       "searches a continuous interval"}};
  for (const auto& [args, message] : calls) {
    const CliResult r = runCli(dir, args);
    EXPECT_EQ(r.code, kExitBadInput) << args << "\n" << r.err;
    // one line, and nothing written: no output folder, no case
    EXPECT_EQ(countLines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << args;
  }
}

TEST(CliIntegerKeys, OptimiseSaysHowManyEvaluationsFailed) {
  const fs::path dir = scratch();
  // viscous friction above about 1e4 1/s at a 1 ms RK4 step diverges: the
  // middle of the box (1e5) and the points near it fail
  writeFile(dir / "s.yaml", "name: tiny\nrobot: {links: 3}\nenvironment: {ground: {model: viscous}}\n"
                            "gait: {type: serpenoid, alpha: 0.3, speed: 0.2}\n"
                            "integrator: {dt: 1.0e-3}\nrun: {duration: 0.3}\n");
  const CliResult r = runCli(dir, "optimise s.yaml --key environment.ground.c_n=1:2.0e5 --maximise "
                                  "forward_velocity_m_per_s --budget 6 --out out");
  ASSERT_NE(r.code, kExitBadInput) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "optimise.json"));
  const int failed = j["failed"].get<int>(), evaluations = j["evaluations"].get<int>();
  ASSERT_GT(failed, 0) << r.out;
  EXPECT_NE(r.out.find(fmt::format("{} evaluations (0 read back by --resume, {} failed)", evaluations, failed)),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find(fmt::format("snakesim: warning: {} of {} evaluations did not complete", failed, evaluations)),
            std::string::npos)
      << r.err;
}

}  // namespace
