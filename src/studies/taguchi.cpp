#include "snakesim/studies/taguchi.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

namespace {

// continued fraction of I_x(a, b): iterations and its convergence test
constexpr int kBetaMaxIterations = 500;
constexpr double kBetaEpsilon = 1e-15;
constexpr double kBetaTiny = 1e-300;

double mean(const std::vector<double>& v) {
  if (v.empty()) throw std::invalid_argument("S/N ratio of no values");
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Lentz's evaluation of the continued fraction for I_x(a, b) (valid for x < (a + 1) / (a + b + 2)).
double betaContinuedFraction(double a, double b, double x) {
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < kBetaTiny) d = kBetaTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kBetaMaxIterations; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kBetaTiny) d = kBetaTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kBetaTiny) c = kBetaTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kBetaTiny) d = kBetaTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kBetaTiny) c = kBetaTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kBetaEpsilon) return h;
  }
  return h;  // converged to the iteration limit's accuracy
}

}  // namespace

std::string pooledNoteTail(const AnovaTable& t, int df_pooled, int df_error) {
  std::string s;
  if (!t.pooled_factors.empty())
    s += fmt::format(" + pooled factor(s) {} ({} DF)", fmt::join(t.pooled_factors, " "), df_pooled);
  if (df_error == 0) s += "; no error DF, so F and p are not available (pool factors into the error with --pool)";
  return s;
}

std::string snGoalName(SnGoal goal) {
  switch (goal) {
    case SnGoal::Smaller: return "smaller";
    case SnGoal::Larger: return "larger";
    case SnGoal::Nominal: return "nominal";
  }
  return "?";
}

double snSmallerTheBetter(const std::vector<double>& y) {
  std::vector<double> y2;
  for (double v : y) y2.push_back(v * v);
  return -10.0 * std::log10(mean(y2));  // paper 002 eqs 17-18
}

double snLargerTheBetter(const std::vector<double>& y) {
  std::vector<double> inv;
  for (double v : y) inv.push_back(1.0 / (v * v));
  return -10.0 * std::log10(mean(inv));
}

double snNominalTheBest(const std::vector<double>& y, double target) {
  std::vector<double> d2;
  for (double v : y) d2.push_back((v - target) * (v - target));
  return -10.0 * std::log10(mean(d2));
}

double snNominalMeanOverSpread(const std::vector<double>& y) {
  if (y.size() < 2) throw std::invalid_argument("nominal-the-best S/N without a target needs two or more replicates");
  const double m = mean(y);
  double s2 = 0.0;
  for (double v : y) s2 += (v - m) * (v - m);
  s2 /= static_cast<double>(y.size() - 1);
  return 10.0 * std::log10(m * m / s2);
}

double snRatio(SnGoal goal, double y, double target) {
  switch (goal) {
    case SnGoal::Smaller: return snSmallerTheBetter({y});
    case SnGoal::Larger: return snLargerTheBetter({y});
    case SnGoal::Nominal: return snNominalTheBest({y}, target);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double regularisedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0))
    throw std::invalid_argument(fmt::format("incomplete beta I_x(a, b) with a = {}, b = {}, x = {}", a, b, x));
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  // x^a (1-x)^b / (a B(a, b)), in logs
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * betaContinuedFraction(a, b, x) / a;
  // symmetry I_x(a, b) = 1 - I_{1-x}(b, a) where the fraction converges fast
  return 1.0 - std::exp(log_front) * betaContinuedFraction(b, a, 1.0 - x) / b;
}

double fDistributionSf(double f, double d1, double d2) {
  if (!(d1 > 0.0) || !(d2 > 0.0)) throw std::invalid_argument("F distribution needs positive degrees of freedom");
  if (std::isnan(f)) return f;
  if (f <= 0.0) return 1.0;
  if (std::isinf(f)) return 0.0;
  // P(F > f) = I_{d2 / (d2 + d1 f)}(d2 / 2, d1 / 2)
  return regularisedIncompleteBeta(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f));
}

AnovaTable anovaOfCases(const std::vector<std::vector<int>>& case_levels, const std::vector<int>& factor_levels,
                        const std::vector<std::string>& factor_names, const std::vector<double>& y,
                        const std::vector<std::string>& pool) {
  const int n = static_cast<int>(case_levels.size());
  const size_t nf = factor_levels.size();
  if (static_cast<int>(y.size()) != n) throw std::invalid_argument("anova: one response per case");
  if (factor_names.size() != nf) throw std::invalid_argument("anova: one name per factor");
  for (const auto& c : case_levels)
    if (c.size() != nf) throw std::invalid_argument("anova: one level per factor in each case");
  std::string why;
  if (!hasProportionalFrequencies(case_levels, factor_levels, &why))
    throw std::invalid_argument("anova: the cases are not orthogonal (" + why + ")");
  for (const auto& p : pool)
    if (std::find(factor_names.begin(), factor_names.end(), p) == factor_names.end())
      throw std::invalid_argument(fmt::format("anova: '{}' is pooled but is not a factor", p));
  const double grand = mean(y);
  double ss_total = 0.0;
  for (double v : y) ss_total += (v - grand) * (v - grand);
  AnovaTable t;
  // SS of a factor: sum over levels n_l (ybar_l - ybar)^2
  int df_model = 0, df_pooled = 0;
  double ss_model = 0.0, ss_pooled = 0.0;
  for (size_t f = 0; f < nf; ++f) {
    std::vector<double> sum(factor_levels[f], 0.0);
    std::vector<int> count(factor_levels[f], 0);
    for (int r = 0; r < n; ++r) {
      sum[case_levels[r][f]] += y[r];
      ++count[case_levels[r][f]];
    }
    AnovaRow row;
    row.source = factor_names[f];
    row.df = factor_levels[f] - 1;
    for (int l = 0; l < factor_levels[f]; ++l) {
      const double d = sum[l] / count[l] - grand;
      row.ss += count[l] * d * d;
    }
    row.ms = row.ss / row.df;
    row.pooled = std::find(pool.begin(), pool.end(), row.source) != pool.end();
    df_model += row.df;
    ss_model += row.ss;
    if (row.pooled) {
      df_pooled += row.df;
      ss_pooled += row.ss;
      t.pooled_factors.push_back(row.source);
    }
    t.rows.push_back(row);
  }
  if (n - 1 - df_model < 0)
    throw std::invalid_argument(fmt::format("anova: {} cases cannot hold {} factor DF", n, df_model));
  AnovaRow error;
  error.source = "error";
  // the residual of the unpooled factors; never below zero from round-off
  error.df = (n - 1) - df_model + df_pooled;
  error.ss = std::max(0.0, ss_total - ss_model) + ss_pooled;
  error.ms = error.df > 0 ? error.ss / error.df : 0.0;
  for (auto& row : t.rows) {
    row.contribution_percent = ss_total > 0.0 ? 100.0 * row.ss / ss_total : 0.0;
    if (error.df > 0 && !row.pooled) {
      row.f = error.ms > 0.0 ? row.ms / error.ms : std::numeric_limits<double>::infinity();
      row.p = fDistributionSf(*row.f, row.df, error.df);
    }
  }
  error.contribution_percent = ss_total > 0.0 ? 100.0 * error.ss / ss_total : 0.0;
  t.rows.push_back(error);
  AnovaRow total;
  total.source = "total";
  total.df = n - 1;
  total.ss = ss_total;
  total.ms = n > 1 ? ss_total / (n - 1) : 0.0;
  total.contribution_percent = 100.0;
  t.rows.push_back(total);
  t.pooled_note = fmt::format("error = residual of the {} cases ({} DF)", n, (n - 1) - df_model) +
                  pooledNoteTail(t, df_pooled, error.df);
  return t;
}

namespace {

// The factors' levels and each run's level of each factor, from the array's factor columns.
std::pair<std::vector<int>, std::vector<std::vector<int>>> columnsOf(const OrthogonalArray& array,
                                                                     const std::vector<int>& factor_columns) {
  std::vector<int> levels;
  for (int c : factor_columns) levels.push_back(array.levels[c]);
  std::vector<std::vector<int>> rows;
  for (const auto& run : array.table) {
    std::vector<int> r;
    for (int c : factor_columns) r.push_back(run[c]);
    rows.push_back(r);
  }
  return {levels, rows};
}

}  // namespace

AnovaTable anova(const OrthogonalArray& array, const std::vector<int>& factor_columns,
                 const std::vector<std::string>& factor_names, const std::vector<double>& y,
                 const std::vector<std::string>& pool) {
  const int n = array.runs();
  if (static_cast<int>(y.size()) != n) throw std::invalid_argument("anova: one response per run");
  if (factor_columns.size() != factor_names.size()) throw std::invalid_argument("anova: one name per factor column");
  const auto [levels, rows] = columnsOf(array, factor_columns);
  AnovaTable t = anovaOfCases(rows, levels, factor_names, y, pool);
  int df_columns = 0, df_factors = 0;
  for (int l : levels) df_factors += l - 1;
  for (int c = 0; c < array.columns(); ++c) {
    df_columns += array.levels[c] - 1;
    if (std::find(factor_columns.begin(), factor_columns.end(), c) == factor_columns.end()) t.pooled_columns.push_back(c);
  }
  t.df_outside_columns = (n - 1) - df_columns;
  const int df_unassigned = (n - 1) - df_factors - t.df_outside_columns;
  std::string cols;
  for (int c : t.pooled_columns) cols += fmt::format("{}{}", cols.empty() ? "" : " ", c + 1);
  std::string note = fmt::format("error = {} unassigned column(s) [{}] ({} DF){}", t.pooled_columns.size(), cols,
                                 df_unassigned,
                                 t.df_outside_columns > 0
                                     ? fmt::format(" + {} DF that no column of {} carries", t.df_outside_columns, array.name)
                                     : "");
  int df_pooled = 0;
  for (const auto& row : t.rows)
    if (row.pooled) df_pooled += row.df;
  t.pooled_note = note + pooledNoteTail(t, df_pooled, t.rows[t.rows.size() - 2].df);
  return t;
}

std::vector<MainEffect> mainEffectsOfCases(const std::vector<std::vector<int>>& case_levels,
                                           const std::vector<int>& factor_levels,
                                           const std::vector<std::string>& factor_names,
                                           const std::vector<std::vector<std::string>>& factor_values,
                                           const std::vector<double>& sn, const std::vector<double>& response) {
  std::vector<MainEffect> effects;
  for (size_t f = 0; f < factor_levels.size(); ++f) {
    const int nl = factor_levels[f];
    MainEffect e;
    e.factor = factor_names[f];
    e.values = factor_values[f];
    e.mean_sn.assign(nl, 0.0);
    e.mean_response.assign(nl, 0.0);
    e.count.assign(nl, 0);
    for (size_t r = 0; r < case_levels.size(); ++r) {
      const int l = case_levels[r][f];
      e.mean_sn[l] += sn[r];
      e.mean_response[l] += response[r];
      ++e.count[l];
    }
    for (int l = 0; l < nl; ++l) {
      if (e.count[l] == 0) throw std::invalid_argument(fmt::format("main effects: {} has no case at level {}", e.factor, l + 1));
      e.mean_sn[l] /= e.count[l];
      e.mean_response[l] /= e.count[l];
    }
    const auto [lo, hi] = std::minmax_element(e.mean_sn.begin(), e.mean_sn.end());
    e.delta_sn = *hi - *lo;
    effects.push_back(e);
  }
  // rank by delta, the largest first (stable for ties)
  std::vector<size_t> order(effects.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return effects[a].delta_sn > effects[b].delta_sn; });
  for (size_t i = 0; i < order.size(); ++i) effects[order[i]].rank = static_cast<int>(i) + 1;
  return effects;
}

std::vector<MainEffect> mainEffects(const OrthogonalArray& array, const std::vector<int>& factor_columns,
                                    const std::vector<std::string>& factor_names,
                                    const std::vector<std::vector<std::string>>& factor_values,
                                    const std::vector<double>& sn, const std::vector<double>& response) {
  const auto [levels, rows] = columnsOf(array, factor_columns);
  return mainEffectsOfCases(rows, levels, factor_names, factor_values, sn, response);
}

TaguchiPrediction predictOptimum(const std::vector<MainEffect>& effects, const std::vector<double>& sn,
                                 const std::vector<double>& response, SnGoal goal) {
  TaguchiPrediction p;
  const double sn_bar = mean(sn), y_bar = mean(response);
  p.predicted_sn = sn_bar;
  p.predicted_response_additive = y_bar;
  for (const auto& e : effects) {
    const int best = static_cast<int>(std::max_element(e.mean_sn.begin(), e.mean_sn.end()) - e.mean_sn.begin());
    p.levels.push_back(best);
    p.predicted_sn += e.mean_sn[best] - sn_bar;
    p.predicted_response_additive += e.mean_response[best] - y_bar;
  }
  // the single response with that S/N: eta = -20 log10 y (smaller), +20 log10 y (larger)
  if (goal == SnGoal::Smaller) p.predicted_response_from_sn = std::pow(10.0, -p.predicted_sn / 20.0);
  if (goal == SnGoal::Larger) p.predicted_response_from_sn = std::pow(10.0, p.predicted_sn / 20.0);
  return p;
}

}  // namespace snakesim
