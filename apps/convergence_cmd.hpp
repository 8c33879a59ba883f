#pragma once
// `snakesim convergence`: its options and its run (studies/convergence.hpp),
// kept apart from main.cpp.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "snakesim/io/progress.hpp"
#include "snakesim/studies/study_table.hpp"

namespace snakesim::cli {

struct ConvergenceArgs {
  std::string file, out, metrics, ladder, reference;
  std::vector<std::string> sets;
  std::optional<double> dt, rtol;
  int rungs = 4;
  double tol = 1e-4;
  double floor = 0.0;  // 0: the default (kDefaultConvergenceFloor)
  bool floor_given = false;
  int jobs = 1;
  bool resume = false, force = false, report = false;
};

// Adds the subcommand to `app`, its values written into `args`.
CLI::App* addConvergenceCommand(CLI::App& app, ConvergenceArgs& args);

// Runs it; `report` writes DIR/report.html. Returns the exit code: 0 a rung
// passes, 3 none passes or the reference did not complete (files written).
// Throws InputError for bad input.
int runConvergenceCommand(const ConvergenceArgs& args, const ProgressOutput& progress, const std::function<void(const std::string&)>& report);

}  // namespace snakesim::cli
