#pragma once
/// How big a run is, in floating point, before anything is allocated or run:
/// the number of steps and of trajectory rows and the memory the trajectory
/// takes, with the bounds a run must stay within.
#include <cstddef>
#include <optional>
#include <string>

#include "snakesim/sim/simulate.hpp"

namespace snakesim {

/// At most this many integrator steps per run (about 17 hours at the demo's
/// 168k steps/s).
constexpr double kMaxRunSteps = 1.0e10;
/// Bytes per trajectory value while it is held and written: 8 for the
/// double, up to 24 for its CSV text (shortest round-trip form and a comma).
constexpr double kTrajectoryBytesPerValue = 32.0;

struct RunSize {
  /// Integrator steps: duration * max(1/dt, output rate) for a fixed-step
  /// method (steps also land on output times); duration / dt for an adaptive
  /// method (its first step; the count is not known before the run).
  double steps = 0.0;
  /// Trajectory rows: duration * output rate + 2; at rate 0 one per step + 2.
  double rows = 0.0;
  /// Memory of the trajectory, rows * columns * kTrajectoryBytesPerValue (B).
  double bytes = 0.0;
};

/// The sizes for `columns` trajectory columns; never overflows (doubles).
RunSize estimateRunSize(const RunOptions& options, const IntegratorParams& integrator, std::size_t columns);

/// Half the physical memory of this machine (B): the trajectory's bound.
double runMemoryLimitBytes();

/// A bound a run exceeds: the key to change (run.duration, output.rate or
/// integrator.dt: the one furthest beyond its default) and what is wrong.
struct RunSizeProblem {
  std::string key;
  std::string what;
};

/// Empty when the run fits: steps <= kMaxRunSteps and the trajectory's
/// memory <= memory_limit_bytes.
std::optional<RunSizeProblem> checkRunSize(const RunOptions& options, const IntegratorParams& integrator,
                                           std::size_t columns, double memory_limit_bytes = runMemoryLimitBytes());

}  // namespace snakesim
