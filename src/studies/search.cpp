#include "snakesim/studies/search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>

#include "snakesim/io/progress.hpp"
#include "snakesim/io/writers.hpp"
#include "snakesim/studies/distributed.hpp"
#include "snakesim/studies/interrupt.hpp"

namespace snakesim {

namespace {

using ojson = nlohmann::ordered_json;

// the golden ratio's conjugate, (sqrt 5 - 1) / 2
const double kInvPhi = (std::sqrt(5.0) - 1.0) / 2.0;
// the objective NLopt sees for a case that did not complete: this much worse than the worst seen
constexpr double kFailurePenalty = 1.0;
// a constraint's value for a case that did not complete (violated)
constexpr double kFailedConstraint = 1e10;

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

bool parseNumber(const std::string& s, double& v) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

// Stops a search from inside an evaluation (a signal arrived).
struct SearchCancelled {};

// Evaluates points of a search as cases: case k is the k-th evaluation.
// Cases the journal holds are read back (their key values must match).
class CaseEvaluator {
 public:
  CaseEvaluator(const std::string& file, const std::string& text, const std::vector<Override>& base,
                const std::vector<std::string>& keys, StudyTable* table, const ProgressOutput& progress,
                const std::string& name)
      : file_(file), text_(text), base_(base), keys_(keys), table_(table), progress_(progress), name_(name) {}

  std::vector<Override> overridesAt(const std::vector<double>& x) const {
    std::vector<Override> ovs = base_;
    for (size_t i = 0; i < keys_.size(); ++i) ovs.push_back(Override{keys_[i], formatNumber(x[i]), "--key"});
    return ovs;
  }

  const CaseResult& evaluate(const std::vector<double>& x) {
    const int k = static_cast<int>(cases_.size());
    std::vector<std::string> params;
    for (double v : x) params.push_back(formatNumber(v));
    CaseResult cr;
    if (table_ && table_->has(k)) {
      const std::vector<std::string>& row = *table_->row(k);
      if (!std::equal(params.begin(), params.end(), row.begin() + 1))
        throw InputError("--resume", 0, table_->dir(),
                         fmt::format("evaluation {} in journal.csv is at other key values than this search's", k + 1));
      cr = caseFromStudyRow(row, params.size());
      ++resumed_;
    } else {
      if (studyInterruptSignal() != 0) throw SearchCancelled{};
      RunCasesOptions one;
      one.jobs = 1;
      try {
        cr = runCases({parseScenario(text_, file_, overridesAt(x))}, one)[0];
      } catch (const InputError& e) {
        // a value inside the bounds that the scenario does not take: a failed case
        cr.completed = false;
        cr.failure = fmt::format("error: {}", e.what());
        cr.metric_values.assign(metricNames().size(), std::numeric_limits<double>::quiet_NaN());
      }
      if (cr.cancelled) throw SearchCancelled{};
      if (table_) table_->append(k, studyRowFields(std::to_string(k + 1), params, cr), cr.wall_time_s);
    }
    cr.index = k;
    cases_.push_back(cr);
    points_.push_back(x);
    progress_.update(progressLine());
    return cases_.back();
  }

  // "search: 12 evaluations (3 read back, 1 failed)"
  std::string progressLine() const {
    int failed = 0;
    for (const auto& c : cases_) failed += c.completed ? 0 : 1;
    return fmt::format("{}: {} evaluations ({} read back, {} failed)", name_, cases_.size(), resumed_, failed);
  }
  // the last progress line, once the search has ended
  void finishProgress() { progress_.finish(progressLine()); }

  std::vector<CaseResult>& cases() { return cases_; }
  std::vector<std::vector<double>>& points() { return points_; }
  int resumed() const { return resumed_; }

 private:
  std::string file_, text_;
  std::vector<Override> base_;
  std::vector<std::string> keys_;
  StudyTable* table_;
  ProgressPrinter progress_;
  std::string name_;
  std::vector<CaseResult> cases_;
  std::vector<std::vector<double>> points_;
  int resumed_ = 0;
};

bool feasible(const CaseResult& cr, const std::vector<MetricConstraint>& cons) {
  if (!cr.completed) return false;
  for (const auto& c : cons) {
    const double v = cr.metric_values[metricIndex(c.metric, "--constraint")];
    if (!(c.upper ? v <= c.value : v >= c.value)) return false;
  }
  return true;
}

int bestCase(const std::vector<CaseResult>& cases, int metric, bool maximise, const std::vector<MetricConstraint>& cons) {
  int best = -1;
  for (size_t i = 0; i < cases.size(); ++i) {
    if (!feasible(cases[i], cons)) continue;
    const double v = cases[i].metric_values[metric];
    if (!std::isfinite(v)) continue;
    if (best < 0 || (maximise ? v > cases[best].metric_values[metric] : v < cases[best].metric_values[metric]))
      best = static_cast<int>(i);
  }
  return best;
}

// Checks that each key takes the values at its bounds (unknown keys, bad values: InputError).
void checkKeysAt(const std::string& file, const std::string& text, const std::vector<Override>& base,
                 const std::vector<KeyBounds>& keys) {
  std::set<std::string> seen;
  for (const auto& k : keys) {
    if (!seen.insert(k.key).second) throw InputError("--key", 0, k.key, "is given twice; give each key once");
    for (const auto& ov : base)
      if (ov.key == k.key) throw InputError("--key", 0, k.key, "is also given with --set; give it in one place");
  }
  for (int side = 0; side < 2; ++side) {
    std::vector<Override> ovs = base;
    for (const auto& k : keys) ovs.push_back(Override{k.key, formatNumber(side ? k.upper : k.lower), "--key"});
    parseScenario(text, file, ovs);
  }
}

// Refuses a key the schema reads as an integer: `searcher` (golden-section
// search, an NLopt method) picks points of a continuous interval, so every
// fractional point would fail as a case. Checked before any case runs.
void refuseIntegerKeys(const Scenario& sc, const std::vector<std::string>& keys, const std::string& searcher) {
  for (const auto& key : keys) {
    const auto it = sc.source.integers.find(key);
    if (it == sc.source.integers.end()) continue;
    throw InputError("--key", 0, key,
                     fmt::format("is an integer key (schema type {}): {} searches a continuous interval, so its "
                                 "fractional points are not values of this key; sweep it instead (snakesim sweep "
                                 "--grid {}=[...])",
                                 it->second, searcher, key));
  }
}

std::unique_ptr<StudyTable> openTable(const SearchOptions& o, const std::string& kind, const std::string& file,
                                      const std::string& text, const std::vector<std::string>& keys, ojson params,
                                      const std::string& summary_name) {
  if (o.out_dir.empty()) return nullptr;
  ojson sets = ojson::array();
  for (const auto& ov : o.overrides) sets.push_back({{"key", ov.key}, {"value", ov.value}});
  params["overrides"] = sets;
  params["metric"] = o.metric;
  params["maximise"] = o.maximise;
  return std::make_unique<StudyTable>(o.out_dir, "runs.csv", studyColumns("evaluation", keys),
                                      StudyIdentity{kind, file, text, params}, o.folder_mode,
                                      std::vector<std::string>{summary_name, "best.yaml", "report.html"});
}

// runs.csv, the summary and best.yaml
void writeSearchFiles(StudyTable& table, const std::string& summary_name, ojson summary, const SearchResult& res,
                      const std::vector<std::string>& keys, const std::string& file, const std::string& text,
                      const std::vector<Override>& base, int metric, bool interrupted) {
  table.writeTable(interrupted ? "interrupted" : "finished", ojson{{"evaluations", res.cases.size()}});
  summary["evaluations"] = res.cases.size();
  summary["resumed"] = res.resumed;
  summary["failed"] = res.failed;
  summary["stop_reason"] = res.stop_reason;
  if (res.best >= 0) {
    ojson best = ojson::object();
    best["evaluation"] = res.best + 1;
    ojson values = ojson::object();
    for (size_t i = 0; i < keys.size(); ++i) values[keys[i]] = res.points[res.best][i];
    best["values"] = values;
    best[metricNames()[metric]] = res.cases[res.best].metric_values[metric];
    summary["best"] = best;
    // best.yaml: the resolved scenario of the best case, runnable as it is
    std::vector<Override> ovs = base;
    for (size_t i = 0; i < keys.size(); ++i) ovs.push_back(Override{keys[i], formatNumber(res.points[res.best][i]), "--key"});
    writeFileAtomic(table.path("best.yaml"), resolvedYaml(parseScenario(text, file, ovs)));
  } else {
    summary["best"] = nullptr;
  }
  summary["status"] = interrupted ? "interrupted" : "finished";
  writeFileAtomic(table.path(summary_name), summary.dump(2) + "\n");
}

}  // namespace

// ---- algorithms -----------------------------------------------------------------------

GoldenSectionResult goldenSectionSearch(const std::function<double(double)>& f, double a, double b, double tol,
                                        bool maximise) {
  if (!(a < b)) throw std::invalid_argument("golden-section search needs a < b");
  if (!(tol > 0.0)) throw std::invalid_argument("golden-section search needs tol > 0");
  GoldenSectionResult r;
  double best_x = a, best_s = -std::numeric_limits<double>::infinity();
  bool any = false;
  // the score is maximised: f or -f, NaN the worst
  auto score = [&](double x) {
    const double v = f(x);
    ++r.evaluations;
    const double s = std::isnan(v) ? -std::numeric_limits<double>::infinity() : (maximise ? v : -v);
    if (!any || s > best_s) {
      best_s = s;
      best_x = x;
      r.fx = v;
      any = true;
    }
    return s;
  };
  const double sa = score(a), sb = score(b);
  double c = b - kInvPhi * (b - a), d = a + kInvPhi * (b - a);
  double sc = score(c), sd = score(d);
  r.bracketed = std::max(sc, sd) > std::max(sa, sb);
  if (r.bracketed) {
    // each step keeps the part holding the better interior point and reuses it (phi^2 = 1 - phi)
    while (b - a > tol) {
      if (sc >= sd) {
        b = d;
        d = c;
        sd = sc;
        c = b - kInvPhi * (b - a);
        sc = score(c);
      } else {
        a = c;
        c = d;
        sc = sd;
        d = a + kInvPhi * (b - a);
        sd = score(d);
      }
    }
  }
  r.final_width = b - a;
  r.x = best_x;
  return r;
}

std::optional<OptimiseMethod> optimiseMethodByName(const std::string& name) {
  if (name == "bobyqa") return OptimiseMethod::Bobyqa;
  if (name == "neldermead" || name == "nelder-mead") return OptimiseMethod::NelderMead;
  if (name == "cobyla") return OptimiseMethod::Cobyla;
  if (name == "crs2" || name == "crs2-lm" || name == "crs2_lm") return OptimiseMethod::Crs2Lm;
  if (name == "isres") return OptimiseMethod::Isres;
  return std::nullopt;
}

std::string optimiseMethodName(OptimiseMethod m) {
  switch (m) {
    case OptimiseMethod::Bobyqa: return "bobyqa";
    case OptimiseMethod::NelderMead: return "neldermead";
    case OptimiseMethod::Cobyla: return "cobyla";
    case OptimiseMethod::Crs2Lm: return "crs2";
    case OptimiseMethod::Isres: return "isres";
  }
  return "?";
}

bool methodTakesConstraints(OptimiseMethod m) { return m == OptimiseMethod::Cobyla || m == OptimiseMethod::Isres; }

OptimiseOutcome optimise(OptimiseMethod method, const OptimiseProblem& p) {
  const size_t n = p.lower.size();
  if (n == 0 || p.upper.size() != n || p.start.size() != n) throw std::invalid_argument("optimise: bounds and start sizes");
  if (!p.constraints.empty() && !methodTakesConstraints(method))
    throw std::invalid_argument(fmt::format("{} takes no constraints (cobyla and isres do)", optimiseMethodName(method)));
  if (p.budget < 1) throw std::invalid_argument("optimise: budget must be at least 1");
  const nlopt::algorithm algo = method == OptimiseMethod::Bobyqa       ? nlopt::LN_BOBYQA
                                : method == OptimiseMethod::NelderMead ? nlopt::LN_NELDERMEAD
                                : method == OptimiseMethod::Cobyla     ? nlopt::LN_COBYLA
                                : method == OptimiseMethod::Crs2Lm     ? nlopt::GN_CRS2_LM
                                                                       : nlopt::GN_ISRES;
  nlopt::srand(p.seed);
  nlopt::opt opt(algo, static_cast<unsigned>(n));
  opt.set_lower_bounds(p.lower);
  opt.set_upper_bounds(p.upper);
  opt.set_maxeval(p.budget);
  std::vector<double> xtol(n);
  for (size_t i = 0; i < n; ++i) xtol[i] = p.xtol_fraction * (p.upper[i] - p.lower[i]);
  opt.set_xtol_abs(xtol);

  struct State {
    const OptimiseProblem* p;
    std::exception_ptr error;
    double worst = -std::numeric_limits<double>::infinity();
    int evaluations = 0;
  } st{&p, nullptr};
  auto objective = [](const std::vector<double>& x, std::vector<double>&, void* data) -> double {
    auto* s = static_cast<State*>(data);
    try {
      double v = s->p->objective(x);
      ++s->evaluations;
      if (std::isnan(v)) return std::isfinite(s->worst) ? s->worst + kFailurePenalty * (1.0 + std::abs(s->worst)) : 1e30;
      s->worst = std::max(s->worst, v);
      return v;
    } catch (...) {
      s->error = std::current_exception();
      throw nlopt::forced_stop();
    }
  };
  opt.set_min_objective(objective, &st);
  struct Con {
    const std::function<double(const std::vector<double>&)>* c;
    State* st;
  };
  std::vector<Con> cons;
  cons.reserve(p.constraints.size());
  for (const auto& c : p.constraints) cons.push_back({&c, &st});
  for (auto& c : cons)
    opt.add_inequality_constraint(
        [](const std::vector<double>& x, std::vector<double>&, void* data) -> double {
          auto* cd = static_cast<Con*>(data);
          try {
            const double v = (*cd->c)(x);
            return std::isnan(v) ? kFailedConstraint : v;
          } catch (...) {
            cd->st->error = std::current_exception();
            throw nlopt::forced_stop();
          }
        },
        &c, 0.0);

  OptimiseOutcome out;
  out.x = p.start;
  for (size_t i = 0; i < n; ++i) out.x[i] = std::clamp(out.x[i], p.lower[i], p.upper[i]);
  try {
    const nlopt::result r = opt.optimize(out.x, out.f);
    switch (r) {
      case nlopt::MAXEVAL_REACHED: out.stop_reason = "budget reached"; break;
      case nlopt::XTOL_REACHED: out.stop_reason = "step below the tolerance"; break;
      case nlopt::FTOL_REACHED: out.stop_reason = "change of the objective below the tolerance"; break;
      case nlopt::STOPVAL_REACHED: out.stop_reason = "stop value reached"; break;
      default: out.stop_reason = fmt::format("NLopt result {}", static_cast<int>(r));
    }
  } catch (const nlopt::forced_stop&) {
    if (st.error) std::rethrow_exception(st.error);
    out.stop_reason = "forced stop";
  } catch (const nlopt::roundoff_limited&) {
    out.stop_reason = "round-off limited";
  } catch (const std::exception& e) {
    if (st.error) std::rethrow_exception(st.error);
    out.stop_reason = fmt::format("NLopt failed: {}", e.what());
  }
  out.evaluations = st.evaluations;
  return out;
}

// ---- parsing ------------------------------------------------------------------------

MetricConstraint parseConstraint(const std::string& text) {
  MetricConstraint c;
  size_t at = text.find("<=");
  c.upper = true;
  if (at == std::string::npos) {
    at = text.find(">=");
    c.upper = false;
  }
  if (at == std::string::npos)
    throw InputError("--constraint", 0, "", fmt::format("expected metric<=value or metric>=value; got '{}'", text));
  c.metric = trim(text.substr(0, at));
  metricIndex(c.metric, "--constraint");
  if (!parseNumber(text.substr(at + 2), c.value))
    throw InputError("--constraint", 0, c.metric, fmt::format("'{}' is not a finite number", trim(text.substr(at + 2))));
  return c;
}

KeyBounds parseKeyBounds(const std::string& text) {
  const Override ov = parseOverride(text, "--key");
  KeyBounds k;
  k.key = ov.key;
  const std::string rhs = trim(ov.value);
  const size_t colon = rhs.find(':');
  if (colon == std::string::npos || !parseNumber(rhs.substr(0, colon), k.lower) || !parseNumber(rhs.substr(colon + 1), k.upper))
    throw InputError("--key", 0, k.key, fmt::format("expected key=lower:upper with numbers; got '{}'", rhs));
  if (!(k.lower < k.upper))
    throw InputError("--key", 0, k.key, fmt::format("lower bound {} is not below upper bound {}", formatNumber(k.lower), formatNumber(k.upper)));
  return k;
}

// ---- studies --------------------------------------------------------------------------

SearchResult runGoldenSectionSearch(const std::string& file, const SearchOptions& o) {
  const int metric = metricIndex(o.metric, o.maximise ? "--maximise" : "--minimise");
  if (!(o.bracket_lo < o.bracket_hi))
    throw InputError("--bracket", 0, "", fmt::format("{},{} is not an interval a,b with a < b", formatNumber(o.bracket_lo), formatNumber(o.bracket_hi)));
  if (!(o.tol > 0.0) || !(o.tol < o.bracket_hi - o.bracket_lo))
    throw InputError("--tol", 0, "", fmt::format("{} must be above 0 and below the bracket's width", formatNumber(o.tol)));
  const std::string text = readFileText(file);
  refuseIntegerKeys(loadScenario(file, o.overrides), {o.key}, "golden-section search");
  checkKeysAt(file, text, o.overrides, {KeyBounds{o.key, o.bracket_lo, o.bracket_hi}});
  // a golden-section search is sequential: under MPI rank 0 runs it alone
  if (distributedRank() != 0) return SearchResult{};
  auto table = openTable(o, "search", file, text, {o.key},
                         ojson{{"key", o.key}, {"bracket", {o.bracket_lo, o.bracket_hi}}, {"tol", o.tol}}, "search.json");
  CaseEvaluator eval(file, text, o.overrides, {o.key}, table.get(), o.progress, "search");
  SearchResult res;
  bool interrupted = false;
  GoldenSectionResult g;
  try {
    g = goldenSectionSearch(
        [&](double x) {
          const CaseResult& cr = eval.evaluate({x});
          return cr.completed ? cr.metric_values[metric] : std::numeric_limits<double>::quiet_NaN();
        },
        o.bracket_lo, o.bracket_hi, o.tol, o.maximise);
    res.bracketed = g.bracketed;
    res.stop_reason = g.bracketed ? fmt::format("bracket narrower than {}", formatNumber(o.tol))
                                  : "the bracket does not bracket an interior optimum";
  } catch (const SearchCancelled&) {
    interrupted = true;
    res.stop_reason = "interrupted";
  }
  eval.finishProgress();
  res.cases = eval.cases();
  res.points = eval.points();
  res.resumed = eval.resumed();
  res.best = bestCase(res.cases, metric, o.maximise, {});
  for (const auto& c : res.cases) res.failed += c.completed ? 0 : 1;
  if (table) {
    ojson summary = ojson::object();
    summary["snakesim_version"] = snakesimVersion();
    summary["scenario_file"] = file;
    summary["method"] = "golden-section";
    summary["key"] = o.key;
    summary["bracket"] = {o.bracket_lo, o.bracket_hi};
    summary["tol"] = o.tol;
    summary[o.maximise ? "maximise" : "minimise"] = o.metric;
    summary["bracketed"] = res.bracketed;
    summary["final_width"] = g.final_width;
    writeSearchFiles(*table, "search.json", summary, res, {o.key}, file, text, o.overrides, metric, interrupted);
  }
  if (interrupted)
    throw StudyInterrupted(studyInterruptSignal(), static_cast<int>(res.cases.size()), static_cast<int>(res.cases.size()) + 1,
                           table ? table->path("runs.csv") : "(nowhere: no --out)");
  return res;
}

SearchResult runOptimisation(const std::string& file, const SearchOptions& o) {
  const int metric = metricIndex(o.metric, o.maximise ? "--maximise" : "--minimise");
  if (o.keys.empty()) throw InputError("--key", 0, "", "give at least one --key KEY=lower:upper");
  if (o.budget < 1) throw InputError("--budget", 0, "", fmt::format("{} evaluations: the budget must be at least 1", o.budget));
  if (!o.constraints.empty() && !methodTakesConstraints(o.method))
    throw InputError("--constraint", 0, "",
                     fmt::format("method {} takes no constraints; use --method cobyla or isres", optimiseMethodName(o.method)));
  const std::string text = readFileText(file);
  {
    std::vector<std::string> names;
    for (const auto& k : o.keys) names.push_back(k.key);
    refuseIntegerKeys(loadScenario(file, o.overrides), names, fmt::format("{} (NLopt)", optimiseMethodName(o.method)));
  }
  checkKeysAt(file, text, o.overrides, o.keys);
  // NLopt evaluates one point at a time: under MPI rank 0 runs the search alone
  if (distributedRank() != 0) return SearchResult{};
  std::vector<std::string> keys;
  ojson kj = ojson::array(), cj = ojson::array();
  for (const auto& k : o.keys) {
    keys.push_back(k.key);
    kj.push_back({{"key", k.key}, {"lower", k.lower}, {"upper", k.upper}});
  }
  for (const auto& c : o.constraints) cj.push_back({{"metric", c.metric}, {"op", c.upper ? "<=" : ">="}, {"value", c.value}});
  // the budget is not part of the identity: a resumed search may be given more
  auto table = openTable(o, "optimise", file, text, keys,
                         ojson{{"keys", kj}, {"method", optimiseMethodName(o.method)}, {"constraints", cj}, {"seed", o.seed}},
                         "optimise.json");
  CaseEvaluator eval(file, text, o.overrides, keys, table.get(), o.progress, "optimise");

  OptimiseProblem p;
  for (const auto& k : o.keys) {
    p.lower.push_back(k.lower);
    p.upper.push_back(k.upper);
    p.start.push_back(0.5 * (k.lower + k.upper));  // the middle of the box
  }
  p.budget = o.budget;
  p.seed = o.seed;
  // the case at the last point (NLopt evaluates the constraints where it evaluated the objective)
  auto case_at = [&](const std::vector<double>& x) -> const CaseResult& {
    if (!eval.points().empty() && eval.points().back() == x) return eval.cases().back();
    return eval.evaluate(x);
  };
  p.objective = [&](const std::vector<double>& x) {
    const CaseResult& cr = eval.evaluate(x);
    if (!cr.completed) return std::numeric_limits<double>::quiet_NaN();
    return o.maximise ? -cr.metric_values[metric] : cr.metric_values[metric];
  };
  for (const auto& c : o.constraints) {
    const int ci = metricIndex(c.metric, "--constraint");
    p.constraints.push_back([&, c, ci](const std::vector<double>& x) {
      const CaseResult& cr = case_at(x);
      if (!cr.completed) return std::numeric_limits<double>::quiet_NaN();
      return c.upper ? cr.metric_values[ci] - c.value : c.value - cr.metric_values[ci];
    });
  }
  SearchResult res;
  bool interrupted = false;
  try {
    res.stop_reason = optimise(o.method, p).stop_reason;
  } catch (const SearchCancelled&) {
    interrupted = true;
    res.stop_reason = "interrupted";
  }
  eval.finishProgress();
  res.cases = eval.cases();
  res.points = eval.points();
  res.resumed = eval.resumed();
  res.best = bestCase(res.cases, metric, o.maximise, o.constraints);
  for (const auto& c : res.cases) res.failed += c.completed ? 0 : 1;
  if (table) {
    ojson summary = ojson::object();
    summary["snakesim_version"] = snakesimVersion();
    summary["scenario_file"] = file;
    summary["method"] = optimiseMethodName(o.method);
    summary["keys"] = kj;
    summary["constraints"] = cj;
    summary["budget"] = o.budget;
    summary["seed"] = o.seed;
    summary[o.maximise ? "maximise" : "minimise"] = o.metric;
    writeSearchFiles(*table, "optimise.json", summary, res, keys, file, text, o.overrides, metric, interrupted);
  }
  if (interrupted)
    throw StudyInterrupted(studyInterruptSignal(), static_cast<int>(res.cases.size()), o.budget,
                           table ? table->path("runs.csv") : "(nowhere: no --out)");
  return res;
}

}  // namespace snakesim
