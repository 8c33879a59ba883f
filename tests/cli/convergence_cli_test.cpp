// `snakesim convergence`: bad input is one line and exit 2 with nothing
// written; a ladder with a diverging rung is a table, not a crash; exit 0
// when a rung passes, 3 when none does.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_util.hpp"

namespace snakesim::clitest {
namespace {

namespace fs = std::filesystem;

constexpr int kBadInput = 2;
constexpr int kNoPassingRung = 3;

const char* kScenario = R"(name: smooth
robot: {links: 4, link_length: 0.1, link_mass: 0.1}
environment: {ground: {model: viscous, c_t: 1, c_n: 5.5}}
gait: {type: serpenoid, alpha: 0.4, speed: 0.2}
integrator: {method: rk4, dt: 5.0e-3}
run: {duration: 0.5}
output: {rate: 100}
)";

TEST(ConvergenceCli, BadInputIsOneLineExitTwoAndNothingWritten) {
  const fs::path dir = scratch("convergence_cli");
  writeFile(dir / "s.yaml", kScenario);
  const std::pair<const char*, const char*> cases[] = {
      {"--metrics no_such_metric", "--metrics"},
      {"--ladder rtol", "--ladder"},
      {"--ladder sideways", "--ladder"},
      {"--tol 0", "--tol"},
      {"--tol -1e-4", "--tol"},
      {"--tol abc", "--tol"},
      {"--rungs 1", "--rungs"},
      {"--dt 4e-3", "--dt"},
      {"--rtol 1e-6", "--rtol"},
      {"--reference nowhere", "--reference"},
  };
  for (const auto& [args, option] : cases) {
    const CliResult r = runCli(dir, fmt::format("convergence s.yaml --out out {}", args));
    EXPECT_EQ(r.code, kBadInput) << args << ": " << r.err;
    EXPECT_EQ(countLines(r.err), 1u) << args << ": " << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
    EXPECT_FALSE(fs::exists(dir / "out")) << args;
  }
}

TEST(ConvergenceCli, WritesTheTableAndExitsByTheVerdict) {
  const fs::path dir = scratch("convergence_cli");
  writeFile(dir / "s.yaml", kScenario);
  // RK4 from 5 ms on a smooth problem: converged to 1e-4 from the first rung
  const CliResult ok = runCli(dir, "convergence s.yaml --out rk4 --metrics com_displacement_m");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("reference (not checked)"), std::string::npos) << ok.out;
  const auto j = nlohmann::json::parse(slurp(dir / "rk4" / "convergence.json"));
  EXPECT_EQ(j["cheapest"]["rung"], 0);
  // semi-implicit Euler, first order: not within 1e-6 of its finest rung
  const CliResult none =
      runCli(dir, "convergence s.yaml --out sie --set integrator.method=semi_implicit_euler --tol 1e-6");
  EXPECT_EQ(none.code, kNoPassingRung) << none.err;
  EXPECT_NE(none.out.find("no checked rung"), std::string::npos) << none.out;
  EXPECT_TRUE(nlohmann::json::parse(slurp(dir / "sie" / "convergence.json"))["cheapest"].is_null());
  // a used folder is refused, --resume reads the rungs back
  EXPECT_EQ(runCli(dir, "convergence s.yaml --out rk4 --metrics com_displacement_m").code, kBadInput);
  const CliResult again = runCli(dir, "convergence s.yaml --out rk4 --metrics com_displacement_m --resume");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("4 read back by --resume"), std::string::npos) << again.out;
}

}  // namespace
}  // namespace snakesim::clitest
