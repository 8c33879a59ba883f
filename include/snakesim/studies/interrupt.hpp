#pragma once
/// SIGINT and SIGTERM during a study: the first one asks the study to stop
/// (no new case starts, cases in flight are cancelled within 1 % of their
/// run, the finished cases are written as a consistent table); a second one
/// ends the process at once (the journal still holds every finished case).
#include <csignal>
#include <stdexcept>
#include <string>

namespace snakesim {

/// Installs the handlers (idempotent). The CLI calls it before a study.
void installStudyInterruptHandlers();

/// The signal that asked the study to stop, 0 when none.
int studyInterruptSignal();

/// Asks the running study to stop as a signal would (for tests and MPI).
void requestStudyInterrupt(int signal_number);

/// Clears the request (for tests that run several studies in one process).
void clearStudyInterrupt();

/// While alive, SIGINT (only) asks a running study to stop as under the CLI
/// (the handler of installStudyInterruptHandlers: the first SIGINT asks, a
/// second ends the process); the destructor puts back the SIGINT action
/// there was before and clears the request. For a host with its own SIGINT
/// handler (the Python module: Ctrl-C during a study). Not reentrant: one
/// at a time, on the thread that owns signal handling.
class ScopedStudySigint {
 public:
  ScopedStudySigint();
  ~ScopedStudySigint();
  ScopedStudySigint(const ScopedStudySigint&) = delete;
  ScopedStudySigint& operator=(const ScopedStudySigint&) = delete;

 private:
  struct sigaction previous_ {};
};

/// Thrown by a study after it wrote its table because it was asked to stop.
class StudyInterrupted : public std::runtime_error {
 public:
  StudyInterrupted(int signal_number, int finished, int total, const std::string& dir);
  int signalNumber() const { return signal_; }

 private:
  int signal_;
};

}  // namespace snakesim
