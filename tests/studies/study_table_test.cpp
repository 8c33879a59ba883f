// Studies that lose nothing: the study folder (a used folder is refused
// unless --resume or --force, --resume of another study is refused, a torn
// journal line is dropped), and the snakesim program killed by SIGKILL or
// stopped by SIGTERM mid-sweep and resumed to the table of an uninterrupted
// run, bitwise, with the same table for --jobs 1 and 2.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/study_table.hpp"
#include "snakesim/studies/sweep.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

// how long a test waits for the child to finish some cases before it gives up
constexpr auto kWaitForCases = std::chrono::seconds(120);
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 128 + SIGTERM;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SNAKESIM_TEST_TMP) / "study_table_test" / name;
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

int countLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

StudyIdentity identity(const std::string& grid) {
  return StudyIdentity{"sweep", "s.yaml", "name: x\n", nlohmann::ordered_json{{"grid", grid}}};
}

// ---- the folder ---------------------------------------------------------------------

TEST(StudyFolder, AUsedFolderIsRefusedUnlessResumedOrForced) {
  const fs::path dir = scratch("used");
  const std::vector<std::string> cols = {"case", "x"};
  {
    StudyTable t((dir / "out").string(), "results.csv", cols, identity("a"), FolderMode::Fresh);
    t.append(0, {"0", "1.5"}, 0.1);
    t.append(2, {"2", "x,\"y\""}, 0.2);  // quoted fields round-trip
  }
  std::ofstream(dir / "out" / "mine.txt") << "not the study's";
  try {
    StudyTable t((dir / "out").string(), "results.csv", cols, identity("a"), FolderMode::Fresh);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--out: " + (dir / "out").string() + ": is a used output folder", 0), 0u)
        << e.what();
  }
  {
    StudyTable t((dir / "out").string(), "results.csv", cols, identity("a"), FolderMode::Resume);
    EXPECT_EQ(t.resumedCount(), 2);
    EXPECT_TRUE(t.has(0));
    EXPECT_FALSE(t.has(1));
    ASSERT_NE(t.row(2), nullptr);
    EXPECT_EQ((*t.row(2))[1], "x,\"y\"");
    t.writeTable("finished");
  }
  EXPECT_EQ(slurp(dir / "out" / "results.csv"), "case,x\n0,1.5\n2,\"x,\"\"y\"\"\"\n");
  // another study: refused, naming what differs, and nothing is changed
  const std::string before = slurp(dir / "out" / "journal.csv");
  try {
    StudyTable t((dir / "out").string(), "results.csv", cols, identity("b"), FolderMode::Resume);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("--resume: " + (dir / "out").string() + ": holds another study: grid differs", 0), 0u) << msg;
  }
  EXPECT_EQ(slurp(dir / "out" / "journal.csv"), before);
  // --force removes the study's files (not others) and starts over
  {
    StudyTable t((dir / "out").string(), "results.csv", cols, identity("b"), FolderMode::Force);
    EXPECT_EQ(t.finishedCount(), 0);
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "results.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "mine.txt"));
  EXPECT_EQ(countLines(slurp(dir / "out" / "journal.csv")), 1);
}

TEST(StudyFolder, ATornJournalLineIsDroppedOnResume) {
  const fs::path dir = scratch("torn");
  const std::vector<std::string> cols = {"case", "x"};
  {
    StudyTable t(dir.string(), "results.csv", cols, identity("a"), FolderMode::Fresh);
    t.append(1, {"1", "10"}, 0.1);
  }
  // a kill in the middle of a write leaves a line without its end
  std::ofstream(dir / "journal.csv", std::ios::app) << "0,0,2";
  {
    StudyTable t(dir.string(), "results.csv", cols, identity("a"), FolderMode::Resume);
    EXPECT_EQ(t.resumedCount(), 1);
    EXPECT_FALSE(t.has(0));
    t.append(0, {"0", "20"}, 0.1);
    t.writeTable("finished");
  }
  EXPECT_EQ(slurp(dir / "results.csv"), "case,x\n0,20\n1,10\n");
}

TEST(StudyFolder, AFileAsTheFolderIsBadInput) {
  const fs::path dir = scratch("file");
  std::ofstream(dir / "f") << "x";
  EXPECT_THROW(StudyTable((dir / "f").string(), "results.csv", {"case"}, identity("a"), FolderMode::Fresh), InputError);
}

// issue 18 item 8: --resume compares the stored settings by value: numbers
// parsed (12 == 12.0, 1e1 == 10), lists entry by entry ([1,2] == [1.0,2.0]);
// a real difference is still refused.
StudyIdentity withSet(const std::string& key, const std::string& value) {
  return StudyIdentity{"search", "s.yaml", "name: x\n",
                       nlohmann::ordered_json{{"overrides", {{{"key", key}, {"value", value}}}}, {"tol", 0.001}}};
}

TEST(StudyFolder, ResumeComparesSettingsByValue) {
  const fs::path dir = scratch("by_value");
  const std::vector<std::string> cols = {"evaluation", "x"};
  const std::string out = (dir / "out").string();
  // run.duration: "12" then the same value written otherwise
  { StudyTable t(out, "runs.csv", cols, withSet("run.duration", "12"), FolderMode::Fresh); }
  for (const char* same : {"12.0", "12", "1.2e1", " 12 "})
    EXPECT_NO_THROW(StudyTable(out, "runs.csv", cols, withSet("run.duration", same), FolderMode::Resume)) << same;
  for (const char* other : {"12.5", "13", "twelve", "[12]", "\"12\""}) {
    try {
      StudyTable t(out, "runs.csv", cols, withSet("run.duration", other), FolderMode::Resume);
      ADD_FAILURE() << "resumed with run.duration=" << other;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("holds another study: overrides differs"), std::string::npos) << e.what();
    }
  }
  // lists: [1,2] is [1.0, 2.0]; a list of another length or value is not
  fs::remove_all(out);
  { StudyTable t(out, "runs.csv", cols, withSet("initial.pose", "[1,2,0]"), FolderMode::Fresh); }
  EXPECT_NO_THROW(StudyTable(out, "runs.csv", cols, withSet("initial.pose", "[1.0, 2.0, 0.0]"), FolderMode::Resume));
  EXPECT_NO_THROW(StudyTable(out, "runs.csv", cols, withSet("initial.pose", "[1, 2.00, 0]"), FolderMode::Resume));
  EXPECT_THROW(StudyTable(out, "runs.csv", cols, withSet("initial.pose", "[1, 2]"), FolderMode::Resume), InputError);
  EXPECT_THROW(StudyTable(out, "runs.csv", cols, withSet("initial.pose", "[1, 2.5, 0]"), FolderMode::Resume),
               InputError);
  // a number stored as JSON (the bracket, tol) compares by value too
  StudyIdentity tol = withSet("initial.pose", "[1,2,0]");
  tol.parameters["tol"] = 1e-3;
  EXPECT_NO_THROW(StudyTable(out, "runs.csv", cols, tol, FolderMode::Resume));
  tol.parameters["tol"] = 2e-3;
  EXPECT_THROW(StudyTable(out, "runs.csv", cols, tol, FolderMode::Resume), InputError);
}

// issue 18 item 8: a study.json left "running" by a process that is gone
// reads "interrupted"; one whose process still runs here is not taken over.
nlohmann::ordered_json readStudy(const fs::path& dir) {
  return nlohmann::ordered_json::parse(slurp(dir / "study.json"));
}

// A pid that named a process a moment ago and names none now (reaped).
pid_t deadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

TEST(StudyFolder, ARunningStudyWhoseProcessIsGoneReadsInterrupted) {
  const fs::path dir = scratch("running");
  const std::vector<std::string> cols = {"case", "x"};
  const fs::path out = dir / "out";
  // a child opens the study and stays alive until killed
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  if (child == 0) {
    {
      StudyTable t(out.string(), "results.csv", cols, identity("a"), FolderMode::Fresh);
      t.append(0, {"0", "1"}, 0.1);
    }
    if (write(ready[1], "x", 1) != 1) _exit(1);
    pause();
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  close(ready[0]);
  close(ready[1]);
  // running, and its process is alive: status running, no --resume or --force
  const auto study = readStudy(out);
  EXPECT_EQ(study["status"], "running");
  EXPECT_EQ(study["process"]["pid"].get<long>(), static_cast<long>(child));
  StudyStatus st = studyStatus(study);
  EXPECT_EQ(st.status, "running");
  EXPECT_TRUE(st.alive);
  for (const FolderMode mode : {FolderMode::Resume, FolderMode::Force}) {
    try {
      StudyTable t(out.string(), "results.csv", cols, identity("a"), mode);
      ADD_FAILURE() << "took over a running study";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("holds a study that is still running (its process " + std::to_string(child)),
                std::string::npos)
          << e.what();
    }
  }
  // killed: interrupted, in the used-folder message too, and --resume goes on
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  st = studyStatus(readStudy(out));
  EXPECT_EQ(st.status, "interrupted");
  EXPECT_FALSE(st.alive);
  EXPECT_NE(st.why.find("its process " + std::to_string(child) + " on host "), std::string::npos) << st.why;
  EXPECT_NE(st.why.find(" is gone"), std::string::npos) << st.why;
  try {
    StudyTable t(out.string(), "results.csv", cols, identity("a"), FolderMode::Fresh);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a used output folder (a sweep study, interrupted: its process"),
              std::string::npos)
        << e.what();
  }
  {
    StudyTable t(out.string(), "results.csv", cols, identity("a"), FolderMode::Resume);
    EXPECT_EQ(t.resumedCount(), 1);
  }
  // the pid alive but another process (another start time): interrupted
  auto other = readStudy(out);
  other["process"]["pid"] = static_cast<long>(getppid());
  other["process"]["start_ticks"] = 1;
  EXPECT_EQ(studyStatus(other).status, "interrupted");
  EXPECT_NE(studyStatus(other).why.find("another process"), std::string::npos);
  // the pid dead: interrupted; another boot: interrupted
  auto dead = readStudy(out);
  dead["process"]["pid"] = static_cast<long>(deadPid());
  EXPECT_EQ(studyStatus(dead).status, "interrupted");
  auto reboot = readStudy(out);
  reboot["process"]["boot_id"] = "not-this-boot";
  EXPECT_EQ(studyStatus(reboot).status, "interrupted");
  // another host cannot be checked: running, and it says so
  auto elsewhere = readStudy(out);
  elsewhere["process"]["host"] = "not-this-host.example";
  EXPECT_EQ(studyStatus(elsewhere).status, "running");
  EXPECT_FALSE(studyStatus(elsewhere).alive);
  EXPECT_NE(studyStatus(elsewhere).why.find("cannot be checked"), std::string::npos);
  // a finished study is finished, with no process recorded
  {
    StudyTable t(out.string(), "results.csv", cols, identity("a"), FolderMode::Resume);
    t.writeTable("finished");
  }
  EXPECT_FALSE(readStudy(out).contains("process"));
  EXPECT_EQ(studyStatus(readStudy(out)).status, "finished");
}

// ---- the program, killed and resumed --------------------------------------------------

// 16 links, 2 s at 1e-4: about 0.15 s a case
const char* kCase = R"(name: resume_case
robot: {links: 16, link_length: 0.08, link_mass: 0.1}
environment: {ground: {model: coulomb, mu_t: 0.01, mu_n: 0.55, v_threshold: 0.001}}
gait: {type: serpenoid, alpha: 0.4, speed: 0.16}
integrator: {method: rk4, dt: 1.0e-4}
run: {duration: 2}
output: {rate: 10}
)";

// Starts `snakesim ARGS` in `cwd` (output to files), returns its pid.
pid_t start(const fs::path& cwd, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(127);
    const int out = open("child.out", O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int err = open("child.err", O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv = {const_cast<char*>(SNAKESIM_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(SNAKESIM_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

int run(const fs::path& cwd, const std::vector<std::string>& args) { return waitExit(start(cwd, args)); }

// Waits until the journal holds at least `rows` finished cases.
bool waitForRows(const fs::path& journal, int rows) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < kWaitForCases) {
    if (fs::exists(journal) && countLines(slurp(journal)) >= rows + 1) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::vector<std::string> sweepArgs(const std::string& out, const std::string& jobs) {
  return {"sweep", "case.yaml", "--grid", "gait.alpha=0.3:0.6:0.1", "--grid", "gait.K_n=[1, 2]", "--out", out, "--jobs", jobs};
}

TEST(StudyResume, KilledAndResumedGivesTheUninterruptedTableForAnyJobs) {
  const fs::path dir = scratch("kill");
  std::ofstream(dir / "case.yaml") << kCase;
  // the reference: uninterrupted, one job
  ASSERT_EQ(run(dir, sweepArgs("ref", "1")), 0) << slurp(dir / "child.err");
  const std::string reference = slurp(dir / "ref" / "results.csv");
  ASSERT_EQ(countLines(reference), 1 + 8);
  // two jobs give the same bytes
  ASSERT_EQ(run(dir, sweepArgs("two", "2")), 0) << slurp(dir / "child.err");
  EXPECT_EQ(slurp(dir / "two" / "results.csv"), reference);

  // SIGKILL after some cases: the journal keeps them
  const pid_t pid = start(dir, sweepArgs("killed", "2"));
  ASSERT_TRUE(waitForRows(dir / "killed" / "journal.csv", 2));
  kill(pid, SIGKILL);
  EXPECT_EQ(waitExit(pid), 128 + SIGKILL);
  const int kept = countLines(slurp(dir / "killed" / "journal.csv")) - 1;
  EXPECT_GE(kept, 2);
  // the same command without --resume is refused, and changes nothing
  EXPECT_EQ(run(dir, sweepArgs("killed", "1")), kExitBadInput);
  EXPECT_EQ(countLines(slurp(dir / "killed" / "journal.csv")) - 1, kept);
  // --resume of another grid is refused
  std::vector<std::string> other = sweepArgs("killed", "1");
  other[3] = "gait.alpha=0.3:0.7:0.1";
  other.push_back("--resume");
  EXPECT_EQ(run(dir, other), kExitBadInput);
  EXPECT_NE(slurp(dir / "child.err").find("holds another study: grid differs"), std::string::npos);
  // resumed: only the missing cases run, and the table is the reference's
  std::vector<std::string> resume = sweepArgs("killed", "1");
  resume.push_back("--resume");
  ASSERT_EQ(run(dir, resume), 0) << slurp(dir / "child.err");
  EXPECT_EQ(slurp(dir / "killed" / "results.csv"), reference);
  const auto j = nlohmann::json::parse(slurp(dir / "killed" / "sweep.json"));
  EXPECT_EQ(j["resumed"].get<int>(), kept);
  EXPECT_EQ(countLines(slurp(dir / "killed" / "timings.csv")), 1 + 8);
}

TEST(StudyResume, SigtermLeavesAConsistentTableAndResumes) {
  const fs::path dir = scratch("term");
  std::ofstream(dir / "case.yaml") << kCase;
  ASSERT_EQ(run(dir, sweepArgs("ref", "2")), 0) << slurp(dir / "child.err");
  const std::string reference = slurp(dir / "ref" / "results.csv");
  const pid_t pid = start(dir, sweepArgs("stopped", "1"));
  ASSERT_TRUE(waitForRows(dir / "stopped" / "journal.csv", 2));
  kill(pid, SIGTERM);
  EXPECT_EQ(waitExit(pid), kExitInterrupted);
  EXPECT_NE(slurp(dir / "child.err").find("interrupted by SIGTERM"), std::string::npos) << slurp(dir / "child.err");
  // a consistent table: the finished cases, each a row of the reference, in case order
  const std::string partial = slurp(dir / "stopped" / "results.csv");
  const int rows = countLines(partial) - 1;
  EXPECT_GE(rows, 2);
  EXPECT_LT(rows, 8);
  std::istringstream lines(partial);
  for (std::string line; std::getline(lines, line);) EXPECT_NE(reference.find(line + "\n"), std::string::npos) << line;
  const auto study = nlohmann::json::parse(slurp(dir / "stopped" / "study.json"));
  EXPECT_EQ(study["status"], "interrupted");
  std::vector<std::string> resume = sweepArgs("stopped", "2");
  resume.push_back("--resume");
  ASSERT_EQ(run(dir, resume), 0) << slurp(dir / "child.err");
  EXPECT_EQ(slurp(dir / "stopped" / "results.csv"), reference);
}

TEST(StudyResume, ASweepWithFailedCasesExitsNonZeroAndSaysHowMany) {
  const fs::path dir = scratch("fail");
  std::ofstream(dir / "case.yaml") << "name: tiny\nrobot: {links: 3}\nenvironment: {ground: {model: viscous}}\n"
                                      "gait: {type: serpenoid, alpha: 0.3, speed: 0.2}\n"
                                      "integrator: {dt: 1.0e-3}\nrun: {duration: 0.3}\n";
  const int code = run(dir, {"sweep", "case.yaml", "--grid", "environment.ground.c_n=[5.5, 1.0e5, 2.0e5]", "--out", "o"});
  EXPECT_EQ(code, 3);
  EXPECT_NE(slurp(dir / "child.err").find("2 of 3 cases did not complete"), std::string::npos) << slurp(dir / "child.err");
}

// ---- across MPI ranks -----------------------------------------------------------------

#if SNAKESIM_HAS_MPI
TEST(StudyMpi, TwoRanksWriteTheSingleProcessTableAndResume) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not on PATH";
  const fs::path dir = scratch("mpi");
  std::ofstream(dir / "case.yaml") << kCase;
  ASSERT_EQ(run(dir, sweepArgs("single", "1")), 0) << slurp(dir / "child.err");
  const std::string reference = slurp(dir / "single" / "results.csv");
#if defined(__SANITIZE_ADDRESS__)
  // Open MPI's plugins have no frame pointers: full unwinding puts its
  // libraries on the stacks of its leaks, which scripts/lsan_suppressions.txt names
  const std::string unwind = "ASAN_OPTIONS=\"$ASAN_OPTIONS:fast_unwind_on_malloc=0\" ";
#else
  const std::string unwind;
#endif
  const std::string mpirun = "cd '" + dir.string() + "' && " + unwind +
                             "mpirun -np 2 --oversubscribe --allow-run-as-root '" + std::string(SNAKESIM_BINARY) + "' ";
  const std::string sweep = "sweep case.yaml --grid gait.alpha=0.3:0.6:0.1 --grid 'gait.K_n=[1, 2]' --jobs 1 --out ";
  ASSERT_EQ(std::system((mpirun + sweep + "ranks > mpi.out 2> mpi.err").c_str()), 0) << slurp(dir / "mpi.err");
  EXPECT_EQ(slurp(dir / "ranks" / "results.csv"), reference);
  // rank 0 alone reports: one summary line
  EXPECT_EQ(countLines(slurp(dir / "mpi.out")), 1) << slurp(dir / "mpi.out");
  // resume across ranks of a journal cut short by hand (the first three cases kept)
  fs::create_directories(dir / "cut");
  fs::copy_file(dir / "ranks" / "study.json", dir / "cut" / "study.json");
  std::istringstream journal(slurp(dir / "ranks" / "journal.csv"));
  std::ofstream cut(dir / "cut" / "journal.csv");
  std::string line;
  for (int i = 0; i < 4 && std::getline(journal, line); ++i) cut << line << "\n";
  cut.close();
  ASSERT_EQ(std::system((mpirun + sweep + "cut --resume > mpi.out 2> mpi.err").c_str()), 0) << slurp(dir / "mpi.err");
  EXPECT_EQ(slurp(dir / "cut" / "results.csv"), reference);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "cut" / "sweep.json"))["resumed"].get<int>(), 3);
  // bad input on every rank: exit 2, one message
  EXPECT_NE(std::system((mpirun + sweep + "cut > mpi.out 2> mpi.err").c_str()), 0);
  EXPECT_NE(slurp(dir / "mpi.err").find("is a used output folder"), std::string::npos) << slurp(dir / "mpi.err");
}
#endif

}  // namespace
}  // namespace snakesim
