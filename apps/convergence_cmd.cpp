// `snakesim convergence SCENARIO --out DIR`: options, run, and the table for people.
#include "convergence_cmd.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "snakesim/io/writers.hpp"
#include "snakesim/studies/convergence.hpp"
#include "snakesim/studies/interrupt.hpp"

namespace snakesim::cli {

namespace {

std::string shortNumber(double v) { return std::isfinite(v) ? fmt::format("{:.3g}", v) : "n/a"; }

}  // namespace

CLI::App* addConvergenceCommand(CLI::App& app, ConvergenceArgs& a) {
  CLI::App* c = app.add_subcommand(
      "convergence", "run a scenario on a ladder of steps (dt, dt/2, ...) or tolerances (rtol, rtol/10, ...): "
                     "differences to the finest, observed order, cheapest converged rung");
  c->add_option("scenario", a.file, "scenario file (YAML)")->required();
  c->add_option("--metrics", a.metrics, "M1,M2,...: the metrics checked (default: forward velocity, energy per "
                                        "distance, average power, mean square torque)");
  c->add_option("--ladder", a.ladder, "dt (fixed-step methods) or rtol (adaptive); default from integrator.method")
      ->check(CLI::IsMember({"dt", "rtol"}));
  auto* dt = c->add_option("--dt", a.dt, "coarsest rung's step, s (default: integrator.dt)");
  c->add_option("--rtol", a.rtol, "coarsest rung's rtol (default: integrator.rtol)")->excludes(dt);
  c->add_option("--rungs", a.rungs, "number of rungs, 3 to 10 (default 4)");
  c->add_option("--tol", a.tol, "relative tolerance of the pass test (default 1e-4)");
  c->add_option("--floor", a.floor, "absolute floor of |v_ref| in the relative difference (default 1e-9)")
      ->each([&a](const std::string&) { a.floor_given = true; });
  c->add_option("--reference", a.reference, "a convergence DIR whose finest rung is the reference for every rung here");
  c->add_option("--set", a.sets, "override a scenario key: key.path=value (value as YAML); repeatable")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  c->add_option("--out", a.out, "output folder: runs.csv, convergence.csv, convergence.json")->required();
  c->add_option("--jobs", a.jobs, "threads (default 1, so that CPU times are not shared; 0 = all cores)");
  auto* r = c->add_flag("--resume", a.resume, "continue the same study in a used DIR (finished rungs are kept)");
  c->add_flag("--force", a.force, "remove the study files in a used DIR and start over")->excludes(r);
  c->add_flag("--report", a.report, "also write DIR/report.html");
  return c;
}

int runConvergenceCommand(const ConvergenceArgs& a, const ProgressOutput& progress, const std::function<void(const std::string&)>& report) {
  installStudyInterruptHandlers();
  ConvergenceOptions o;
  for (const auto& s : a.sets) o.overrides.push_back(parseOverride(s));
  if (!a.metrics.empty()) o.metrics = parseMetricList(a.metrics);
  if (!a.ladder.empty()) o.ladder = a.ladder == "dt" ? LadderKind::kStep : LadderKind::kTolerance;
  // a start given for the other ladder is refused, not ignored
  if (a.dt) {
    if (o.ladder == LadderKind::kTolerance) throw InputError("--dt", 0, "", "is the start of a dt ladder, not of --ladder rtol");
    if (!o.ladder) o.ladder_option = "--dt";
    o.ladder = LadderKind::kStep;
    o.start = *a.dt;
  }
  if (a.rtol) {
    if (o.ladder == LadderKind::kStep) throw InputError("--rtol", 0, "", "is the start of an rtol ladder, not of --ladder dt");
    if (!o.ladder) o.ladder_option = "--rtol";
    o.ladder = LadderKind::kTolerance;
    o.start = *a.rtol;
  }
  o.rungs = a.rungs;
  o.tol = a.tol;
  if (a.floor_given) o.floor = a.floor;
  o.reference_dir = a.reference;
  o.out_dir = a.out;
  o.jobs = a.jobs;
  o.progress = progress;
  o.folder_mode = a.resume ? FolderMode::Resume : a.force ? FolderMode::Force : FolderMode::Fresh;
  const ConvergenceResult res = runConvergence(a.file, o);

  // per rung: setting, cost, largest difference, verdict
  const std::string name = ladderName(res.ladder);
  fmt::print("convergence: {} on a {} ladder ({} rungs, ratio {}{}); reference: {}\n", res.method, name,
             res.rungs.size(), formatNumber(res.ratio),
             res.resumed ? fmt::format(", {} read back by --resume", res.resumed) : "", res.reference_source);
  fmt::print("  {:>4} {:>10} {:>10} {:>10} {:>14}  {}\n", "rung", name, "steps", "cpu_s", "max_rel_diff", "");
  for (size_t k = 0; k < res.rungs.size(); ++k) {
    const auto& r = res.rungs[k];
    const std::string verdict = !r.completed ? "FAILED: " + r.failure
                                : !res.analysis.checked[k] ? "reference (not checked)"
                                : res.analysis.passes[k]   ? "within tol"
                                                           : "outside tol";
    fmt::print("  {:>4} {:>10} {:>10} {:>10} {:>14}  {}\n", k, formatNumber(r.setting),
               r.steps >= 0 ? std::to_string(r.steps) : "?", r.cpu_time_s >= 0 ? shortNumber(r.cpu_time_s) : "?",
               res.analysis.checked[k] ? shortNumber(res.analysis.max_relative[k]) : "-", verdict);
  }
  // per metric: reference value, observed order, estimated error of the reference
  for (size_t m = 0; m < res.analysis.metrics.size(); ++m) {
    const auto& mc = res.analysis.metrics[m];
    fmt::print("  {:<32} reference {:<12} observed order {:<6} reference error (estimate) {}\n", mc.name,
               shortNumber(res.reference_values[m]), shortNumber(mc.observed_order),
               shortNumber(res.reference_error_estimate[m]));
  }
  if (!res.metrics_undefined.empty())
    fmt::print("  left out (undefined on every completed rung): {}\n", fmt::join(res.metrics_undefined, ", "));
  fmt::print("{}\n", res.note);
  const std::filesystem::path dir(a.out);
  fmt::print("files: {}, {}, {}\n", (dir / "runs.csv").string(), (dir / "convergence.csv").string(),
             (dir / "convergence.json").string());
  if (a.report) report(a.out);
  return res.analysis.cheapest >= 0 ? 0 : 3;
}

}  // namespace snakesim::cli
