#pragma once
/// Taguchi analysis (paper 002 sec. III): signal-to-noise ratios, main
/// effects per factor and level, ANOVA with the unassigned columns pooled as
/// error, F-distribution p-values, and the additive-model prediction of the
/// optimum. Pure functions on numbers; running the design is
/// studies/taguchi_study.hpp.
#include <optional>
#include <string>
#include <vector>

#include "snakesim/studies/orthogonal_array.hpp"

namespace snakesim {

/// The quality characteristic of a Taguchi study.
enum class SnGoal { Smaller, Larger, Nominal };

/// "smaller", "larger", "nominal".
std::string snGoalName(SnGoal goal);

/// Smaller-the-better: eta = -10 log10(mean y^2) (paper 002 eqs 17-18), dB.
double snSmallerTheBetter(const std::vector<double>& y);
/// Larger-the-better: eta = -10 log10(mean 1/y^2), dB.
double snLargerTheBetter(const std::vector<double>& y);
/// Nominal-the-best with a target T: eta = -10 log10(mean (y - T)^2), dB
/// (the quality-loss form; it needs no replicates).
double snNominalTheBest(const std::vector<double>& y, double target);
/// Nominal-the-best without a target: eta = 10 log10(ybar^2 / s^2) (s the
/// sample standard deviation; needs two or more replicates), dB.
double snNominalMeanOverSpread(const std::vector<double>& y);
/// The S/N of one response for a goal (target only for Nominal).
double snRatio(SnGoal goal, double y, double target = 0.0);

/// Regularised incomplete beta function I_x(a, b), a, b > 0, 0 <= x <= 1
/// (continued fraction, modified Lentz).
double regularisedIncompleteBeta(double a, double b, double x);
/// Upper tail P(F > f) of the F distribution with d1, d2 degrees of freedom.
double fDistributionSf(double f, double d1, double d2);

/// Mean of the response and of the S/N at each level of one factor.
struct MainEffect {
  std::string factor;
  std::vector<std::string> values;  ///< (levels) the level values as text
  std::vector<double> mean_sn;      ///< (levels) dB
  std::vector<double> mean_response;
  std::vector<int> count;           ///< observations (distinct cases) at each level
  double delta_sn = 0.0;            ///< max - min of mean_sn (dB), Taguchi's "delta"
  int rank = 0;                     ///< 1 = largest delta_sn
};

/// One line of an ANOVA table. F and p are absent for the error and total
/// lines, for a pooled factor, and for every factor when the error has no
/// degrees of freedom (a saturated design: SS and contribution only).
struct AnovaRow {
  std::string source;
  int df = 0;
  double ss = 0.0;
  double ms = 0.0;  ///< SS / DF (0 when DF is 0)
  std::optional<double> f;
  std::optional<double> p;
  double contribution_percent = 0.0;  ///< SS / SS_total * 100
  bool pooled = false;                ///< a factor pooled into the error (its SS and DF are in the error line)
};

struct AnovaTable {
  std::vector<AnovaRow> rows;      ///< factors (in order), "error", "total"
  std::vector<int> pooled_columns; ///< 0-based array columns pooled into the error (anova() on an array only)
  int df_outside_columns = 0;      ///< DF of N - 1 that no column carries (L32(2^1 4^9): 3; anova() on an array only)
  std::vector<std::string> pooled_factors;  ///< factors pooled into the error (Taguchi pooling)
  std::string pooled_note;         ///< what the error line holds, for people
};

/// ANOVA of the main-effects model (paper 002 sec. III) on observations:
/// row i of `case_levels` holds the 0-based level of each factor for the
/// observation y[i]. Two rows with the same levels are replicates, so a
/// deterministic study passes each distinct case once. SS_factor = sum over
/// levels n_l (ybar_l - ybar)^2, exact least-squares sums of squares because
/// the cases must have proportional frequencies (hasProportionalFrequencies;
/// else std::invalid_argument); error = SS_total - sum SS_factor on
/// N - 1 - sum DF_factor degrees of freedom, plus the SS and DF of the
/// factors named in `pool` (Taguchi pooling). F = MS / MS_error and
/// p = P(F > f) when the error has DF; none when it has 0.
AnovaTable anovaOfCases(const std::vector<std::vector<int>>& case_levels, const std::vector<int>& factor_levels,
                        const std::vector<std::string>& factor_names, const std::vector<double>& y,
                        const std::vector<std::string>& pool = {});

/// The end of a pooled note: " + pooled factor(s) A B (k DF)" when factors
/// are pooled, and that F and p are not available when df_error is 0.
std::string pooledNoteTail(const AnovaTable& t, int df_pooled, int df_error);

/// anovaOfCases with one observation per run of `array`, the factors on
/// `factor_columns` (named `factor_names`; no dummy levels): the error is
/// then the unassigned columns with the degrees of freedom no column
/// carries, and pooled_note says which.
AnovaTable anova(const OrthogonalArray& array, const std::vector<int>& factor_columns,
                 const std::vector<std::string>& factor_names, const std::vector<double>& y,
                 const std::vector<std::string>& pool = {});

/// Main effects of each factor on the S/N and the response, over
/// observations (row i of case_levels: the levels of sn[i] and response[i]).
std::vector<MainEffect> mainEffectsOfCases(const std::vector<std::vector<int>>& case_levels,
                                           const std::vector<int>& factor_levels,
                                           const std::vector<std::string>& factor_names,
                                           const std::vector<std::vector<std::string>>& factor_values,
                                           const std::vector<double>& sn, const std::vector<double>& response);

/// Main effects of each factor on the S/N and the response.
std::vector<MainEffect> mainEffects(const OrthogonalArray& array, const std::vector<int>& factor_columns,
                                    const std::vector<std::string>& factor_names,
                                    const std::vector<std::vector<std::string>>& factor_values,
                                    const std::vector<double>& sn, const std::vector<double>& response);

/// The optimum by the additive model: each factor at its level of highest
/// mean S/N (the lowest such level on a tie).
struct TaguchiPrediction {
  std::vector<int> levels;             ///< (factors) 0-based
  double predicted_sn = 0.0;           ///< eta_bar + sum (eta_bar_level - eta_bar), dB
  double predicted_response_additive = 0.0;  ///< ybar + sum (ybar_level - ybar)
  std::optional<double> predicted_response_from_sn;  ///< the response whose S/N is predicted_sn (smaller/larger)
};
TaguchiPrediction predictOptimum(const std::vector<MainEffect>& effects, const std::vector<double>& sn,
                                 const std::vector<double>& response, SnGoal goal);

}  // namespace snakesim
