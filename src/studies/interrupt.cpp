#include "snakesim/studies/interrupt.hpp"

#include <csignal>

#include <atomic>

#include <fmt/format.h>

namespace snakesim {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void onStudySignal(int signal_number) {
  if (g_signal != 0) {
    // a second signal: the default action, now
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    return;
  }
  g_signal = signal_number;
}

std::string signalName(int s) {
  if (s == SIGINT) return "SIGINT";
  if (s == SIGTERM) return "SIGTERM";
  return fmt::format("signal {}", s);
}

}  // namespace

void installStudyInterruptHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStudySignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

ScopedStudySigint::ScopedStudySigint() {
  clearStudyInterrupt();
  struct sigaction sa {};
  sa.sa_handler = onStudySignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &previous_);
}

ScopedStudySigint::~ScopedStudySigint() {
  sigaction(SIGINT, &previous_, nullptr);
  clearStudyInterrupt();
}

int studyInterruptSignal() { return static_cast<int>(g_signal); }

void requestStudyInterrupt(int signal_number) { g_signal = signal_number; }

void clearStudyInterrupt() { g_signal = 0; }

StudyInterrupted::StudyInterrupted(int signal_number, int finished, int total, const std::string& dir)
    : std::runtime_error(fmt::format("interrupted by {}: {} of {} cases finished, written to {}; run the same command "
                                     "with --resume to finish the study",
                                     signalName(signal_number), finished, total, dir)),
      signal_(signal_number) {}

}  // namespace snakesim
