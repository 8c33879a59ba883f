// The study commands of the snakesim program (issue 18 items 6, 8, 9):
// integer keys refused by search and optimise before anything runs, --resume
// comparing settings by value and reading a study whose process is gone as
// interrupted, and progress lines when stderr is a file (--progress).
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


using namespace snakesim::clitest;  // runCli, slurp, quote, ... (cli_util.hpp)

fs::path scratch() { return snakesim::clitest::scratch("studies_cli_test"); }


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

// ---- item 8: resume by value, a killed study reads interrupted -------------------

TEST(CliResume, SettingsAreComparedByValue) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  const std::string search = "search s.yaml --key gait.alpha --bracket 0.2,1.2 --tol 0.1 --maximise "
                             "forward_velocity_m_per_s --out out ";
  ASSERT_EQ(runCli(dir, search + "--set run.duration=0.1 --set 'initial.pose=[0,0,0]'").code, kExitOk);
  // the same values written otherwise: the same study, every evaluation read back
  const CliResult same = runCli(dir, search + "--set run.duration=0.10 --set 'initial.pose=[0.0, 0.0, 0.0]' --resume");
  EXPECT_EQ(same.code, kExitOk) << same.err;
  const auto j = nlohmann::json::parse(slurp(dir / "out" / "search.json"));
  EXPECT_EQ(j["resumed"], j["evaluations"]);
  // another value is another study
  const CliResult other = runCli(dir, search + "--set run.duration=0.2 --set 'initial.pose=[0,0,0]' --resume");
  EXPECT_EQ(other.code, kExitBadInput);
  EXPECT_NE(other.err.find("holds another study: overrides differs"), std::string::npos) << other.err;
  // a sweep's list values too: [0.0, 0, 0] is [0, 0.0, 0.0]
  const std::string sweep = "sweep s.yaml --grid 'initial.pose=[[0, 0, 0], [0.1, 0, 0]]' --out sw";
  ASSERT_EQ(runCli(dir, sweep).code, kExitOk);
  const CliResult list =
      runCli(dir, "sweep s.yaml --grid 'initial.pose=[[0.0, 0, 0.0], [0.10, 0.0, 0]]' --out sw --resume");
  EXPECT_EQ(list.code, kExitOk) << list.err;
  EXPECT_NE(list.out.find("(2 read back by --resume)"), std::string::npos) << list.out;
  const CliResult list_other =
      runCli(dir, "sweep s.yaml --grid 'initial.pose=[[0, 0, 0], [0.2, 0, 0]]' --out sw --resume");
  EXPECT_EQ(list_other.code, kExitBadInput) << list_other.err;
}

// Starts `snakesim ARGS` in `cwd` with stdout and stderr to files there; returns its pid.
pid_t startCli(const fs::path& cwd, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(127);
    if (!std::freopen("child.out", "w", stdout) || !std::freopen("child.err", "w", stderr)) _exit(127);
    std::vector<char*> argv = {const_cast<char*>(SNAKESIM_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SNAKESIM_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

TEST(CliResume, AKilledStudyReadsInterruptedInTheMessagesAndTheReport) {
  const fs::path dir = scratch();
  // 0.5 s a case or so: the search is killed while it runs
  writeFile(dir / "s.yaml", "name: slow\nrobot: {links: 12}\ngait: {type: serpenoid, alpha: 0.3, speed: 0.2}\n"
                            "integrator: {method: rk4, dt: 1.0e-4}\nrun: {duration: 3}\noutput: {rate: 10}\n");
  const pid_t pid = startCli(dir, {"search", "s.yaml", "--key", "gait.alpha", "--bracket", "0.2,0.6", "--tol", "1e-6",
                                   "--maximise", "forward_velocity_m_per_s", "--out", "out"});
  // wait for the study to start (study.json written), then kill it
  for (int i = 0; i < 600 && !fs::exists(dir / "out" / "study.json"); ++i) usleep(10000);
  ASSERT_TRUE(fs::exists(dir / "out" / "study.json"));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const auto study = nlohmann::json::parse(slurp(dir / "out" / "study.json"));
  ASSERT_EQ(study["status"], "running");  // as the killed process left it
  const std::string gone = fmt::format("interrupted: its process {} on host ", pid);
  // the used-folder message names it interrupted
  const CliResult fresh = runCli(dir, "search s.yaml --key gait.alpha --bracket 0.2,0.6 --tol 1e-6 --maximise "
                                      "forward_velocity_m_per_s --out out");
  EXPECT_EQ(fresh.code, kExitBadInput);
  EXPECT_NE(fresh.err.find("is a used output folder (a search study, " + gone), std::string::npos) << fresh.err;
  // the report says it was interrupted (runs.csv is written when a study ends)
  const CliResult report = runCli(dir, "report out");
  EXPECT_EQ(report.code, kExitError);
  EXPECT_NE(report.err.find("the search study was interrupted (its process " + std::to_string(pid)), std::string::npos)
      << report.err;
  EXPECT_NE(report.err.find("--resume"), std::string::npos) << report.err;
}

TEST(CliResume, TheReportOfAResumedStudyLeftRunningSaysInterrupted) {
  const fs::path dir = scratch();
  writeFile(dir / "s.yaml", kShort);
  ASSERT_EQ(runCli(dir, "search s.yaml --key gait.alpha --bracket 0.2,1.2 --tol 0.1 --maximise "
                        "forward_velocity_m_per_s --out out")
                .code,
            kExitOk);
  // study.json as a resumed run killed mid-way leaves it: running, by a process that is gone
  auto study = nlohmann::ordered_json::parse(slurp(dir / "out" / "study.json"));
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  int status = 0;
  waitpid(dead, &status, 0);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  study["status"] = "running";
  study["process"] = {{"pid", dead}, {"host", host}};
  writeFile(dir / "out" / "study.json", study.dump(2));
  const CliResult report = runCli(dir, "report out");
  ASSERT_EQ(report.code, kExitOk) << report.err;
  const std::string page = slurp(dir / "out" / "report.html");
  EXPECT_NE(page.find("study.json says running, but the study was interrupted: its process " + std::to_string(dead)),
            std::string::npos);
  EXPECT_NE(page.find("\"status\":\"interrupted\""), std::string::npos);
}

// ---- item 9: progress off a terminal ----------------------------------------------

// The lines of stderr that start with `prefix`.
std::vector<std::string> linesStarting(const std::string& err, const std::string& prefix) {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) lines.push_back(line);
  return lines;
}

TEST(CliProgress, LinesWhenStderrIsAFileNoneWithNever) {
  const fs::path dir = scratch();
  // 1 s simulated at 1e-4 s: some tenths of a second of wall time
  writeFile(dir / "s.yaml", "name: p\nrobot: {links: 8}\ngait: {type: serpenoid, alpha: 0.3, speed: 0.2}\n"
                            "integrator: {method: rk4, dt: 1.0e-4}\nrun: {duration: 1}\noutput: {rate: 10}\n");
  struct Case {
    std::string args, prefix, last;
  };
  const std::vector<Case> cases = {
      {"run s.yaml --out r1", "run: ", "run: 100% (1 of 1 s simulated"},
      {"sweep s.yaml --grid gait.alpha=[0.3,0.4] --jobs 1 --out sw", "study: ", "study: 2/2 cases done, 0 failed, 100%"},
      {"taguchi s.yaml --factor gait.alpha=0.3,0.4 --factor gait.speed=0.1,0.2 --response forward_velocity_m_per_s "
       "--goal larger --jobs 1 --out tg",
       "study: ", "study: 4/4 cases done, 0 failed, 100%"},
      {"search s.yaml --key gait.alpha --bracket 0.2,1.2 --tol 0.15 --maximise forward_velocity_m_per_s --out se",
       "search: ", "search: "},
  };
  for (const auto& c : cases) {
    for (const char* mode : {"always", "auto"}) {
      fs::remove_all(dir / c.args.substr(c.args.rfind(' ') + 1));
      // stderr is a file (runCli): plain lines, no carriage returns
      const CliResult r = runCli(dir, c.args + " --progress " + mode + " --progress-interval 0.001");
      ASSERT_EQ(r.code, kExitOk) << c.args << "\n" << r.err;
      const auto lines = linesStarting(r.err, c.prefix);
      EXPECT_GE(lines.size(), 2u) << c.args << " " << mode << "\n" << r.err;
      EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
      ASSERT_FALSE(lines.empty());
      EXPECT_EQ(lines.back().rfind(c.last, 0), 0u) << lines.back();
    }
    fs::remove_all(dir / c.args.substr(c.args.rfind(' ') + 1));
    const CliResult never = runCli(dir, c.args + " --progress never --progress-interval 0.001");
    ASSERT_EQ(never.code, kExitOk) << never.err;
    EXPECT_TRUE(linesStarting(never.err, c.prefix).empty()) << never.err;
  }
  // auto at the default interval (10 s): a short run leaves a log quiet; always shows its start and end
  const CliResult quiet = runCli(dir, "run s.yaml --out r2 --progress auto");
  EXPECT_TRUE(linesStarting(quiet.err, "run: ").empty()) << quiet.err;
  const CliResult ends = runCli(dir, "run s.yaml --out r3 --progress always");
  const auto end_lines = linesStarting(ends.err, "run: ");
  ASSERT_EQ(end_lines.size(), 2u) << ends.err;
  EXPECT_EQ(end_lines.back().rfind("run: 100%", 0), 0u) << ends.err;
  // a mode or an interval that is not one: bad input
  EXPECT_EQ(runCli(dir, "run s.yaml --out r4 --progress sometimes").code, kExitBadInput);
  EXPECT_EQ(runCli(dir, "run s.yaml --out r4 --progress-interval 0").code, kExitBadInput);
  EXPECT_FALSE(fs::exists(dir / "r4"));
}

}  // namespace
