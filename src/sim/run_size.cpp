#include "snakesim/sim/run_size.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace snakesim {

namespace {

// "1.5 GB" for people.
std::string bytesText(double b) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (b >= 1000.0 && u < 6) {
    b /= 1000.0;
    ++u;
  }
  return fmt::format("{:.3g} {}", b, units[u]);
}

// Of the two keys whose product is a size (run.duration times a rate: the
// output rate, or the step rate 1/dt), the one further beyond its default
// (value / default; for the step, default / value): the one to change.
std::string culprit(const RunOptions& o, const IntegratorParams& p, bool rows) {
  const RunOptions d_run;
  const IntegratorParams d_int;
  const bool by_rate = rows ? o.output_rate > 0.0 : isFixedStep(p.type) && o.output_rate > 1.0 / p.dt;
  const double rate_ratio = by_rate ? o.output_rate / d_run.output_rate : d_int.dt / p.dt;
  if (o.duration / d_run.duration >= rate_ratio) return "run.duration";
  return by_rate ? "output.rate" : "integrator.dt";
}

}  // namespace

RunSize estimateRunSize(const RunOptions& o, const IntegratorParams& p, std::size_t columns) {
  RunSize s;
  const double step_rate = 1.0 / p.dt;
  s.steps = o.duration * (isFixedStep(p.type) ? std::max(step_rate, o.output_rate) : step_rate);
  s.rows = (o.output_rate > 0.0 ? o.duration * o.output_rate : s.steps) + 2.0;
  s.bytes = s.rows * static_cast<double>(columns) * kTrajectoryBytesPerValue;
  return s;
}

double runMemoryLimitBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 8.0e9;  // unknown: assume a 16 GB machine
  return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
}

std::optional<RunSizeProblem> checkRunSize(const RunOptions& o, const IntegratorParams& p, std::size_t columns,
                                           double memory_limit_bytes) {
  const RunSize s = estimateRunSize(o, p, columns);
  const std::string what_run =
      fmt::format("run.duration {} s, integrator.dt {} s, output.rate {} Hz", o.duration, p.dt, o.output_rate);
  if (!std::isfinite(s.steps) || s.steps > kMaxRunSteps)
    return RunSizeProblem{culprit(o, p, false),
                          fmt::format("{} make {:.3g} steps, more than the {:.3g} a run may take", what_run, s.steps,
                                      kMaxRunSteps)};
  if (!std::isfinite(s.bytes) || s.bytes > memory_limit_bytes)
    return RunSizeProblem{
        culprit(o, p, true),
        fmt::format("{} make {:.3g} trajectory rows of {} columns ({}), more than the {} this machine allows "
                    "(half its memory); lower output.rate or run.duration",
                    what_run, s.rows, columns, bytesText(s.bytes), bytesText(memory_limit_bytes))};
  return std::nullopt;
}

}  // namespace snakesim
