#include "snakesim/studies/taguchi_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "snakesim/io/writers.hpp"
#include "snakesim/studies/distributed.hpp"
#include "snakesim/studies/interrupt.hpp"

namespace snakesim {

namespace {

using ojson = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr int kMaxLevels = 4;

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

// A level as text: numbers in shortest form, anything else as given.
std::string levelText(const std::string& s) {
  const std::string t = trim(s);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (!t.empty() && end == t.c_str() + t.size() && std::isfinite(v)) return formatNumber(v);
  return t;
}

ojson numberOrText(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(v)) return v;
  return s;
}

ojson optionalJson(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

std::string optionalCsv(const std::optional<double>& v) { return formatNumber(v ? *v : std::numeric_limits<double>::quiet_NaN()); }

// What the error of the ANOVA over the distinct cases holds (paper 002 sec. III pools the unassigned columns).
std::string errorNote(const TaguchiDesign& d, int df_factors) {
  const OrthogonalArray& a = d.array;
  const int df_error = d.cases() - 1 - df_factors;
  if (d.cases() < a.runs())
    return fmt::format("error = residual of the {} distinct cases ({} DF): {} has {} runs but {} distinct parameter sets, "
                       "each simulated once (a repeated run is not a replicate)",
                       d.cases(), df_error, a.name, a.runs(), d.cases());
  int df_columns = 0;
  std::vector<int> free;
  for (int c = 0; c < a.columns(); ++c) {
    df_columns += a.levels[c] - 1;
    if (std::find(d.columns.begin(), d.columns.end(), c) == d.columns.end()) free.push_back(c + 1);
  }
  const int outside = (a.runs() - 1) - df_columns;
  int df_free = 0;
  for (int c : free) df_free += a.levels[c - 1] - 1;
  const int df_dummy = df_error - df_free - outside;
  return fmt::format("error = residual of the {} cases ({} DF): {} unassigned column(s) [{}] ({} DF){}{}", d.cases(),
                     df_error, free.size(), fmt::join(free, " "), df_free,
                     df_dummy > 0 ? fmt::format(" + {} DF of dummy levels", df_dummy) : "",
                     outside > 0 ? fmt::format(" + {} DF that no column of {} carries", outside, a.name) : "");
}

}  // namespace

TaguchiFactor parseFactor(const std::string& text) {
  const Override ov = parseOverride(text, "--factor");
  TaguchiFactor f;
  f.key = ov.key;
  std::string rhs = trim(ov.value);
  if (!rhs.empty() && rhs.front() == '[' && rhs.back() == ']') rhs = rhs.substr(1, rhs.size() - 2);
  std::stringstream ss(rhs);
  for (std::string part; std::getline(ss, part, ',');) {
    const std::string v = levelText(part);
    if (v.empty()) throw InputError("--factor", 0, f.key, fmt::format("an empty level in '{}'", ov.value));
    for (const auto& w : f.values)
      if (w == v) throw InputError("--factor", 0, f.key, fmt::format("level {} is given twice", v));
    f.values.push_back(v);
  }
  if (f.values.size() < 2)
    throw InputError("--factor", 0, f.key,
                     fmt::format("has {} level; a factor needs 2 to {} levels, as key=v1,v2,...", f.values.size(), kMaxLevels));
  if (f.values.size() > kMaxLevels)
    throw InputError("--factor", 0, f.key,
                     fmt::format("has {} levels; the standard arrays hold factors of 2, 3 or 4 levels", f.values.size()));
  return f;
}

TaguchiResult runTaguchi(const std::string& scenario_file, const TaguchiOptions& options) {
  // ---- everything is checked before anything runs or is written
  if (options.factors.empty()) throw InputError("--factor", 0, "", "a Taguchi study needs at least one --factor");
  std::set<std::string> keys;
  std::vector<int> levels;
  for (const auto& f : options.factors) {
    if (!keys.insert(f.key).second) throw InputError("--factor", 0, f.key, "is given twice; give each factor once");
    for (const auto& ov : options.overrides)
      if (ov.key == f.key) throw InputError("--factor", 0, f.key, "is also given with --set; give it in one place");
    levels.push_back(static_cast<int>(f.values.size()));
  }
  const int response_index = metricIndex(options.response, "--response");
  if (options.goal == SnGoal::Nominal && !options.target)
    throw InputError("--target", 0, "", "--goal nominal needs --target VALUE (the nominal response)");
  for (const auto& p : options.pool)
    if (!keys.count(p))
      throw InputError("--pool", 0, p, "is not a factor; --pool takes factor keys given with --factor, as K1,K2");
  if (std::set<std::string>(options.pool.begin(), options.pool.end()).size() != options.pool.size())
    throw InputError("--pool", 0, "", "names a factor twice");
  if (options.pool.size() == options.factors.size())
    throw InputError("--pool", 0, "", "pools every factor; leave at least one factor to test");
  TaguchiResult res;
  try {
    res.design = options.array.empty() ? smallestDesignFor(levels) : designFor(standardArray(options.array), levels);
  } catch (const std::invalid_argument& e) {
    throw InputError(options.array.empty() ? "--factor" : "--array", 0, options.array, e.what());
  }
  res.array = res.design.array;
  res.columns = res.design.columns;
  const int n_runs = res.array.runs();
  const int n_cases = res.design.cases();
  const int n_f = static_cast<int>(options.factors.size());
  // the factor DF must fit in the cases (else the ANOVA has negative error DF)
  int df_factors = 0;
  for (int l : levels) df_factors += l - 1;
  if (df_factors > n_cases - 1)
    throw InputError(options.array.empty() ? "--factor" : "--array", 0, options.array,
                     fmt::format("{} gives {} distinct cases, too few for the {} DF of the factors", res.array.name,
                                 n_cases, df_factors));

  // one scenario per distinct case: --set, then the factor levels of its first run
  const std::string text = readFileText(scenario_file);
  std::vector<Scenario> scenarios;
  std::vector<std::string> ids;
  std::vector<std::vector<std::string>> params;
  auto overrides_at = [&](const std::vector<int>& lv) {
    std::vector<Override> ovs = options.overrides;
    for (int f = 0; f < n_f; ++f) ovs.push_back(Override{options.factors[f].key, options.factors[f].values[lv[f]], "--factor"});
    return ovs;
  };
  const auto& run_levels = res.design.run_levels;
  std::vector<std::vector<std::string>> run_values(n_runs);
  for (int r = 0; r < n_runs; ++r)
    for (int f = 0; f < n_f; ++f) run_values[r].push_back(options.factors[f].values[run_levels[r][f]]);
  for (int k = 0; k < n_cases; ++k) {
    const int r = res.design.first_run[k];
    // the runs of the array that are this case (1-based), for runs.csv
    std::string runs_of_case;
    for (int q = 0; q < n_runs; ++q)
      if (res.design.case_of_run[q] == k) runs_of_case += fmt::format("{}{}", runs_of_case.empty() ? "" : " ", q + 1);
    scenarios.push_back(k == 0 ? loadScenario(scenario_file, overrides_at(run_levels[r]))
                               : parseScenario(text, scenario_file, overrides_at(run_levels[r])));
    ids.push_back(std::to_string(r + 1));
    std::vector<std::string> p = run_values[r];
    p.push_back(runs_of_case);
    params.push_back(p);
  }

  // what the study is, for --resume
  ojson factors = ojson::array();
  std::vector<std::string> factor_keys;
  for (const auto& f : options.factors) {
    ojson v = ojson::array();
    for (const auto& x : f.values) v.push_back(numberOrText(x));
    factors.push_back({{"key", f.key}, {"levels", v}});
    factor_keys.push_back(f.key);
  }
  std::vector<std::string> table_params = factor_keys;
  table_params.push_back("array_runs");
  ojson sets = ojson::array();
  for (const auto& ov : options.overrides) sets.push_back({{"key", ov.key}, {"value", ov.value}});
  const StudyIdentity identity{"taguchi", scenario_file, text,
                               ojson{{"overrides", sets}, {"factors", factors}, {"array", res.array.name}}};
  std::unique_ptr<StudyTable> table;
  if (!options.out_dir.empty())
    table = openStudyTableOnRank0([&] {
      return std::make_unique<StudyTable>(
          options.out_dir, "runs.csv", studyColumns("run", table_params), identity, options.folder_mode,
          std::vector<std::string>{"design.csv", "anova.csv", "main_effects.csv", "optimum.json", "report.html"});
    });

  // design.csv: run, each factor's level (1-based) and value, the run of the case it is
  auto design_csv = [&](bool with_response) {
    std::string csv = "run";
    for (const auto& f : options.factors) csv += fmt::format(",{},{}", csvField(f.key + "_level"), csvField(f.key));
    csv += ",case_run";
    if (with_response) csv += fmt::format(",{},sn_dB", csvField(options.response));
    csv += "\n";
    for (int r = 0; r < n_runs; ++r) {
      const int k = res.design.case_of_run[r];
      csv += std::to_string(r + 1);
      for (int f = 0; f < n_f; ++f) csv += fmt::format(",{},{}", run_levels[r][f] + 1, csvField(run_values[r][f]));
      csv += fmt::format(",{}", res.design.first_run[k] + 1);
      if (with_response) csv += fmt::format(",{},{}", formatNumber(res.response[k]), formatNumber(res.sn[k]));
      csv += "\n";
    }
    return csv;
  };
  if (table) writeFileAtomic(table->path("design.csv"), design_csv(false));

  // ---- the runs
  RunCasesOptions run_opt;
  run_opt.jobs = options.jobs;
  run_opt.progress = distributedActive() ? ProgressOutput{} : options.progress;
  res.run = runStudyCases(scenarios, ids, params, table.get(), run_opt);
  if (distributedRank() != 0) return res;  // rank 0 analyses and writes
  const ojson counts{{"runs", n_runs}, {"cases", n_cases}, {"completed", res.run.completed}, {"failed", res.run.failed}};
  if (res.run.interrupted) {
    if (table) table->writeTable("interrupted", counts);
    throw StudyInterrupted(studyInterruptSignal(), res.run.completed + res.run.failed, n_cases,
                           table ? table->path("runs.csv") : "(nowhere: no --out)");
  }
  if (table) table->writeTable(res.run.failed ? "finished, with failed runs" : "finished", counts);
  if (res.run.failed > 0) {  // no analysis without every run
    res.analysis_note = fmt::format("{} of {} cases did not complete: no analysis", res.run.failed, n_cases);
    return res;
  }

  // ---- analysis
  const double target = options.target.value_or(0.0);
  for (const auto& cr : res.run.cases) {
    res.response.push_back(cr.metric_values[response_index]);
    res.sn.push_back(snRatio(options.goal, res.response.back(), target));
    if (!std::isfinite(res.sn.back())) {
      res.analysis_note = fmt::format("run {} gave {} = {} (S/N {}): no analysis", ids[cr.index], options.response,
                                      formatNumber(res.response.back()), formatNumber(res.sn.back()));
      return res;
    }
  }
  std::vector<std::vector<std::string>> values;
  for (const auto& f : options.factors) values.push_back(f.values);
  // over the distinct cases, each once: a run that repeats a case is not a replicate
  const std::vector<std::vector<int>> case_levels = res.design.caseLevels();
  res.effects = mainEffectsOfCases(case_levels, levels, factor_keys, values, res.sn, res.response);
  res.anova_sn = anovaOfCases(case_levels, levels, factor_keys, res.sn, options.pool);
  res.anova_response = anovaOfCases(case_levels, levels, factor_keys, res.response, options.pool);
  const std::string note = errorNote(res.design, df_factors);
  for (AnovaTable* t : {&res.anova_sn, &res.anova_response}) {
    int df_pooled = 0;
    for (const auto& row : t->rows)
      if (row.pooled) df_pooled += row.df;
    t->pooled_note = note + pooledNoteTail(*t, df_pooled, t->rows[t->rows.size() - 2].df);
  }
  res.prediction = predictOptimum(res.effects, res.sn, res.response, options.goal);
  res.analysed = true;

  // ---- the confirmation run at the predicted optimum
  const Scenario best = parseScenario(text, scenario_file, overrides_at(res.prediction.levels));
  RunCasesOptions one;
  one.jobs = 1;
  res.confirmation = runCases({best}, one)[0];
  if (res.confirmation.cancelled)
    throw StudyInterrupted(studyInterruptSignal(), n_cases, n_cases + 1, table ? table->path("runs.csv") : "(nowhere)");
  res.confirmed_response = res.confirmation.completed ? res.confirmation.metric_values[response_index]
                                                      : std::numeric_limits<double>::quiet_NaN();
  res.confirmed_sn = snRatio(options.goal, res.confirmed_response, target);
  if (!table) return res;

  // ---- files
  writeFileAtomic(table->path("design.csv"), design_csv(true));
  // F and p are nan where there is none (error, total, pooled factors, no error DF)
  std::string anova_csv = "analysis,source,df,ss,ms,f,p,contribution_percent,pooled\n";
  for (const auto& [name, t] : {std::pair<std::string, const AnovaTable*>{"sn", &res.anova_sn},
                                std::pair<std::string, const AnovaTable*>{"response", &res.anova_response}})
    for (const auto& row : t->rows)
      anova_csv += fmt::format("{},{},{},{},{},{},{},{},{}\n", name, csvField(row.source), row.df, formatNumber(row.ss),
                               formatNumber(row.ms), optionalCsv(row.f), optionalCsv(row.p),
                               formatNumber(row.contribution_percent), row.pooled ? 1 : 0);
  writeFileAtomic(table->path("anova.csv"), anova_csv);
  std::string me_csv = "factor,level,value,mean_sn_dB,mean_response,runs,delta_sn_dB,rank\n";
  for (const auto& e : res.effects)
    for (size_t l = 0; l < e.values.size(); ++l)
      me_csv += fmt::format("{},{},{},{},{},{},{},{}\n", csvField(e.factor), l + 1, csvField(e.values[l]),
                            formatNumber(e.mean_sn[l]), formatNumber(e.mean_response[l]), e.count[l],
                            formatNumber(e.delta_sn), e.rank);
  writeFileAtomic(table->path("main_effects.csv"), me_csv);

  ojson j = ojson::object();
  j["snakesim_version"] = snakesimVersion();
  j["scenario_file"] = scenario_file;
  j["array"] = res.array.name;
  j["runs"] = n_runs;
  j["cases"] = n_cases;  // distinct parameter sets, each simulated once
  ojson assign = ojson::array();
  // a column with more levels than its factor holds it on dummy levels (design.csv gives each run's level)
  for (int f = 0; f < n_f; ++f)
    assign.push_back({{"factor", factor_keys[f]},
                      {"column", res.columns[f] + 1},
                      {"column_levels", res.array.levels[res.columns[f]]},
                      {"dummy_levels", res.array.levels[res.columns[f]] != levels[f]}});
  j["columns"] = assign;
  j["response"] = options.response;
  j["goal"] = snGoalName(options.goal);
  if (options.target) j["target"] = *options.target;
  ojson opt_levels = ojson::object();
  for (int f = 0; f < n_f; ++f)
    opt_levels[factor_keys[f]] = {{"level", res.prediction.levels[f] + 1},
                                  {"value", numberOrText(options.factors[f].values[res.prediction.levels[f]])}};
  j["optimum"] = opt_levels;
  j["predicted"] = {{"sn_dB", res.prediction.predicted_sn},
                    {"response_from_sn", optionalJson(res.prediction.predicted_response_from_sn)},
                    {"response_additive", res.prediction.predicted_response_additive}};
  j["confirmed"] = {{"completed", res.confirmation.completed},
                    {"response", optionalJson(res.confirmed_response)},
                    {"sn_dB", optionalJson(res.confirmed_sn)},
                    {"failure", res.confirmation.failure}};
  j["baseline_run_1"] = {{"response", res.response[0]}, {"sn_dB", res.sn[0]}};
  if (res.confirmation.completed)
    j["improvement"] = {{"sn_dB", res.confirmed_sn - res.sn[0]},
                        {"response_percent", 100.0 * (res.confirmed_response - res.response[0]) / res.response[0]}};
  j["anova_error"] = {{"sn", res.anova_sn.pooled_note}, {"response", res.anova_response.pooled_note}};
  j["pooled"] = options.pool;
  writeFileAtomic(table->path("optimum.json"), j.dump(2) + "\n");
  return res;
}

}  // namespace snakesim
