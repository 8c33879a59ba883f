#include "snakesim/studies/distributed.hpp"

#include <chrono>
#include <cstdlib>
#include <deque>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "snakesim/io/writers.hpp"
#include "snakesim/studies/interrupt.hpp"

#if SNAKESIM_HAS_MPI
#include <mpi.h>
#endif

namespace snakesim {

namespace {

int g_rank = 0;
int g_size = 1;
bool g_initialised = false;

#if SNAKESIM_HAS_MPI
constexpr int kTagResult = 1;  // worker -> rank 0: a finished case (or the first request)
constexpr int kTagWork = 2;    // rank 0 -> worker: the next case index, -1 = no more
// how long rank 0's dispatch loop sleeps when no message is waiting
constexpr auto kPollInterval = std::chrono::microseconds(500);

// One case's result as text: every number as its shortest round-trip text.
std::string encode(int index, const CaseResult& cr) {
  std::string s = std::to_string(index) + "\n" + (cr.cancelled ? "1" : "0") + "\n" + (cr.completed ? "1" : "0") + "\n" +
                  formatNumber(cr.wall_time_s) + "\n" + std::to_string(cr.steps) + "\n";
  std::string failure = cr.failure;
  for (char& c : failure)
    if (c == '\n' || c == '\r') c = ' ';
  s += failure + "\n";
  for (size_t i = 0; i < cr.metric_values.size(); ++i) {
    if (i) s.push_back(',');
    s.append(formatNumber(cr.metric_values[i]));
  }
  return s;
}

CaseResult decode(const std::string& s, int& index) {
  std::istringstream in(s);
  std::string line;
  CaseResult cr;
  std::getline(in, line);
  index = std::stoi(line);
  std::getline(in, line);
  cr.cancelled = line == "1";
  std::getline(in, line);
  cr.completed = line == "1";
  std::getline(in, line);
  cr.wall_time_s = std::strtod(line.c_str(), nullptr);
  std::getline(in, line);
  cr.steps = std::stol(line);
  std::getline(in, cr.failure);
  std::getline(in, line);
  std::istringstream values(line);
  for (std::string v; std::getline(values, v, ',');) cr.metric_values.push_back(std::strtod(v.c_str(), nullptr));
  cr.index = index;
  return cr;
}

CaseResult runOne(const CaseSource& source, int index, const RunCasesOptions& options) {
  RunCasesOptions one;
  one.jobs = 1;
  one.after_case = options.after_case
                       ? CaseCallback([&](int, const Scenario& s, const System& sys, const RunResult& rr) {
                           options.after_case(index, s, sys, rr);
                         })
                       : CaseCallback{};
  // made inside runCases, so that a case that does not load is a failed case
  const CaseSource just_this{1, [&](size_t) { return source.make(static_cast<size_t>(index)); }};
  CaseResult cr = runCases(just_this, one)[0];
  cr.index = index;
  return cr;
}
#endif

}  // namespace

void initDistributed(int* argc, char*** argv) {
#if SNAKESIM_HAS_MPI
  // only under a launcher: a plain `snakesim run` starts no MPI
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK") ||
                        std::getenv("SLURM_STEP_NUM_TASKS");
  if (!launched) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_initialised = true;
#else
  (void)argc;
  (void)argv;
#endif
}

void finalizeDistributed() {
#if SNAKESIM_HAS_MPI
  if (g_initialised) MPI_Finalize();
  g_initialised = false;
#endif
}

int distributedRank() { return g_rank; }
int distributedSize() { return g_size; }

bool distributedAgree(bool ok_on_rank_0) {
#if SNAKESIM_HAS_MPI
  if (!distributedActive()) return ok_on_rank_0;
  int ok = ok_on_rank_0 ? 1 : 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return ok == 1;
#else
  return ok_on_rank_0;
#endif
}

std::unique_ptr<StudyTable> openStudyTableOnRank0(const std::function<std::unique_ptr<StudyTable>()>& make) {
  if (!distributedActive()) return make();
  if (g_rank != 0) {
    if (!distributedAgree(true)) throw StudyRefusedOnRank0();
    return nullptr;
  }
  std::unique_ptr<StudyTable> table;
  try {
    table = make();
  } catch (...) {
    distributedAgree(false);
    throw;
  }
  distributedAgree(true);
  return table;
}

std::vector<CaseResult> runCasesDistributed(const std::vector<Scenario>& scenarios, const RunCasesOptions& options) {
  return runCasesDistributed(CaseSource::of(scenarios), options);
}

std::vector<CaseResult> runCasesDistributed(const CaseSource& source, const RunCasesOptions& options) {
#if SNAKESIM_HAS_MPI
  if (!distributedActive()) return runCases(source, options);
  const int n = static_cast<int>(source.count);
  std::vector<CaseResult> results(n);
  for (int i = 0; i < n; ++i) results[i].index = i;

  if (g_rank != 0) {
    // a worker: ask, run what rank 0 sends, send it back, until -1
    std::string msg = "-1";
    while (true) {
      MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
      int index = -1;
      MPI_Recv(&index, 1, MPI_INT, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (index < 0 || index >= n) break;
      results[index] = runOne(source, index, options);
      msg = encode(index, results[index]);
    }
    return results;
  }

  // rank 0: the queue of cases, served to the other ranks and to a local thread
  std::deque<int> todo;
  for (int i = 0; i < n; ++i)
    if (options.skip.empty() || !options.skip[i]) todo.push_back(i);
  std::vector<char> handed(n, 0);
  std::mutex mutex;
  auto take = [&]() {
    std::lock_guard<std::mutex> lock(mutex);
    if (todo.empty() || studyInterruptSignal() != 0) return -1;
    const int i = todo.front();
    todo.pop_front();
    handed[i] = 1;
    return i;
  };
  std::exception_ptr error;
  auto finished = [&](const CaseResult& cr) {
    if (cr.cancelled || !options.on_finished) return;
    try {
      options.on_finished(cr);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      todo.clear();
    }
  };
  std::thread local([&] {
    for (int i = take(); i >= 0; i = take()) {
      CaseResult cr = runOne(source, i, options);
      finished(cr);
      std::lock_guard<std::mutex> lock(mutex);
      results[i] = cr;
    }
  });
  int workers = g_size - 1;
  while (workers > 0) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string buf(static_cast<size_t>(count), '\0');
    MPI_Recv(buf.data(), count, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (buf != "-1") {
      int index = -1;
      CaseResult cr = decode(buf, index);
      finished(cr);
      std::lock_guard<std::mutex> lock(mutex);
      results[index] = cr;
    }
    int next = take();
    MPI_Send(&next, 1, MPI_INT, status.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
    if (next < 0) --workers;
  }
  local.join();
  if (error) std::rethrow_exception(error);
  // cases never handed out because a signal stopped the study
  for (int i = 0; i < n; ++i)
    if ((options.skip.empty() || !options.skip[i]) && !handed[i]) results[i].cancelled = true;
  return results;
#else
  return runCases(source, options);
#endif
}

}  // namespace snakesim
