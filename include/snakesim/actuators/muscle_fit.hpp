#pragma once
/// Fitting paper 003's force-pressure-length model (eqs 34-37) to a lab's
/// measurements: isotonic rows (a hung weight: constant force, length
/// measured over pressure) and isometric rows (constant length, force
/// measured over pressure), in one CSV with the columns force_N,
/// pressure_Pa, length_m (any order, more columns ignored).
///
/// Two estimates:
///  - two-stage, as the paper does: per force level (rows of equal force
///    with >= 2 distinct pressures) a straight line ln L = ln m - n ln P
///    (eq 34), then straight lines ln m = a F + b (eq 35) and n = c F + d
///    (eq 36) through the per-level values;
///  - nonlinear least squares on the force itself, F = (ln L - b + d ln P) /
///    (a - c ln P) (eq 37), over every row, by Levenberg-Marquardt started
///    from the two-stage values.
/// L in mm and P in kPa inside the logarithms (the units of a, b, c, d).
#include <stdexcept>
#include <string>
#include <vector>

#include "snakesim/actuators/pneumatic_muscle.hpp"

namespace snakesim {

/// Bad input of the fit: the message is one line "FILE:LINE: COLUMN: what"
/// (or "FILE: what" when no line is at fault).
class MuscleFitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MuscleSample {
  double force_N = 0.0;
  double pressure_Pa = 0.0;
  double length_m = 0.0;
  int line = 0;  ///< line in the file (1 = header)
};

struct MuscleData {
  std::string file;
  std::vector<MuscleSample> samples;
};

/// Parses CSV text (header line naming the columns; '#' lines and blank
/// lines skipped). Throws MuscleFitError for a missing column, a
/// non-numeric or non-finite value, a non-positive pressure or length, a
/// negative force, or fewer than 5 rows.
MuscleData parseMuscleCsv(const std::string& text, const std::string& file);
/// Reads and parses the file; throws MuscleFitError ("FILE: cannot read").
MuscleData readMuscleCsv(const std::string& path);

/// One set of coefficients with standard errors (same units as a, b, c, d;
/// a standard error is NaN where the fit has no residual degrees of freedom).
struct MuscleFitEstimate {
  MuscleForceModel model;                 ///< a, b, c, d (other fields default)
  double se_a = 0.0, se_b = 0.0, se_c = 0.0, se_d = 0.0;
  double rmse_N = 0.0;                    ///< root mean square of F_data - F_model over all rows (N)
  /// rmse_N / (max F - min F) of the data (the paper's NRMSE: 7.3 %, Figs 19/23).
  double nrmse = 0.0;
  int iterations = 0;                     ///< Levenberg-Marquardt iterations (0 for two-stage)
  bool converged = true;
};

/// Per force level of the two-stage fit: ln m, n (eq 34) and their rows.
struct MuscleForceLevel {
  double force_N = 0.0;
  double ln_m = 0.0, n = 0.0;
  int rows = 0;
};

struct MuscleFitResult {
  MuscleFitEstimate two_stage;
  MuscleFitEstimate nonlinear;
  std::vector<MuscleForceLevel> levels;
  int rows = 0;
};

/// Fits both estimates. Throws MuscleFitError("FILE: ...") when fewer than
/// 2 force levels have >= 2 distinct pressures (the two-stage fit needs
/// them) or the data make the normal equations singular.
MuscleFitResult fitMuscleModel(const MuscleData& data);

/// Writes DIR/muscle_fit.json (coefficients, standard errors, RMSE, NRMSE,
/// levels) and DIR/muscle_fit.csv (force_N, pressure_Pa, length_m,
/// force_two_stage_N, force_nonlinear_N per row: data against model).
/// Creates DIR. Throws std::runtime_error if a file cannot be written.
void writeMuscleFit(const MuscleData& data, const MuscleFitResult& fit, const std::string& dir);

/// The whole tool (`snakesim fit-muscle DATA.csv --out DIR`): read, fit,
/// then write; nothing is written when reading or fitting fails.
MuscleFitResult fitMuscleFile(const std::string& csv_path, const std::string& out_dir);

}  // namespace snakesim
