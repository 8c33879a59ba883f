// Fitting paper 003's force-pressure-length model (eqs 34-37): recovery of
// known coefficients from synthetic noisy isotonic + isometric data, and one
// clear error line per bad input file.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "snakesim/actuators/muscle_fit.hpp"

namespace snakesim {
namespace {

constexpr double kSigmaBound = 4.0;        // estimates within 4 standard errors of the truth
constexpr double kRelBound = 0.10;         // and within 10 % (paper-sized data set)
constexpr double kNoiseFreeTol = 1e-8;     // relative, exact data
constexpr double kLengthNoise_m = 0.2e-3;  // isotonic length readings, 0.2 mm
constexpr double kForceNoise_N = 0.3;      // isometric load cell readings

// Isotonic rows: weights 0..500 g in 100 g steps (paper sec. 5.2.2), 10..200 kPa; isometric rows at 60 mm.
std::string syntheticCsv(const MuscleForceModel& m, double length_noise, double force_noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nL(0.0, length_noise > 0 ? length_noise : 1.0), nF(0.0, force_noise > 0 ? force_noise : 1.0);
  std::ostringstream s;
  s << "# synthetic muscle data\npressure_Pa,length_m,force_N,note\n";
  for (int g = 0; g <= 5; ++g) {
    const double F = 0.1 * g * 9.81;
    for (double P = 10e3; P <= 200e3 + 1; P += 10e3)
      s << fmt::format("{:.9g},{:.9g},{:.9g},isotonic\n", P,
                       muscleLengthAtForce(m, F, P) + (length_noise > 0 ? nL(rng) : 0.0), F);
  }
  for (double P = 20e3; P <= 200e3 + 1; P += 20e3) {
    const double F = muscleForceUnclamped(m, 0.060, P) + (force_noise > 0 ? nF(rng) : 0.0);
    s << fmt::format("{:.9g},{:.9g},{:.9g},isometric\n", P, 0.060, std::max(0.0, F));
  }
  return s.str();
}

void expectRecovered(const MuscleFitEstimate& e, const MuscleForceModel& truth, const char* which) {
  const double est[4] = {e.model.a, e.model.b, e.model.c, e.model.d};
  const double se[4] = {e.se_a, e.se_b, e.se_c, e.se_d};
  const double tru[4] = {truth.a, truth.b, truth.c, truth.d};
  const char* names[4] = {"a", "b", "c", "d"};
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(std::isfinite(se[k]) && se[k] > 0.0) << which << " " << names[k];
    EXPECT_LT(std::abs(est[k] - tru[k]), kSigmaBound * se[k]) << which << " " << names[k] << " = " << est[k];
    EXPECT_LT(std::abs(est[k] - tru[k]), kRelBound * std::abs(tru[k])) << which << " " << names[k];
  }
}

TEST(MuscleFit, ExactDataGiveThePaperCoefficients) {
  const MuscleForceModel truth;
  const auto fit = fitMuscleModel(parseMuscleCsv(syntheticCsv(truth, 0.0, 0.0, 1), "exact.csv"));
  EXPECT_EQ(fit.levels.size(), 6u);
  for (const auto* e : {&fit.two_stage, &fit.nonlinear}) {
    EXPECT_NEAR(e->model.a, truth.a, kNoiseFreeTol * truth.a);
    EXPECT_NEAR(e->model.b, truth.b, kNoiseFreeTol * truth.b);
    EXPECT_NEAR(e->model.c, truth.c, kNoiseFreeTol * truth.c);
    EXPECT_NEAR(e->model.d, truth.d, kNoiseFreeTol * truth.d);
    EXPECT_LT(e->nrmse, kNoiseFreeTol);
  }
}

TEST(MuscleFit, NoisyDataRecoverKnownCoefficientsWithinTheirStandardErrors) {
  MuscleForceModel truth;
  truth.a = 0.08;
  truth.b = 4.15;
  truth.c = 0.013;
  truth.d = 0.065;
  for (unsigned seed : {3u, 4u, 5u}) {
    const auto fit =
        fitMuscleModel(parseMuscleCsv(syntheticCsv(truth, kLengthNoise_m, kForceNoise_N, seed), "noisy.csv"));
    expectRecovered(fit.two_stage, truth, "two-stage");
    expectRecovered(fit.nonlinear, truth, "nonlinear");
    EXPECT_TRUE(fit.nonlinear.converged);
    // least squares on F cannot do worse on F than the two-stage estimate it starts from
    EXPECT_LE(fit.nonlinear.rmse_N, fit.two_stage.rmse_N * (1.0 + 1e-12));
    EXPECT_GT(fit.nonlinear.nrmse, 0.0);
  }
}

TEST(MuscleFit, WritesCoefficientsAndDataAgainstModel) {
  const auto dir = std::filesystem::path(SNAKESIM_TEST_TMP) / "muscle_fit_out";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(std::filesystem::path(SNAKESIM_TEST_TMP));
  const auto csv = std::filesystem::path(SNAKESIM_TEST_TMP) / "muscle_data.csv";
  std::ofstream(csv) << syntheticCsv(MuscleForceModel{}, kLengthNoise_m, kForceNoise_N, 9);
  const auto fit = fitMuscleFile(csv.string(), dir.string());
  std::ifstream jf(dir / "muscle_fit.json");
  ASSERT_TRUE(jf.good());
  const auto j = nlohmann::json::parse(jf);
  EXPECT_DOUBLE_EQ(j["nonlinear"]["a_per_N"].get<double>(), fit.nonlinear.model.a);
  EXPECT_DOUBLE_EQ(j["two_stage"]["se"]["d"].get<double>(), fit.two_stage.se_d);
  std::ifstream cf(dir / "muscle_fit.csv");
  std::string header;
  std::getline(cf, header);
  EXPECT_EQ(header, "force_N,pressure_Pa,length_m,force_two_stage_N,force_nonlinear_N");
  int rows = 0;
  for (std::string line; std::getline(cf, line);) ++rows;
  EXPECT_EQ(rows, fit.rows);
}

std::string errorOf(const std::string& text, const std::string& file = "lab.csv") {
  try {
    fitMuscleModel(parseMuscleCsv(text, file));
  } catch (const MuscleFitError& e) {
    return e.what();
  }
  return "";
}

TEST(MuscleFit, BadInputGivesFileLineAndColumn) {
  EXPECT_EQ(errorOf("force_N,pressure_Pa\n1,2\n").rfind("lab.csv:1: length_m: missing column", 0), 0u);
  const std::string rows = "force_N,pressure_Pa,length_m\n0,10000,0.06\n0,20000,0.059\n1,10000,0.058\n1,20000,0.057\n";
  EXPECT_EQ(errorOf(rows + "1,0,0.055\n").rfind("lab.csv:6: pressure_Pa: must be > 0", 0), 0u) << errorOf(rows + "1,0,0.055\n");
  EXPECT_EQ(errorOf(rows + "1,-3,0.055\n").rfind("lab.csv:6: pressure_Pa:", 0), 0u);
  EXPECT_EQ(errorOf(rows + "1,30000,abc\n").rfind("lab.csv:6: length_m: not a finite number", 0), 0u);
  EXPECT_EQ(errorOf(rows + "-1,30000,0.05\n").rfind("lab.csv:6: force_N:", 0), 0u);
  EXPECT_EQ(errorOf(rows + "1,30000\n").rfind("lab.csv:6: length_m: missing value", 0), 0u);
  EXPECT_NE(errorOf(rows).find("at least 5"), std::string::npos);
  // one force level only: the two-stage fit needs two
  EXPECT_NE(errorOf("force_N,pressure_Pa,length_m\n0,1e4,0.06\n0,2e4,0.059\n0,3e4,0.058\n0,4e4,0.057\n0,5e4,0.056\n")
                .find("force level"),
            std::string::npos);
  // nothing is written when the input is bad
  const auto dir = std::filesystem::path(SNAKESIM_TEST_TMP) / "muscle_fit_bad";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(std::filesystem::path(SNAKESIM_TEST_TMP));
  const auto csv = std::filesystem::path(SNAKESIM_TEST_TMP) / "muscle_bad.csv";
  std::ofstream(csv) << rows << "1,0,0.055\n";
  EXPECT_THROW(fitMuscleFile(csv.string(), dir.string()), MuscleFitError);
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_THROW(readMuscleCsv("/nonexistent/muscle.csv"), MuscleFitError);
}

}  // namespace
}  // namespace snakesim
