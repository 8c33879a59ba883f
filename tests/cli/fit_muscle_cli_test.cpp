// `snakesim fit-muscle DATA.csv --out DIR` (issue 11 item 6): recovers the
// coefficients of exact synthetic data, and bad data exit 2 with one line
// FILE:LINE: COLUMN: what, writing nothing.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "snakesim/actuators/pneumatic_muscle.hpp"

#include "cli/cli_util.hpp"

namespace {

namespace fs = std::filesystem;

// exact data: both fits return the generating coefficients to round-off of the CSV's 17 digits
constexpr double kCoefTol = 1e-6;
constexpr double kGravity = 9.81;

using namespace snakesim::clitest;  // runCli, slurp, quote, ... (cli_util.hpp)

fs::path scratch() { return snakesim::clitest::scratch("fit_muscle_cli_test"); }

// Isotonic rows (hung weights 0-500 g, 20-200 kPa, paper 003 sec. 5) from
// coefficients that differ from the paper's, in a shuffled column order.
std::string syntheticCsv(const snakesim::MuscleForceModel& m) {
  std::string csv = "# synthetic isotonic data\nlength_m,force_N,pressure_Pa\n";
  for (int g = 0; g <= 500; g += 100)
    for (int kpa = 20; kpa <= 200; kpa += 30) {
      const double F = g * 1e-3 * kGravity, P = kpa * 1e3;
      csv += fmt::format("{:.17g},{:.17g},{:.17g}\n", snakesim::muscleLengthAtForce(m, F, P), F, P);
    }
  return csv;
}

TEST(CliFitMuscle, RecoversTheCoefficientsOfExactData) {
  const fs::path dir = scratch();
  snakesim::MuscleForceModel truth;
  truth.a = 0.06;
  truth.b = 4.3;
  truth.c = 0.01;
  truth.d = 0.08;
  std::ofstream(dir / "data.csv") << syntheticCsv(truth);
  const CliResult r = runCli(dir, "fit-muscle data.csv --out fit");
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("NRMSE"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir / "fit" / "muscle_fit.csv"));
  const auto j = nlohmann::json::parse(slurp(dir / "fit" / "muscle_fit.json"));
  for (const char* est : {"two_stage", "nonlinear"}) {
    EXPECT_NEAR(j[est]["a_per_N"].get<double>(), truth.a, kCoefTol) << est;
    EXPECT_NEAR(j[est]["b"].get<double>(), truth.b, kCoefTol) << est;
    EXPECT_NEAR(j[est]["c_per_N"].get<double>(), truth.c, kCoefTol) << est;
    EXPECT_NEAR(j[est]["d"].get<double>(), truth.d, kCoefTol) << est;
  }
}

TEST(CliFitMuscle, BadDataExitTwoNamingFileLineColumn) {
  const fs::path dir = scratch();
  const std::string good = syntheticCsv(snakesim::MuscleForceModel{});
  struct Case {
    const char* label;
    std::string csv;
    std::string message;  // stderr starts with "snakesim: error: " + this
  };
  std::string zero_pressure = good;
  // line 4 (comment, header, row 1, row 2): the second row's pressure
  {
    std::istringstream in(good);
    std::string line, out;
    for (int k = 1; std::getline(in, line); ++k) {
      if (k == 4) line = line.substr(0, line.rfind(',')) + ",0";
      out += line + "\n";
    }
    zero_pressure = out;
  }
  const Case cases[] = {
      {"missing column", "force_N,pressure_Pa\n1,2\n", "data.csv:1: length_m: missing column"},
      {"zero pressure", zero_pressure, "data.csv:4: pressure_Pa: must be > 0"},
      {"not a number", "force_N,pressure_Pa,length_m\nabc,1000,0.05\n", "data.csv:2: force_N: "},
  };
  for (const auto& c : cases) {
    std::ofstream(dir / "data.csv") << c.csv;
    const CliResult r = runCli(dir, "fit-muscle data.csv --out fit");
    EXPECT_EQ(r.code, kExitBadInput) << c.label << ": " << r.err;
    EXPECT_EQ(r.err.rfind("snakesim: error: " + c.message, 0), 0u) << c.label << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.label << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "fit")) << c.label << ": nothing is written";
  }
  const CliResult missing = runCli(dir, "fit-muscle nope.csv --out fit");
  EXPECT_EQ(missing.code, kExitBadInput) << missing.err;
  EXPECT_EQ(missing.err.rfind("snakesim: error: nope.csv", 0), 0u) << missing.err;
}

}  // namespace
