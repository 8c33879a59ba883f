#pragma once
/// SIGINT and SIGTERM during a study: the first one asks the study to stop
/// (no new case starts, cases in flight are cancelled within 1 % of their
/// run, the finished cases are written as a consistent table); a second one
/// ends the process at once (the journal still holds every finished case).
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

/// Thrown by a study after it wrote its table because it was asked to stop.
class StudyInterrupted : public std::runtime_error {
 public:
  StudyInterrupted(int signal_number, int finished, int total, const std::string& dir);
  int signalNumber() const { return signal_; }

 private:
  int signal_;
};

}  // namespace snakesim
