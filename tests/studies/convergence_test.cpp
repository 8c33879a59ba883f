// Convergence studies: the ladder analysis on synthetic ladders (observed
// order, Richardson estimate, cheapest passing rung, NaN rungs), and real
// ladders through runConvergenceText (RK4 order 4 and semi-implicit Euler
// order 1 on a smooth scenario, a diverging rung as a row, --resume, an
// outer reference, the checks before anything runs).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/convergence.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// exact synthetic ladders: only round-off separates the analysis from the formula
constexpr double kSyntheticTol = 1e-9;
// a real ladder in its asymptotic range: the observed order within this of the method's
constexpr double kOrderTol = 0.25;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SNAKESIM_TEST_TMP) / "convergence_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// v_k = 1 + c h_k^p on h_k = h0 / ratio^k
std::vector<std::vector<double>> powerLadder(int n, double ratio, double p, double c) {
  std::vector<std::vector<double>> v;
  for (int k = 0; k < n; ++k) v.push_back({1.0 + c * std::pow(std::pow(ratio, -k), p)});
  return v;
}

TEST(AnalyseLadder, ObservedOrderIsTheRatioOfSuccessiveDifferences) {
  // halving ladders of order 4 and 1, and a tolerance ladder (ratio 10) of order 1
  for (const auto& [ratio, p] : {std::pair{2.0, 4.0}, std::pair{2.0, 1.0}, std::pair{10.0, 1.0}, std::pair{10.0, 0.7}}) {
    const auto a = analyseLadder({"m"}, powerLadder(5, ratio, p, 0.3), ratio, 1e-4, 1e-9);
    const auto& mc = a.metrics[0];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(mc.order[k], p, kSyntheticTol) << "ratio " << ratio << " rung " << k;
    EXPECT_TRUE(std::isnan(mc.order[3]));
    EXPECT_TRUE(std::isnan(mc.order[4]));
    EXPECT_NEAR(mc.observed_order, p, kSyntheticTol);
    // Richardson: the finest rung's true error c h_4^p, relative to its value
    const double truth = 0.3 * std::pow(std::pow(ratio, -4), p) / (1.0 + 0.3 * std::pow(std::pow(ratio, -4), p));
    EXPECT_NEAR(mc.finest_error_estimate / truth, 1.0, 1e-6) << "ratio " << ratio << " p " << p;
  }
}

TEST(AnalyseLadder, DifferencesAreToTheFinestAndRelativeWithTheFloor) {
  const std::vector<std::vector<double>> v = {{2.0, 1e-12}, {1.5, 3e-12}, {1.0, 2e-12}};
  const auto a = analyseLadder({"big", "tiny"}, v, 2.0, 1e-4, 1e-9);
  EXPECT_DOUBLE_EQ(a.metrics[0].difference[0], 1.0);
  EXPECT_DOUBLE_EQ(a.metrics[0].relative[1], 0.5);
  // |ref| = 2e-12 is below the floor 1e-9: the difference 1e-12 is divided by 1e-9
  EXPECT_NEAR(a.metrics[1].relative[0], 1e-3, 1e-15);
  EXPECT_DOUBLE_EQ(a.max_relative[0], 1.0);
  // a constant metric has no order (0 / 0), and no estimate
  const auto c = analyseLadder({"c"}, {{3.0}, {3.0}, {3.0}}, 2.0, 1e-4, 1e-9);
  EXPECT_TRUE(std::isnan(c.metrics[0].observed_order));
  EXPECT_TRUE(std::isnan(c.metrics[0].finest_error_estimate));
  EXPECT_EQ(c.cheapest, 0);
}

TEST(AnalyseLadder, CheapestIsTheFirstRungFromWhichEveryCheckedRungPasses) {
  // relative differences 3e-4 (fails), 5e-5 (passes), 2e-4 (fails), 1e-5 (passes), reference
  const std::vector<std::vector<double>> v = {{1.0003}, {1.00005}, {1.0002}, {1.00001}, {1.0}};
  const auto a = analyseLadder({"m"}, v, 2.0, 1e-4, 1e-9);
  EXPECT_EQ(a.passes, (std::vector<bool>{false, true, false, true, false}));
  EXPECT_EQ(a.checked, (std::vector<bool>{true, true, true, true, false}));
  // rung 1 passes by chance: rung 2 after it does not, so the cheapest is 3
  EXPECT_EQ(a.cheapest, 3);
  // every metric must pass: a second metric failing rung 3 leaves none
  const std::vector<std::vector<double>> w = {{1.0003, 1.0}, {1.00005, 1.0}, {1.0002, 1.0}, {1.00001, 1.01}, {1.0, 1.0}};
  EXPECT_EQ(analyseLadder({"a", "b"}, w, 2.0, 1e-4, 1e-9).cheapest, -1);
  // all within tol: the coarsest rung
  EXPECT_EQ(analyseLadder({"m"}, {{1.00002}, {1.00001}, {1.0}}, 2.0, 1e-4, 1e-9).cheapest, 0);
  // the finest alone (the reference) is never a converged result
  EXPECT_EQ(analyseLadder({"m"}, {{2.0}, {1.5}, {1.0}}, 2.0, 1e-4, 1e-9).cheapest, -1);
}

TEST(AnalyseLadder, ANaNFailsItsRungAndANaNReferenceFailsAll) {
  const auto a = analyseLadder({"m"}, {{kNaN}, {1.00001}, {1.000001}, {1.0}}, 2.0, 1e-4, 1e-9);
  EXPECT_FALSE(a.passes[0]);
  EXPECT_TRUE(std::isnan(a.max_relative[0]));
  EXPECT_TRUE(std::isnan(a.metrics[0].order[0]));
  EXPECT_EQ(a.cheapest, 1);
  const auto b = analyseLadder({"m"}, {{1.0}, {1.0}, {kNaN}}, 2.0, 1e-4, 1e-9);
  EXPECT_EQ(b.cheapest, -1);
  EXPECT_FALSE(b.passes[0]);
}

TEST(AnalyseLadder, AnOuterReferenceChecksEveryRungTheFinestIncluded) {
  const std::vector<double> ref = {1.0};
  const auto a = analyseLadder({"m"}, {{1.001}, {1.0002}, {1.00005}}, 10.0, 1e-4, 1e-9, ref);
  EXPECT_EQ(a.checked, (std::vector<bool>{true, true, true}));
  EXPECT_EQ(a.passes, (std::vector<bool>{false, false, true}));
  EXPECT_EQ(a.cheapest, 2);
  EXPECT_THROW(analyseLadder({"m", "n"}, {{1.0}}, 2.0, 1e-4, 1e-9), std::invalid_argument);
}

// 4 links on viscous ground: smooth right-hand side, so the methods show their order
const char* kSmooth = R"(name: smooth
robot: {links: 4, link_length: 0.1, link_mass: 0.1}
environment: {ground: {model: viscous, c_t: 1, c_n: 5.5}}
gait: {type: serpenoid, alpha: 0.4, speed: 0.2}
integrator: {method: rk4, dt: 5.0e-3}
run: {duration: 1}
output: {rate: 100}
)";

ConvergenceOptions options(const fs::path& out, const std::string& method) {
  ConvergenceOptions o;
  o.overrides = {parseOverride("integrator.method=" + method)};
  o.metrics = {"com_displacement_m", "forward_velocity_m_per_s"};
  o.out_dir = out.string();
  return o;
}

TEST(Convergence, Rk4ShowsOrderFourAndSemiImplicitEulerOrderOne) {
  const fs::path dir = scratch("orders");
  for (const auto& [method, p] : {std::pair{"rk4", 4.0}, std::pair{"semi_implicit_euler", 1.0}}) {
    const ConvergenceResult r = runConvergenceText(kSmooth, "smooth.yaml", options(dir / method, method));
    ASSERT_EQ(r.rungs.size(), 4u);
    EXPECT_EQ(r.ladder, LadderKind::kStep);
    EXPECT_DOUBLE_EQ(r.rungs[1].setting, 2.5e-3);
    EXPECT_EQ(r.rungs[3].steps, 1600);
    for (const auto& mc : r.analysis.metrics) EXPECT_NEAR(mc.observed_order, p, kOrderTol) << method << " " << mc.name;
    // the files say the same
    const auto j = readJson(dir / method / "convergence.json");
    EXPECT_NEAR(j["observed_order"]["com_displacement_m"].get<double>(), p, kOrderTol);
    EXPECT_EQ(j["reference"]["checked"], false);
    EXPECT_EQ(j["rungs"].size(), 4u);
    EXPECT_GT(j["rungs"][3]["cpu_time_s"].get<double>(), 0.0);
    EXPECT_TRUE(fs::exists(dir / method / "convergence.csv"));
    EXPECT_TRUE(fs::exists(dir / method / "runs.csv"));
  }
}

TEST(Convergence, ADivergingRungIsARowWithItsFailure) {
  const fs::path dir = scratch("diverging");
  // c_n 5000 1/s: RK4 is unstable at 2 ms and 1 ms, stable from 0.5 ms
  const std::string text =
      "name: stiff\nrobot: {links: 4, link_length: 0.1, link_mass: 0.1}\n"
      "environment: {ground: {model: viscous, c_t: 1, c_n: 5000}}\n"
      "gait: {type: serpenoid, alpha: 0.4, speed: 0.2}\nintegrator: {method: rk4, dt: 2.0e-3}\n"
      "run: {duration: 0.2}\noutput: {rate: 100}\n";
  ConvergenceOptions o;
  o.out_dir = (dir / "out").string();
  o.rungs = 5;
  const ConvergenceResult r = runConvergenceText(text, "stiff.yaml", o);
  ASSERT_EQ(r.rungs.size(), 5u);
  EXPECT_FALSE(r.rungs[0].completed);
  EXPECT_NE(r.rungs[0].failure.find("diverged"), std::string::npos) << r.rungs[0].failure;
  EXPECT_TRUE(r.rungs[4].completed);
  EXPECT_FALSE(r.analysis.passes[0]);
  const auto j = readJson(dir / "out" / "convergence.json");
  EXPECT_EQ(j["rungs"][0]["completed"], false);
  EXPECT_TRUE(j["rungs"][0]["max_relative_difference"].is_null());
  EXPECT_NE(j["rungs"][0]["failure"].get<std::string>().find("diverged"), std::string::npos);
}

TEST(Convergence, ResumeReadsTheRungsBackAndGivesTheSameAnalysis) {
  const fs::path dir = scratch("resume");
  ConvergenceOptions o = options(dir / "out", "rk4");
  const ConvergenceResult first = runConvergenceText(kSmooth, "smooth.yaml", o);
  o.folder_mode = FolderMode::Resume;
  const ConvergenceResult again = runConvergenceText(kSmooth, "smooth.yaml", o);
  EXPECT_EQ(again.resumed, 4);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(again.rungs[k].steps, first.rungs[k].steps);
    EXPECT_EQ(again.rungs[k].cpu_time_s, first.rungs[k].cpu_time_s);
    EXPECT_EQ(again.analysis.metrics[0].values[k], first.analysis.metrics[0].values[k]);
  }
  // a fresh run into the used folder is refused
  o.folder_mode = FolderMode::Fresh;
  EXPECT_THROW(runConvergenceText(kSmooth, "smooth.yaml", o), InputError);
}

TEST(Convergence, TheRunsTableIsTheSameBytesForAnyJobs) {
  const fs::path dir = scratch("jobs");
  std::string tables[2];
  for (int jobs : {1, 2}) {
    ConvergenceOptions o = options(dir / std::to_string(jobs), "rk4");
    o.jobs = jobs;
    runConvergenceText(kSmooth, "smooth.yaml", o);
    std::ifstream in(dir / std::to_string(jobs) / "runs.csv", std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    tables[jobs - 1] = text.str();
  }
  EXPECT_FALSE(tables[0].empty());
  EXPECT_EQ(tables[0], tables[1]);
}

TEST(Convergence, AToleranceLadderAgainstAnOuterReference) {
  const fs::path dir = scratch("outer");
  ConvergenceOptions fixed = options(dir / "rk4", "rk4");
  fixed.start = 2.5e-3;
  runConvergenceText(kSmooth, "smooth.yaml", fixed);
  ConvergenceOptions dp = options(dir / "dp", "dormand_prince");
  dp.start = 1e-4;
  dp.rungs = 3;
  dp.reference_dir = (dir / "rk4").string();
  const ConvergenceResult r = runConvergenceText(kSmooth, "smooth.yaml", dp);
  EXPECT_EQ(r.ladder, LadderKind::kTolerance);
  EXPECT_DOUBLE_EQ(r.ratio, 10.0);
  EXPECT_DOUBLE_EQ(r.rungs[2].setting, 1e-6);
  // atol keeps its ratio to rtol (the default atol 1e-8 against the default rtol 1e-6)
  EXPECT_DOUBLE_EQ(r.rungs[2].atol, 1e-8);
  EXPECT_TRUE(r.analysis.checked[2]);
  const auto ref = readJson(dir / "rk4" / "convergence.json");
  EXPECT_EQ(r.reference_values[0], ref["rungs"][3]["metrics"]["com_displacement_m"]["value"].get<double>());
}

TEST(Convergence, AMetricTheReferenceLeftOutUndefinedFailsEveryRungInsteadOfThrowing) {
  const fs::path dir = scratch("outer_undefined");
  ConvergenceOptions fixed;
  fixed.out_dir = (dir / "rk4").string();
  runConvergenceText(kSmooth, "smooth.yaml", fixed);
  // the reference study as if energy per distance had been undefined on all its rungs
  const fs::path ref_json = dir / "rk4" / "convergence.json";
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(std::ifstream(ref_json));
  j["metrics_undefined"] = {"energy_per_distance_J_per_m"};
  for (auto& r : j["rungs"]) r["metrics"].erase("energy_per_distance_J_per_m");
  std::ofstream(ref_json) << j.dump(2);
  ConvergenceOptions dp;
  dp.overrides = {parseOverride("integrator.method=dormand_prince")};
  dp.rungs = 3;
  dp.reference_dir = (dir / "rk4").string();
  dp.out_dir = (dir / "dp").string();
  const ConvergenceResult r = runConvergenceText(kSmooth, "smooth.yaml", dp);
  ASSERT_EQ(r.reference_values.size(), defaultConvergenceMetrics().size());
  EXPECT_TRUE(std::isnan(r.reference_values[1]));
  EXPECT_EQ(r.analysis.cheapest, -1);
  EXPECT_NE(r.note.find("no rung can be checked"), std::string::npos) << r.note;
}

TEST(Convergence, BadInputIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = scratch("bad");
  auto refuses = [&](ConvergenceOptions o, const std::string& option) {
    o.out_dir = (dir / "out").string();
    try {
      runConvergenceText(kSmooth, "smooth.yaml", o);
      ADD_FAILURE() << option << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), option) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "out")) << option;
  };
  ConvergenceOptions o;
  o.ladder = LadderKind::kTolerance;  // rk4 has no tolerance
  refuses(o, "--ladder");
  o = {};
  o.metrics = {"no_such_metric"};
  refuses(o, "--metrics");
  o = {};
  o.tol = 0.0;
  refuses(o, "--tol");
  o.tol = 1.5;
  refuses(o, "--tol");
  o = {};
  o.rungs = 2;
  refuses(o, "--rungs");
  o = {};
  o.start = 4e-3;  // 2.5 steps per 10 ms row
  refuses(o, "--dt");
  o = {};
  o.overrides = {parseOverride("integrator.dt=1e-3")};
  refuses(o, "--set");
  o = {};
  o.reference_dir = (dir / "nowhere").string();
  refuses(o, "--reference");
  EXPECT_THROW(parseMetricList("forward_velocity_m_per_s,,average_power_W"), InputError);
  EXPECT_EQ(parseMetricList(" average_power_W , climbed").size(), 2u);
}

}  // namespace
}  // namespace snakesim
