// Taguchi analysis: S/N ratios, the incomplete beta and F distribution
// against closed forms and tabulated values, ANOVA recovering known effects
// (SS adding up to the total, pooled columns as error), the prediction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "snakesim/studies/taguchi.hpp"

namespace snakesim {
namespace {

constexpr double kExact = 1e-12;        // closed forms evaluated in double
constexpr double kTable = 2e-6;         // p at a critical value printed to 7 digits
constexpr double kSsTolerance = 1e-9;   // sums of squares of O(100)

TEST(SignalToNoise, ThePaperFormsAndTheirInverses) {
  // paper 002 Table 2 row 1: 5.44 J/m gives -14.71 dB
  EXPECT_NEAR(snSmallerTheBetter({5.44}), -14.71, 0.005);
  EXPECT_NEAR(snSmallerTheBetter({1.0, 3.0}), -10.0 * std::log10(5.0), kExact);
  EXPECT_NEAR(snLargerTheBetter({2.0}), 20.0 * std::log10(2.0), kExact);
  EXPECT_NEAR(snLargerTheBetter({1.0, 0.5}), -10.0 * std::log10(2.5), kExact);
  EXPECT_NEAR(snNominalTheBest({1.1, 0.9}, 1.0), 20.0, kExact);
  EXPECT_NEAR(snNominalMeanOverSpread({9.0, 11.0}), 10.0 * std::log10(100.0 / 2.0), kExact);
  EXPECT_THROW(snNominalMeanOverSpread({1.0}), std::invalid_argument);
  // everything scaling with k shifts smaller-the-better by -20 log10 k
  EXPECT_NEAR(snSmallerTheBetter({1.4 * 3.0}) - snSmallerTheBetter({3.0}), -20.0 * std::log10(1.4), kExact);
}

TEST(IncompleteBeta, ClosedForms) {
  for (double x : {0.0, 0.05, 0.3, 0.5, 0.77, 0.999, 1.0}) {
    EXPECT_NEAR(regularisedIncompleteBeta(1.0, 1.0, x), x, kExact);
    EXPECT_NEAR(regularisedIncompleteBeta(2.5, 1.0, x), std::pow(x, 2.5), kExact);
    EXPECT_NEAR(regularisedIncompleteBeta(1.0, 3.5, x), 1.0 - std::pow(1.0 - x, 3.5), kExact);
    EXPECT_NEAR(regularisedIncompleteBeta(3.0, 7.0, x) + regularisedIncompleteBeta(7.0, 3.0, 1.0 - x), 1.0, kExact);
  }
  for (double a : {0.5, 2.0, 9.0, 40.0}) EXPECT_NEAR(regularisedIncompleteBeta(a, a, 0.5), 0.5, kExact);
  // I_p(k, n - k + 1) = P(Binomial(n, p) >= k)
  const int n = 20;
  const double p = 0.3;
  for (int k = 1; k <= n; ++k) {
    double tail = 0.0;
    for (int j = k; j <= n; ++j)
      tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0)) * std::pow(p, j) *
              std::pow(1.0 - p, n - j);
    EXPECT_NEAR(regularisedIncompleteBeta(k, n - k + 1.0, p), tail, 1e-12) << k;
  }
  EXPECT_THROW(regularisedIncompleteBeta(0.0, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(regularisedIncompleteBeta(1.0, 1.0, 1.5), std::invalid_argument);
}

TEST(FDistribution, ClosedFormsAndTabulatedCriticalValues) {
  // d1 = 2: P(F > f) = (1 + 2 f / d2)^(-d2 / 2)
  for (double d2 : {1.0, 4.0, 18.0, 21.0})
    for (double f : {0.1, 1.0, 3.0, 30.0}) EXPECT_NEAR(fDistributionSf(f, 2.0, d2), std::pow(1.0 + 2.0 * f / d2, -d2 / 2.0), kExact);
  // F(d, d) is symmetric about 1 in log f
  for (double d : {1.0, 3.0, 18.0}) EXPECT_NEAR(fDistributionSf(1.0, d, d), 0.5, kExact);
  // F(1, d) = t(d)^2: t_{0.975}(10) = 2.228139 gives p = 0.05
  EXPECT_NEAR(fDistributionSf(2.228139 * 2.228139, 1.0, 10.0), 0.05, kTable);
  // critical values (e.g. R's qf(0.95, 3, 18) = 3.159908)
  EXPECT_NEAR(fDistributionSf(3.159908, 3.0, 18.0), 0.05, kTable);
  EXPECT_NEAR(fDistributionSf(4.413873, 1.0, 18.0), 0.05, kTable);
  EXPECT_NEAR(fDistributionSf(2.866081, 4.0, 20.0), 0.05, kTable);
  EXPECT_NEAR(fDistributionSf(10.04429, 1.0, 10.0), 0.01, kTable);
  EXPECT_NEAR(fDistributionSf(3.072467, 3.0, 21.0), 0.05, kTable);
  EXPECT_EQ(fDistributionSf(0.0, 3.0, 18.0), 1.0);
  EXPECT_EQ(fDistributionSf(INFINITY, 3.0, 18.0), 0.0);
  // very large F: tiny but positive, decreasing
  const double p1 = fDistributionSf(1000.0, 3.0, 18.0), p2 = fDistributionSf(8000.0, 3.0, 18.0);
  EXPECT_GT(p1, 0.0);
  EXPECT_LT(p2, p1);
  EXPECT_LT(p1, 1e-15);
}

// A response built from known zero-mean effects on chosen columns.
std::vector<double> additiveResponse(const OrthogonalArray& a, const std::vector<int>& cols,
                                     const std::vector<std::vector<double>>& effects, double grand) {
  std::vector<double> y(a.runs(), grand);
  for (int r = 0; r < a.runs(); ++r)
    for (size_t i = 0; i < cols.size(); ++i) y[r] += effects[i][a.table[r][cols[i]]];
  return y;
}

// SS of a zero-mean effect on a balanced column: (N / levels) sum e_l^2.
double effectSs(const OrthogonalArray& a, const std::vector<double>& e) {
  double s = 0.0;
  for (double v : e) s += v * v;
  return a.runs() / static_cast<double>(e.size()) * s;
}

std::vector<double> zeroMean(std::vector<double> e) {
  double m = 0.0;
  for (double v : e) m += v;
  m /= e.size();
  for (double& v : e) v -= m;
  return e;
}

TEST(Anova, RecoversKnownEffectsOnEveryArrayAndAddsUp) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const auto& name : standardArrayNames()) {
    const OrthogonalArray a = standardArray(name);
    // factors on the first min(3, columns - 1) columns, a smaller "noise" effect on the last column
    const int nf = std::min(3, a.columns() - 1);
    std::vector<int> cols;
    std::vector<std::string> names;
    std::vector<std::vector<double>> effects;
    for (int c = 0; c < nf; ++c) {
      cols.push_back(c);
      names.push_back("f" + std::to_string(c));
      std::vector<double> e(a.levels[c]);
      for (double& v : e) v = u(rng);
      effects.push_back(zeroMean(e));
    }
    std::vector<double> noise(a.levels[a.columns() - 1]);
    for (double& v : noise) v = 0.1 * u(rng);
    noise = zeroMean(noise);
    std::vector<int> all = cols;
    all.push_back(a.columns() - 1);
    std::vector<std::vector<double>> all_effects = effects;
    all_effects.push_back(noise);
    const std::vector<double> y = additiveResponse(a, all, all_effects, 10.0);
    const AnovaTable t = anova(a, cols, names, y);
    ASSERT_EQ(t.rows.size(), static_cast<size_t>(nf + 2)) << name;
    double sum = 0.0;
    for (int f = 0; f < nf; ++f) {
      EXPECT_NEAR(t.rows[f].ss, effectSs(a, effects[f]), kSsTolerance) << name << " " << names[f];
      EXPECT_EQ(t.rows[f].df, a.levels[f] - 1);
      sum += t.rows[f].ss;
    }
    const AnovaRow& err = t.rows[nf];
    const AnovaRow& tot = t.rows[nf + 1];
    EXPECT_EQ(err.source, "error");
    EXPECT_NEAR(err.ss, effectSs(a, noise), kSsTolerance) << name;  // the pooled column holds the noise
    EXPECT_NEAR(sum + err.ss, tot.ss, kSsTolerance) << name;
    EXPECT_EQ(tot.df, a.runs() - 1);
    EXPECT_EQ(static_cast<int>(t.pooled_columns.size()), a.columns() - nf);
    double pct = 0.0;
    for (int i = 0; i <= nf; ++i) pct += t.rows[i].contribution_percent;
    EXPECT_NEAR(pct, 100.0, 1e-9);
    for (int f = 0; f < nf; ++f) {
      ASSERT_TRUE(t.rows[f].f.has_value());
      EXPECT_NEAR(*t.rows[f].f, t.rows[f].ms / err.ms, 1e-9 * *t.rows[f].f);
      EXPECT_NEAR(*t.rows[f].p, fDistributionSf(*t.rows[f].f, t.rows[f].df, err.df), kExact);
    }
  }
}

TEST(Anova, L32CarriesThreeDegreesOfFreedomOutsideItsColumns) {
  // 1 + 9 x 3 = 28 of 31: paper 002's DF (1 + 3 + 3 + 3 + 18) do not add up to its total 31
  const OrthogonalArray a = standardArray("L32");
  const std::vector<double> y = additiveResponse(a, {0, 1, 2, 3}, {{-1, 1}, {-2, 0, 1, 1}, {0, 0, 1, -1}, {3, -1, -1, -1}}, 5.0);
  const AnovaTable t = anova(a, {0, 1, 2, 3}, {"K_n", "l", "m", "alpha"}, y);
  EXPECT_EQ(t.df_outside_columns, 3);
  EXPECT_EQ(t.rows[4].df, 21);  // 18 pooled + 3
  EXPECT_NEAR(t.rows[4].ss, 0.0, kSsTolerance);
  EXPECT_NE(t.pooled_note.find("6 unassigned column(s) [5 6 7 8 9 10] (18 DF) + 3 DF"), std::string::npos) << t.pooled_note;
}

TEST(Anova, SaturatedDesignHasNoFOrP) {
  const OrthogonalArray a = standardArray("L9");
  const std::vector<double> y = additiveResponse(a, {0, 1, 2, 3}, {{1, 0, -1}, {0, 1, -1}, {2, -1, -1}, {0, 0, 0}}, 1.0);
  const AnovaTable t = anova(a, {0, 1, 2, 3}, {"a", "b", "c", "d"}, y);
  EXPECT_EQ(t.rows[4].df, 0);
  for (int f = 0; f < 4; ++f) EXPECT_FALSE(t.rows[f].f.has_value());
}

// The 8 cases of a 2 x 4 full factorial (K, alpha) with a response that has an interaction.
struct Factorial24 {
  std::vector<std::vector<int>> cases;
  std::vector<double> y;
};
Factorial24 factorial24() {
  Factorial24 d;
  const double k_effect[2] = {-1.0, 1.0}, a_effect[4] = {0.5, -0.2, 0.3, -0.6};
  for (int k = 0; k < 2; ++k)
    for (int a = 0; a < 4; ++a) {
      d.cases.push_back({k, a});
      d.y.push_back(10.0 + k_effect[k] + a_effect[a] + 0.1 * (k == 1 && a == 2) - 0.05 * (k == 0 && a == 3));
    }
  return d;
}

TEST(Anova, DistinctCasesCarryTheErrorAndRepeatsDoNot) {
  const Factorial24 d = factorial24();
  const AnovaTable t = anovaOfCases(d.cases, {2, 4}, {"K", "alpha"}, d.y);
  ASSERT_EQ(t.rows.size(), 4u);
  // 8 cases: 7 DF, 1 + 3 for the factors, 3 for the error (the K x alpha interaction)
  EXPECT_EQ(t.rows[0].df, 1);
  EXPECT_EQ(t.rows[1].df, 3);
  EXPECT_EQ(t.rows[2].df, 3);
  EXPECT_EQ(t.rows[3].df, 7);
  // the interaction by hand: the residual of the additive fit
  double grand = 0.0;
  for (double v : d.y) grand += v / 8.0;
  std::vector<double> k_mean(2, 0.0), a_mean(4, 0.0);
  for (size_t i = 0; i < 8; ++i) {
    k_mean[d.cases[i][0]] += d.y[i] / 4.0;
    a_mean[d.cases[i][1]] += d.y[i] / 2.0;
  }
  double ss_res = 0.0;
  for (size_t i = 0; i < 8; ++i) {
    const double fit = k_mean[d.cases[i][0]] + a_mean[d.cases[i][1]] - grand;
    ss_res += (d.y[i] - fit) * (d.y[i] - fit);
  }
  EXPECT_NEAR(t.rows[2].ss, ss_res, kSsTolerance);
  ASSERT_TRUE(t.rows[0].f.has_value());
  EXPECT_NEAR(*t.rows[0].f, t.rows[0].ss / (ss_res / 3.0), 1e-9 * *t.rows[0].f);
  EXPECT_NEAR(*t.rows[0].p, fDistributionSf(*t.rows[0].f, 1.0, 3.0), kExact);
  // the same 8 cases each given 4 times claim 24 error DF that deterministic repeats do not have:
  // the SS are the same, the F is inflated (what L32 did to the README example)
  std::vector<std::vector<int>> repeated;
  std::vector<double> y4;
  for (int rep = 0; rep < 4; ++rep)
    for (size_t i = 0; i < 8; ++i) {
      repeated.push_back(d.cases[i]);
      y4.push_back(d.y[i]);
    }
  const AnovaTable as_replicates = anovaOfCases(repeated, {2, 4}, {"K", "alpha"}, y4);
  EXPECT_EQ(as_replicates.rows[2].df, 27);
  EXPECT_NEAR(as_replicates.rows[0].ss, 4.0 * t.rows[0].ss, kSsTolerance);
  EXPECT_GT(*as_replicates.rows[0].f, 8.0 * *t.rows[0].f);
}

TEST(Anova, PoolingMovesAFactorIntoTheError) {
  const Factorial24 d = factorial24();
  const AnovaTable plain = anovaOfCases(d.cases, {2, 4}, {"K", "alpha"}, d.y);
  const AnovaTable t = anovaOfCases(d.cases, {2, 4}, {"K", "alpha"}, d.y, {"alpha"});
  EXPECT_EQ(t.pooled_factors, (std::vector<std::string>{"alpha"}));
  EXPECT_TRUE(t.rows[1].pooled);
  EXPECT_FALSE(t.rows[0].pooled);
  EXPECT_FALSE(t.rows[1].f.has_value());
  EXPECT_FALSE(t.rows[1].p.has_value());
  // SS and contribution of the pooled factor stay on its line; the error holds them too
  EXPECT_NEAR(t.rows[1].ss, plain.rows[1].ss, kSsTolerance);
  EXPECT_EQ(t.rows[2].df, 6);
  EXPECT_NEAR(t.rows[2].ss, plain.rows[2].ss + plain.rows[1].ss, kSsTolerance);
  EXPECT_NEAR(*t.rows[0].f, t.rows[0].ss / (t.rows[2].ss / 6.0), 1e-9 * *t.rows[0].f);
  EXPECT_NEAR(*t.rows[0].p, fDistributionSf(*t.rows[0].f, 1.0, 6.0), kExact);
  EXPECT_NE(t.pooled_note.find("pooled factor(s) alpha (3 DF)"), std::string::npos) << t.pooled_note;
  EXPECT_THROW(anovaOfCases(d.cases, {2, 4}, {"K", "alpha"}, d.y, {"beta"}), std::invalid_argument);
}

TEST(Anova, ZeroErrorDfGivesSsAndContributionButNoFOrP) {
  // K x alpha as a third factor (8 levels would be needed): use the L8(4^1 2^4) saturated instead
  const OrthogonalArray a = standardArray("L8(4^1 2^4)");
  const std::vector<double> y = additiveResponse(a, {0, 1, 2, 3, 4}, {{1, 0, -1, 0}, {0.5, -0.5}, {0.2, -0.2}, {0, 0}, {1, -1}}, 3.0);
  const AnovaTable t = anova(a, {0, 1, 2, 3, 4}, {"a", "b", "c", "d", "e"}, y);
  EXPECT_EQ(t.rows[5].df, 0);
  double pct = 0.0;
  for (int f = 0; f < 5; ++f) {
    EXPECT_FALSE(t.rows[f].f.has_value());
    EXPECT_FALSE(t.rows[f].p.has_value());
    pct += t.rows[f].contribution_percent;
  }
  EXPECT_NEAR(pct, 100.0, 1e-9);
  EXPECT_NE(t.pooled_note.find("F and p are not available"), std::string::npos) << t.pooled_note;
  // pooling the smallest factors gives the others F and p (Taguchi practice)
  const AnovaTable p = anova(a, {0, 1, 2, 3, 4}, {"a", "b", "c", "d", "e"}, y, {"c", "d"});
  EXPECT_EQ(p.rows[5].df, 2);
  EXPECT_TRUE(p.rows[0].f.has_value());
  EXPECT_FALSE(p.rows[2].f.has_value());
}

TEST(Anova, CasesThatAreNotOrthogonalAreRefused) {
  EXPECT_THROW(anovaOfCases({{0, 0}, {0, 1}, {1, 0}, {1, 1}, {0, 0}}, {2, 2}, {"a", "b"}, {1, 2, 3, 4, 5}),
               std::invalid_argument);
}

TEST(Prediction, AdditiveModelFindsTheBestCombination) {
  const OrthogonalArray a = standardArray("L32");
  const std::vector<int> cols = {0, 1, 2, 3};
  const std::vector<std::vector<double>> effects = {{2, -2}, {-1, -0.5, 0.5, 1}, {0.7, 0.1, -0.3, -0.5}, {-0.2, 0.6, -0.1, -0.3}};
  const std::vector<double> sn = additiveResponse(a, cols, effects, -20.0);
  std::vector<double> response;
  for (double s : sn) response.push_back(std::pow(10.0, -s / 20.0));
  const std::vector<std::vector<std::string>> values = {{"1", "2"}, {"a", "b", "c", "d"}, {"a", "b", "c", "d"}, {"a", "b", "c", "d"}};
  const auto me = mainEffects(a, cols, {"K", "l", "m", "alpha"}, values, sn, response);
  ASSERT_EQ(me.size(), 4u);
  for (size_t f = 0; f < 4; ++f)
    for (size_t l = 0; l < effects[f].size(); ++l) EXPECT_NEAR(me[f].mean_sn[l], -20.0 + effects[f][l], kExact);
  EXPECT_EQ(me[0].rank, 1);  // K: delta 4
  EXPECT_EQ(me[1].rank, 2);  // l: delta 2
  const TaguchiPrediction p = predictOptimum(me, sn, response, SnGoal::Smaller);
  EXPECT_EQ(p.levels, (std::vector<int>{0, 3, 0, 1}));
  EXPECT_NEAR(p.predicted_sn, -20.0 + 2 + 1 + 0.7 + 0.6, kExact);
  ASSERT_TRUE(p.predicted_response_from_sn.has_value());
  EXPECT_NEAR(snRatio(SnGoal::Smaller, *p.predicted_response_from_sn), p.predicted_sn, kExact);
}

}  // namespace
}  // namespace snakesim
