// A Taguchi study on a short scenario: the files, ANOVA adding up, the
// confirmation run equal to a direct run of the optimum, the exact S/N shift
// of a mass factor (everything scales with the link mass), resume, and bad
// input refused before anything runs or is written.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/study_table.hpp"
#include "snakesim/studies/taguchi_study.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

// the S/N shift of a mass factor is exact up to round-off in the sums of the run
constexpr double kScalingTolerance_dB = 1e-9;
constexpr double kSsTolerance = 1e-9;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SNAKESIM_TEST_TMP) / "taguchi_study_test" / name;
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

// 6 links, 0.3 s: a few ms a run
const char* kShort = R"(name: short_taguchi
robot: {links: 6, link_length: 0.08, link_mass: 0.1}
environment: {ground: {model: viscous, c_t: 1, c_n: 5.5}}
gait: {type: serpenoid, alpha: 0.4, speed: 0.16, K_n: 1}
integrator: {method: rk4, dt: 1.0e-3}
run: {duration: 0.3}
output: {rate: 10}
)";

TaguchiOptions paperLikeOptions(const fs::path& out) {
  TaguchiOptions opt;
  opt.factors = {parseFactor("gait.K_n=1,2"), parseFactor("robot.link_length=0.08,0.10,0.12,0.14"),
                 parseFactor("robot.link_mass=0.10, 0.12, 0.14, 0.16"), parseFactor("gait.alpha=[0.4,0.5,0.6,0.7]")};
  opt.response = "energy_per_distance_J_per_m";
  opt.goal = SnGoal::Smaller;
  opt.array = "L32";  // paper 002's array (the smallest for these factors is L16(4^4 2^3))
  opt.out_dir = out.string();
  opt.jobs = 2;
  return opt;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(TaguchiStudy, L32StudyWritesItsFilesAndTheAnalysisHolds) {
  const fs::path dir = scratch("l32");
  std::ofstream(dir / "s.yaml") << kShort;
  const TaguchiOptions opt = paperLikeOptions(dir / "out");
  const TaguchiResult res = runTaguchi((dir / "s.yaml").string(), opt);
  ASSERT_TRUE(res.analysed) << res.analysis_note;
  EXPECT_EQ(res.array.name, "L32(2^1 4^9)");
  EXPECT_EQ(res.columns, (std::vector<int>{0, 1, 2, 3}));
  // paper 002's 32 runs are 32 distinct parameter sets: none is reused
  EXPECT_EQ(res.design.cases(), 32);
  EXPECT_EQ(res.run.cases.size(), 32u);
  for (const char* f : {"design.csv", "runs.csv", "anova.csv", "main_effects.csv", "optimum.json", "timings.csv"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  // design.csv row 29 is paper 002's: K_n 2, l 0.14, m 0.1, alpha 0.6
  std::istringstream design(slurp(dir / "out" / "design.csv"));
  std::string line;
  for (int i = 0; i <= 29; ++i) std::getline(design, line);
  EXPECT_EQ(line.rfind("29,2,2,4,0.14,1,0.1,3,0.6,", 0), 0u) << line;
  // ANOVA on S/N: the SS add up to the total, 21 error DF (18 pooled + 3)
  double ss = 0.0;
  for (size_t i = 0; i + 1 < res.anova_sn.rows.size(); ++i) ss += res.anova_sn.rows[i].ss;
  EXPECT_NEAR(ss, res.anova_sn.rows.back().ss, kSsTolerance * res.anova_sn.rows.back().ss);
  EXPECT_EQ(res.anova_sn.rows[4].df, 21);
  // main effects: four levels of l, each mean over 8 runs
  EXPECT_EQ(res.effects[1].factor, "robot.link_length");
  EXPECT_EQ(res.effects[1].count, (std::vector<int>{8, 8, 8, 8}));
  // the confirmation run is the optimum run directly
  std::vector<Override> ovs;
  for (size_t f = 0; f < opt.factors.size(); ++f)
    ovs.push_back(parseOverride(opt.factors[f].key + "=" + opt.factors[f].values[res.prediction.levels[f]]));
  const Scenario sc = loadScenario((dir / "s.yaml").string(), ovs);
  const auto direct = runCases({sc}, 1);
  EXPECT_EQ(direct[0].metrics.energy_per_distance_J_per_m, res.confirmed_response);
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "optimum.json"));
  EXPECT_EQ(j["confirmed"]["response"].get<double>(), res.confirmed_response);
  EXPECT_EQ(j["optimum"]["robot.link_mass"]["value"].get<double>(), 0.1);  // the lightest links are best
  EXPECT_NEAR(j["predicted"]["sn_dB"].get<double>(), res.prediction.predicted_sn, 0.0);
}

TEST(TaguchiStudy, MassShiftsTheSnByExactlyTwentyLogM) {
  // m and K_n on an L4 (columns A and B: a full factorial): every run at m = 0.16 is its twin at
  // m = 0.1 scaled, so the m effect is the scaling alone
  const fs::path dir = scratch("mass");
  std::ofstream(dir / "s.yaml") << kShort;
  TaguchiOptions opt;
  opt.factors = {parseFactor("robot.link_mass=0.1,0.16"), parseFactor("gait.K_n=1,2")};
  opt.response = "energy_per_distance_J_per_m";
  const TaguchiResult res = runTaguchi((dir / "s.yaml").string(), opt);
  ASSERT_TRUE(res.analysed);
  EXPECT_EQ(res.array.name, "L4(2^3)");
  EXPECT_EQ(res.columns, (std::vector<int>{0, 1}));
  EXPECT_NEAR(res.effects[0].mean_sn[1] - res.effects[0].mean_sn[0], -20.0 * std::log10(1.6), kScalingTolerance_dB);
}

TEST(TaguchiStudy, ResumeReadsBackAndGivesTheSameFiles) {
  const fs::path dir = scratch("resume");
  std::ofstream(dir / "s.yaml") << kShort;
  TaguchiOptions opt = paperLikeOptions(dir / "out");
  opt.factors.resize(2);
  runTaguchi((dir / "s.yaml").string(), opt);
  const std::string runs = slurp(dir / "out" / "runs.csv"), anova = slurp(dir / "out" / "anova.csv");
  // the same study again: refused without --resume, read back with it
  EXPECT_THROW(runTaguchi((dir / "s.yaml").string(), opt), InputError);
  opt.folder_mode = FolderMode::Resume;
  opt.jobs = 1;
  const TaguchiResult again = runTaguchi((dir / "s.yaml").string(), opt);
  EXPECT_EQ(again.run.resumed, again.design.cases());
  EXPECT_EQ(slurp(dir / "out" / "runs.csv"), runs);
  EXPECT_EQ(slurp(dir / "out" / "anova.csv"), anova);
  // another factor list is another study
  opt.factors[1] = parseFactor("robot.link_length=0.08,0.12,0.14,0.16");
  try {
    runTaguchi((dir / "s.yaml").string(), opt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds another study: factors differs"), std::string::npos) << e.what();
  }
}

TEST(TaguchiStudy, TheReadmeExampleRunsEachCaseOnceAndItsAnovaHasTheirDf) {
  // K_n (2 levels) and alpha (4): the smallest array is L8(4^1 2^4), the full factorial; L32 (forced, as
  // the old choice was) has the same 8 parameter sets 4 times each, and none is simulated twice
  const fs::path dir = scratch("readme");
  std::ofstream(dir / "s.yaml") << kShort;
  TaguchiOptions opt;
  opt.factors = {parseFactor("gait.K_n=1,2"), parseFactor("gait.alpha=0.4,0.5,0.6,0.7")};
  opt.response = "energy_per_distance_J_per_m";
  opt.jobs = 2;
  opt.out_dir = (dir / "l8").string();
  const TaguchiResult l8 = runTaguchi((dir / "s.yaml").string(), opt);
  opt.array = "L32";
  opt.out_dir = (dir / "l32").string();
  const TaguchiResult l32 = runTaguchi((dir / "s.yaml").string(), opt);
  ASSERT_TRUE(l8.analysed && l32.analysed);
  EXPECT_EQ(l8.array.name, "L8(4^1 2^4)");
  EXPECT_EQ(l32.array.runs(), 32);
  // 8 simulations each: runs.csv has one row per simulated case; design.csv one per run of the array
  for (const auto* r : {&l8, &l32}) {
    EXPECT_EQ(r->design.cases(), 8);
    EXPECT_EQ(r->run.cases.size(), 8u);
    EXPECT_EQ(r->run.completed, 8);
  }
  EXPECT_EQ(lines(slurp(dir / "l32" / "runs.csv")).size(), 9u);
  EXPECT_EQ(lines(slurp(dir / "l32" / "journal.csv")).size(), lines(slurp(dir / "l8" / "journal.csv")).size());
  const auto design = lines(slurp(dir / "l32" / "design.csv"));
  ASSERT_EQ(design.size(), 33u);
  EXPECT_EQ(design[0], "run,gait.K_n_level,gait.K_n,gait.alpha_level,gait.alpha,case_run,energy_per_distance_J_per_m,sn_dB");
  // runs 1-4 of L32 are one parameter set (K_n 1, alpha 0.4): runs 2-4 reuse run 1's case
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(design[r].rfind(std::to_string(r) + ",1,1,1,0.4,1,", 0), 0u) << design[r];
  const auto runs = lines(slurp(dir / "l32" / "runs.csv"));
  EXPECT_NE(runs[0].find(",array_runs,"), std::string::npos) << runs[0];
  EXPECT_NE(runs[1].find(",1 2 3 4,"), std::string::npos) << runs[1];
  // the ANOVA: 7 DF over the cases, 1 + 3 for the factors, 3 for the error, the same on both arrays
  for (const auto* t : {&l8.anova_sn, &l32.anova_sn, &l8.anova_response, &l32.anova_response}) {
    ASSERT_EQ(t->rows.size(), 4u);
    EXPECT_EQ(t->rows[0].df, 1);
    EXPECT_EQ(t->rows[1].df, 3);
    EXPECT_EQ(t->rows[2].df, 3);
    EXPECT_EQ(t->rows[3].df, 7);
  }
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(l32.anova_sn.rows[i].ss, l8.anova_sn.rows[i].ss, kSsTolerance * l8.anova_sn.rows[3].ss);
    if (i < 2) {
      ASSERT_TRUE(l8.anova_sn.rows[i].f && l32.anova_sn.rows[i].f);
      EXPECT_NEAR(*l32.anova_sn.rows[i].f, *l8.anova_sn.rows[i].f, 1e-9 * *l8.anova_sn.rows[i].f);
      EXPECT_NEAR(*l32.anova_sn.rows[i].p, *l8.anova_sn.rows[i].p, 1e-9);
    }
  }
  EXPECT_NE(l32.anova_sn.pooled_note.find("32 runs but 8 distinct parameter sets"), std::string::npos)
      << l32.anova_sn.pooled_note;
  // the main effects are over the 8 cases: 4 per level of K_n, 2 per level of alpha
  EXPECT_EQ(l32.effects[0].count, (std::vector<int>{4, 4}));
  EXPECT_EQ(l32.effects[1].count, (std::vector<int>{2, 2, 2, 2}));
}

TEST(TaguchiStudy, PoolNamesThePooledFactorsInAnovaCsv) {
  const fs::path dir = scratch("pool");
  std::ofstream(dir / "s.yaml") << kShort;
  TaguchiOptions opt;
  // three 2-level factors on L4: no error DF, so no F or p unless a factor is pooled
  opt.factors = {parseFactor("gait.K_n=1,2"), parseFactor("gait.alpha=0.4,0.6"), parseFactor("robot.link_mass=0.1,0.12")};
  opt.response = "energy_per_distance_J_per_m";
  opt.out_dir = (dir / "plain").string();
  const TaguchiResult plain = runTaguchi((dir / "s.yaml").string(), opt);
  ASSERT_TRUE(plain.analysed);
  EXPECT_EQ(plain.anova_sn.rows[3].df, 0);
  const auto a = lines(slurp(dir / "plain" / "anova.csv"));
  EXPECT_EQ(a[0], "analysis,source,df,ss,ms,f,p,contribution_percent,pooled");
  EXPECT_EQ(a[1].rfind("sn,gait.K_n,1,", 0), 0u);
  EXPECT_NE(a[1].find(",nan,nan,"), std::string::npos) << a[1];
  opt.pool = {"robot.link_mass"};
  opt.out_dir = (dir / "pooled").string();
  const TaguchiResult pooled = runTaguchi((dir / "s.yaml").string(), opt);
  EXPECT_EQ(pooled.anova_sn.rows[3].df, 1);
  ASSERT_TRUE(pooled.anova_sn.rows[0].f.has_value());
  EXPECT_NEAR(*pooled.anova_sn.rows[0].f, pooled.anova_sn.rows[0].ss / pooled.anova_sn.rows[2].ss,
              1e-9 * *pooled.anova_sn.rows[0].f);
  const auto b = lines(slurp(dir / "pooled" / "anova.csv"));
  EXPECT_EQ(b[3].rfind("sn,robot.link_mass,1,", 0), 0u);
  EXPECT_EQ(b[3].substr(b[3].size() - 2), ",1") << b[3];
  EXPECT_EQ(b[1].substr(b[1].size() - 2), ",0") << b[1];
  const auto j = nlohmann::json::parse(slurp(dir / "pooled" / "optimum.json"));
  EXPECT_NE(j["anova_error"]["sn"].get<std::string>().find("pooled factor(s) robot.link_mass (1 DF)"), std::string::npos);
}

void expectBadInput(const TaguchiOptions& opt, const fs::path& file, const std::string& start) {
  try {
    runTaguchi(file.string(), opt);
    ADD_FAILURE() << "no error for " << start;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(start, 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(opt.out_dir)) << start;
}

TEST(TaguchiStudy, BadInputIsOneLineAndNothingIsWritten) {
  const fs::path dir = scratch("bad");
  std::ofstream(dir / "s.yaml") << kShort;
  const fs::path file = dir / "s.yaml";
  for (const auto& [text, start] : std::vector<std::pair<std::string, std::string>>{
           {"gait.alpha=0.4", "--factor: gait.alpha: has 1 level"},
           {"gait.alpha=0.4,0.5,0.4", "--factor: gait.alpha: level 0.4 is given twice"},
           {"gait.alpha=1,2,3,4,5", "--factor: gait.alpha: has 5 levels"},
           {"gait.alpha", "--factor: "}}) {
    try {
      parseFactor(text);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(start, 0), 0u) << e.what();
    }
  }
  TaguchiOptions opt = paperLikeOptions(dir / "out");
  TaguchiOptions o = opt;
  o.factors.push_back(parseFactor("gait.K_n=1,2"));
  expectBadInput(o, file, "--factor: gait.K_n: is given twice");
  o = opt;
  o.factors[0] = parseFactor("gait.K_m=1,2");
  expectBadInput(o, file, "--factor: gait.K_m: unknown key");
  o = opt;
  o.response = "energy_per_meter";
  expectBadInput(o, file, "--response: energy_per_meter: unknown metric");
  o = opt;
  o.array = "L16";
  expectBadInput(o, file, "--array: L16: L16(2^15) has 0 column(s) of 4 or more levels");
  o = opt;
  o.array = "";
  for (int i = 0; i < 7; ++i) o.factors.push_back(parseFactor("gait.x" + std::to_string(i) + "=1,2,3,4"));
  expectBadInput(o, file, "--factor: no standard array holds 1 of 2 levels, 10 of 4 levels");
  o = opt;
  o.pool = {"gait.speed"};
  expectBadInput(o, file, "--pool: gait.speed: is not a factor");
  o = opt;
  o.pool = {"gait.K_n", "robot.link_length", "robot.link_mass", "gait.alpha"};
  expectBadInput(o, file, "--pool: pools every factor");
  o = opt;
  o.goal = SnGoal::Nominal;
  expectBadInput(o, file, "--target: ");
  o = opt;
  o.overrides = {parseOverride("gait.alpha=0.5")};
  expectBadInput(o, file, "--factor: gait.alpha: is also given with --set");
}

}  // namespace
}  // namespace snakesim
