// Searches: golden-section on functions with a known optimum and a bracket
// that does not bracket; NLopt's methods reaching a known optimum within
// their budget (with a constraint for COBYLA and ISRES); the same on real
// scenarios (a loose check), best.yaml runnable and reproducing its case,
// resume replaying the same evaluations, bad input refused before anything.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/search.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

// above sqrt(machine epsilon): near an optimum f changes by (dx)^2, below round-off for dx < 1e-8
constexpr double kGoldenTol = 1e-6;
constexpr double kLocalTol = 1e-3;    // local methods on a smooth bowl, 200 evaluations
constexpr double kGlobalTol = 2e-2;   // CRS2 and ISRES, 3000 evaluations

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SNAKESIM_TEST_TMP) / "search_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(GoldenSection, FindsAKnownMaximumAndMinimum) {
  int calls = 0;
  const auto r = goldenSectionSearch([&](double x) { ++calls; return 1.0 - (x - 0.3) * (x - 0.3); }, 0.0, 1.0, kGoldenTol, true);
  EXPECT_TRUE(r.bracketed);
  EXPECT_NEAR(r.x, 0.3, kGoldenTol);
  EXPECT_NEAR(r.fx, 1.0, kGoldenTol * kGoldenTol);
  EXPECT_EQ(r.evaluations, calls);
  // each step shrinks the bracket by 1/phi: 4 + ceil(log(1e-8) / log(0.618)) evaluations
  EXPECT_EQ(r.evaluations, 4 + static_cast<int>(std::ceil(std::log(kGoldenTol) / std::log((std::sqrt(5.0) - 1.0) / 2.0))));
  EXPECT_LT(r.final_width, kGoldenTol);
  const auto m = goldenSectionSearch([](double x) { return std::cosh(x - 2.5); }, -1.0, 4.0, kGoldenTol, false);
  EXPECT_NEAR(m.x, 2.5, kGoldenTol);
}

TEST(GoldenSection, ABracketThatDoesNotBracketStopsAfterFourEvaluations) {
  const auto r = goldenSectionSearch([](double x) { return x; }, 0.0, 1.0, 1e-6, true);
  EXPECT_FALSE(r.bracketed);
  EXPECT_EQ(r.evaluations, 4);
  EXPECT_EQ(r.x, 1.0);  // the best point evaluated: the end
  EXPECT_THROW(goldenSectionSearch([](double x) { return x; }, 1.0, 1.0, 1e-6, true), std::invalid_argument);
}

OptimiseProblem bowl(int budget) {
  OptimiseProblem p;
  p.lower = {-1.0, -1.0};
  p.upper = {1.0, 1.0};
  p.start = {0.9, 0.9};
  p.objective = [](const std::vector<double>& x) { return (x[0] - 0.2) * (x[0] - 0.2) + 10.0 * (x[1] + 0.3) * (x[1] + 0.3); };
  p.budget = budget;
  p.xtol_fraction = 1e-7;
  return p;
}

TEST(Nlopt, EveryMethodReachesTheKnownOptimumWithinItsBudget) {
  for (const auto m : {OptimiseMethod::Bobyqa, OptimiseMethod::NelderMead, OptimiseMethod::Cobyla}) {
    const OptimiseOutcome out = optimise(m, bowl(200));
    EXPECT_LE(out.evaluations, 200) << optimiseMethodName(m);
    EXPECT_NEAR(out.x[0], 0.2, kLocalTol) << optimiseMethodName(m);
    EXPECT_NEAR(out.x[1], -0.3, kLocalTol) << optimiseMethodName(m);
  }
  for (const auto m : {OptimiseMethod::Crs2Lm, OptimiseMethod::Isres}) {
    const OptimiseOutcome out = optimise(m, bowl(3000));
    EXPECT_LE(out.evaluations, 3000) << optimiseMethodName(m);
    EXPECT_NEAR(out.x[0], 0.2, kGlobalTol) << optimiseMethodName(m);
    EXPECT_NEAR(out.x[1], -0.3, kGlobalTol) << optimiseMethodName(m);
  }
}

TEST(Nlopt, ConstraintsMoveTheOptimumToTheBoundary) {
  for (const auto m : {OptimiseMethod::Cobyla, OptimiseMethod::Isres}) {
    OptimiseProblem p = bowl(m == OptimiseMethod::Cobyla ? 300 : 5000);
    p.constraints = {[](const std::vector<double>& x) { return 0.5 - x[0]; }};  // x0 >= 0.5
    const OptimiseOutcome out = optimise(m, p);
    const double tol = m == OptimiseMethod::Cobyla ? kLocalTol : kGlobalTol;
    EXPECT_NEAR(out.x[0], 0.5, tol) << optimiseMethodName(m);
    EXPECT_NEAR(out.x[1], -0.3, tol) << optimiseMethodName(m);
  }
  OptimiseProblem p = bowl(10);
  p.constraints = {[](const std::vector<double>& x) { return x[0]; }};
  EXPECT_THROW(optimise(OptimiseMethod::Bobyqa, p), std::invalid_argument);
}

TEST(Nlopt, TheSameSeedGivesTheSameSequence) {
  std::vector<double> a, b;
  OptimiseProblem p = bowl(60);
  p.objective = [&](const std::vector<double>& x) { a.push_back(x[0]); return x[0] * x[0] + x[1] * x[1]; };
  optimise(OptimiseMethod::Isres, p);
  p.objective = [&](const std::vector<double>& x) { b.push_back(x[0]); return x[0] * x[0] + x[1] * x[1]; };
  optimise(OptimiseMethod::Isres, p);
  EXPECT_EQ(a, b);
}

// ---- on scenarios ------------------------------------------------------------------

// 6 links, 0.5 s: a few ms an evaluation
const char* kShort = R"(name: short_search
robot: {links: 6, link_length: 0.08, link_mass: 0.1}
environment: {ground: {model: viscous, c_t: 1, c_n: 5.5}}
gait: {type: serpenoid, alpha: 0.4, speed: 0.3, K_n: 1}
integrator: {method: rk4, dt: 1.0e-3}
run: {duration: 0.5}
output: {rate: 10}
)";

TEST(ScenarioSearch, GoldenSectionBeatsAGridAndResumesToTheSameTable) {
  const fs::path dir = scratch("golden");
  std::ofstream(dir / "s.yaml") << kShort;
  SearchOptions o;
  o.key = "gait.alpha";
  o.bracket_lo = 0.1;
  o.bracket_hi = 1.5;
  o.tol = 1e-3;
  o.metric = "forward_velocity_m_per_s";
  o.maximise = true;
  o.out_dir = (dir / "out").string();
  const SearchResult res = runGoldenSectionSearch((dir / "s.yaml").string(), o);
  ASSERT_TRUE(res.bracketed);
  ASSERT_GE(res.best, 0);
  const int m = metricIndex(o.metric, "");
  const double best = res.cases[res.best].metric_values[m];
  // a coarse grid over the bracket does no better (loose: the grid may straddle the optimum)
  std::vector<Scenario> grid;
  for (int i = 0; i <= 14; ++i)
    grid.push_back(loadScenario((dir / "s.yaml").string(), {parseOverride(fmt::format("gait.alpha={}", 0.1 + 0.1 * i))}));
  for (const auto& cr : runCases(grid, 2)) EXPECT_GE(best, cr.metrics.forward_velocity_m_per_s - 1e-9);
  // best.yaml is a runnable scenario reproducing its case bit for bit
  const Scenario again = loadScenario((dir / "out" / "best.yaml").string());
  EXPECT_EQ(runCases({again}, 1)[0].metrics.forward_velocity_m_per_s, best);
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "search.json"));
  EXPECT_EQ(j["best"]["evaluation"].get<int>(), res.best + 1);
  // resume: every evaluation read back, the same table
  const std::string runs = slurp(dir / "out" / "runs.csv");
  o.folder_mode = FolderMode::Resume;
  const SearchResult back = runGoldenSectionSearch((dir / "s.yaml").string(), o);
  EXPECT_EQ(back.resumed, static_cast<int>(res.cases.size()));
  EXPECT_EQ(slurp(dir / "out" / "runs.csv"), runs);
  o.bracket_hi = 1.4;
  EXPECT_THROW(runGoldenSectionSearch((dir / "s.yaml").string(), o), InputError);
}

TEST(ScenarioSearch, BobyqaImprovesOnItsStartWithinBudgetAndWritesBestYaml) {
  const fs::path dir = scratch("bobyqa");
  std::ofstream(dir / "s.yaml") << kShort;
  SearchOptions o;
  o.keys = {parseKeyBounds("gait.alpha=0.1:1.5"), parseKeyBounds("gait.speed=0.1:0.5")};
  o.metric = "forward_velocity_m_per_s";
  o.maximise = true;
  o.method = OptimiseMethod::Bobyqa;
  o.budget = 25;
  o.out_dir = (dir / "out").string();
  const SearchResult res = runOptimisation((dir / "s.yaml").string(), o);
  EXPECT_LE(static_cast<int>(res.cases.size()), o.budget);
  ASSERT_GE(res.best, 0);
  const int m = metricIndex(o.metric, "");
  // the first evaluation is the middle of the box; the best beats it clearly
  EXPECT_EQ(res.points[0], (std::vector<double>{0.8, 0.3}));
  EXPECT_GT(res.cases[res.best].metric_values[m], 1.1 * res.cases[0].metric_values[m]);
  const Scenario again = loadScenario((dir / "out" / "best.yaml").string());
  EXPECT_EQ(runCases({again}, 1)[0].metric_values[m], res.cases[res.best].metric_values[m]);
  // a constraint on another metric holds at the best (ISRES, seeded)
  SearchOptions c = o;
  c.method = OptimiseMethod::Isres;
  c.budget = 40;
  c.out_dir = (dir / "isres").string();
  const double cap = 0.5 * res.cases[res.best].metric_values[metricIndex("average_power_W", "")];
  c.constraints = {parseConstraint(fmt::format("average_power_W<={}", cap))};
  const SearchResult cr = runOptimisation((dir / "s.yaml").string(), c);
  ASSERT_GE(cr.best, 0);
  EXPECT_LE(cr.cases[cr.best].metric_values[metricIndex("average_power_W", "")], cap);
}

void expectBad(const std::function<void()>& f, const std::string& start, const fs::path& out) {
  try {
    f();
    ADD_FAILURE() << "no error: " << start;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(start, 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(out)) << start;
}

TEST(ScenarioSearch, BadInputIsRefusedBeforeAnythingRuns) {
  const fs::path dir = scratch("bad");
  std::ofstream(dir / "s.yaml") << kShort;
  const std::string file = (dir / "s.yaml").string();
  const fs::path out = dir / "out";
  SearchOptions o;
  o.metric = "forward_velocity_m_per_s";
  o.out_dir = out.string();
  o.keys = {parseKeyBounds("gait.alpha=0.1:1.5")};
  o.budget = 0;
  expectBad([&] { runOptimisation(file, o); }, "--budget: 0 evaluations", out);
  o.budget = 5;
  o.constraints = {parseConstraint("average_power_W<=0.5")};
  expectBad([&] { runOptimisation(file, o); }, "--constraint: method bobyqa takes no constraints", out);
  o.constraints.clear();
  o.keys = {parseKeyBounds("gait.alpah=0.1:1.5")};
  expectBad([&] { runOptimisation(file, o); }, "--key: gait.alpah: unknown key", out);
  o.keys = {parseKeyBounds("gait.alpha=0.1:1.5"), parseKeyBounds("gait.alpha=0.2:1.5")};
  expectBad([&] { runOptimisation(file, o); }, "--key: gait.alpha: is given twice", out);
  o.keys = {parseKeyBounds("robot.link_length=-1:1")};
  expectBad([&] { runOptimisation(file, o); }, "--key: robot.link_length: ", out);
  o.keys = {parseKeyBounds("gait.alpha=0.1:1.5")};
  o.metric = "speed";
  expectBad([&] { runOptimisation(file, o); }, "--maximise: speed: unknown metric", out);
  expectBad([&] { parseKeyBounds("gait.alpha=1.5:0.1"); }, "--key: gait.alpha: lower bound 1.5 is not below upper bound 0.1", out);
  expectBad([&] { parseConstraint("average_power_W<0.5"); }, "--constraint: expected metric<=value", out);
  expectBad([&] { parseConstraint("power<=0.5"); }, "--constraint: power: unknown metric", out);
  SearchOptions g;
  g.key = "gait.alpha";
  g.metric = "forward_velocity_m_per_s";
  g.out_dir = out.string();
  g.bracket_lo = 1.0;
  g.bracket_hi = 0.5;
  expectBad([&] { runGoldenSectionSearch(file, g); }, "--bracket: 1,0.5 is not an interval", out);
}

// issue 18 item 6: an integer key (robot.links, schema type integer
// 2..100000) is refused by both searches before any case runs, naming the
// key, its type and why; nothing is written.
TEST(ScenarioSearch, IntegerKeysAreRefusedBeforeAnyCase) {
  const fs::path dir = scratch("integer");
  std::ofstream(dir / "s.yaml") << kShort;
  const std::string file = (dir / "s.yaml").string();
  const fs::path out = dir / "out";
  SearchOptions g;
  g.key = "robot.links";
  g.bracket_lo = 4;
  g.bracket_hi = 12;
  g.metric = "forward_velocity_m_per_s";
  g.out_dir = out.string();
  expectBad([&] { runGoldenSectionSearch(file, g); },
            "--key: robot.links: is an integer key (schema type integer 2..100000): golden-section search searches a "
            "continuous interval",
            out);
  SearchOptions o;
  o.keys = {parseKeyBounds("gait.alpha=0.1:1.5"), parseKeyBounds("robot.links=4:12")};
  o.metric = "forward_velocity_m_per_s";
  o.budget = 6;
  o.out_dir = out.string();
  expectBad([&] { runOptimisation(file, o); },
            "--key: robot.links: is an integer key (schema type integer 2..100000): bobyqa (NLopt) searches a "
            "continuous interval",
            out);
  // a real key beside it is still searched
  o.keys = {parseKeyBounds("gait.alpha=0.1:1.5")};
  o.budget = 3;
  const SearchResult res = runOptimisation(file, o);
  ASSERT_EQ(static_cast<int>(res.cases.size()), 3);
  for (const auto& c : res.cases) EXPECT_TRUE(c.completed) << c.failure;
}

// paper 000's gain study (issue 12 item 4): a stair run that does not get
// over the stair has no climbing speed (NaN), so a search on it never picks
// one. The stair's position is searched over 2 s runs: behind the tail
// (x0 + width < 0) the run counts as climbed from the start, ahead of the
// head it cannot climb in 2 s; the best must be a climbing case.
TEST(ScenarioSearch, AStairRunThatDoesNotClimbIsNeverTheBest) {
  const fs::path dir = scratch("stair");
  SearchOptions o;
  o.key = "environment.terrain.stair.x0";
  o.bracket_lo = -0.4;
  o.bracket_hi = 0.47;
  o.tol = 0.05;
  o.metric = "climbing_speed_m_per_s";
  o.maximise = true;
  o.overrides = {parseOverride("run.duration=2"), parseOverride("output.rate=20")};
  o.out_dir = (dir / "out").string();
  const SearchResult res = runGoldenSectionSearch(std::string(SNAKESIM_SOURCE_DIR) + "/experiments/paper000_stair.yaml", o);
  const int climbed = metricIndex("climbed", ""), speed = metricIndex(o.metric, "");
  int not_climbed = 0;
  for (const auto& cr : res.cases) {
    // (a stair over the robot's start pushes it out; such a case may fail, and then has no metrics)
    if (!cr.completed) continue;
    // no climbing speed exactly where it did not climb
    EXPECT_EQ(std::isnan(cr.metric_values[speed]), cr.metric_values[climbed] == 0.0);
    not_climbed += cr.metric_values[climbed] == 0.0;
  }
  ASSERT_GT(not_climbed, 0) << "the test needs cases that do not climb";
  ASSERT_GE(res.best, 0);
  EXPECT_EQ(res.cases[res.best].metric_values[climbed], 1.0);
  EXPECT_TRUE(std::isfinite(res.cases[res.best].metric_values[speed]));
}

}  // namespace
}  // namespace snakesim
