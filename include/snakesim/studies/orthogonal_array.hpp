#pragma once
/// Standard orthogonal arrays of Taguchi designs (paper 002 sec. III), built
/// by their constructions rather than typed tables:
///  - L4(2^3), L8(2^7), L16(2^15), L9(3^4), L27(3^13), L16(4^5): the linear
///    arrays over GF(q) (q = 2, 3, 4). Runs are the q^k points u of GF(q)^k
///    (u_0 the most significant digit of the run number); a column is a
///    coefficient vector c with first nonzero entry 1 and level c . u; every
///    such projective point is one column, in the order A, B, A+B, (A+2B, ...),
///    C, A+C, ... (the order of Taguchi's tables for the 2-level arrays).
///  - L8(4^1 2^4) and L16(4^k 2^(15-3k)), k = 1..4: Taguchi's mixed arrays
///    by column merging: three 2-level columns a, b, a + b of L8(2^7) or
///    L16(2^15) (a line of its projective space; for L16 the first k lines
///    of a spread of five found by a lexicographic search) become one
///    4-level column 2 a + b. The 4-level columns come first.
///  - L18(2^1 3^7): the mixed construction from a difference scheme
///    D(6,6;3) over GF(3) (found by a deterministic search): run 3 i + x has
///    column 1 = i div 3, column 2 = i mod 3, columns 3..8 = D[i][c] + x.
///  - L32(2^1 4^9): GF(2)-linear columns on the 32 runs r = (K, l1, l0, m1, m0)
///    in bits. Column 1 = K = r div 16, column 2 = l = (r div 4) mod 4,
///    column 3 = m = r mod 4, column 4 = alpha = m (+) (3 (x) l) in GF(4):
///    these reproduce the rows paper 002 prints in its Tables 2 and 3 (rows
///    1-4 and 29-32). Columns 5..10 are further 4-level GF(2)-linear columns
///    (a partial spread of 2-dimensional subspaces of the forms on GF(2)^5,
///    found by a deterministic search) orthogonal to the first four.
/// Levels are 0-based here; files write them 1-based.
#include <string>
#include <vector>

namespace snakesim {

struct OrthogonalArray {
  std::string name;                      ///< "L32(2^1 4^9)"
  std::vector<int> levels;               ///< (columns) level count of each column
  std::vector<std::vector<int>> table;   ///< (runs x columns) levels 0..levels[c]-1
  int runs() const { return static_cast<int>(table.size()); }
  int columns() const { return static_cast<int>(levels.size()); }
};

/// The arrays this module builds, smallest first: L4, L8, L8(4^1 2^4), L9,
/// L16, L16(4^5), L16(4^4 2^3), L16(4^3 2^6), L16(4^2 2^9), L16(4^1 2^12),
/// L18, L27, L32 (the names accepted by --array).
std::vector<std::string> standardArrayNames();

/// Builds one array by name ("L4", "L8", "L8(4^1 2^4)", "L9", "L16" (2^15),
/// "L16(4^5)" or "L16_4", "L16(4^k 2^m)", "L18", "L27", "L32"; the full
/// names "L4(2^3)" etc. also work).
/// Throws std::invalid_argument for an unknown name.
OrthogonalArray standardArray(const std::string& name);

/// Columns for the factors in order: factor f takes the first free column
/// whose level count is factor_levels[f]; a factor left without one takes
/// the first free column with the fewest more levels (dummy levels: see
/// dummyLevel). Throws std::invalid_argument when the array cannot hold them.
std::vector<int> assignColumns(const OrthogonalArray& array, const std::vector<int>& factor_levels);

/// The factor level (0-based) that a factor of `factor_levels` levels takes
/// at level `column_level` of a column of `column_levels` levels
/// (Taguchi's dummy-level technique when the column has more levels):
///  - 2 levels on a 4-level column: one of the column's three balanced
///    2-level parts, choice 0 = low bit, 1 = high bit, 2 = their sum;
///  - otherwise the column levels past the factor's take the factor's level
///    `choice` (choice 0: level 1 repeated, e.g. 3 on 4: 1 2 3 1).
/// The level itself when the column has as many levels as the factor.
int dummyLevel(int column_level, int column_levels, int factor_levels, int choice = 0);
/// How many choices dummyLevel has (1 when the levels are equal).
int dummyChoices(int column_levels, int factor_levels);

/// A design: the factors on an array's columns, each run's factor levels and
/// the distinct parameter sets (cases). Two runs with the same factor levels
/// are the same case (dummy levels, or an array larger than the factors
/// need): a deterministic simulation runs it once, and its repeats are not
/// replicates.
struct TaguchiDesign {
  OrthogonalArray array;
  std::vector<int> columns;                  ///< (factors) 0-based column of each factor
  std::vector<int> factor_levels;            ///< (factors) level count of each factor
  std::vector<int> dummy_choice;             ///< (factors) the dummyLevel choice of each factor
  std::vector<std::vector<int>> run_levels;  ///< (runs x factors) 0-based factor levels of each run
  std::vector<int> case_of_run;              ///< (runs) the case each run is
  std::vector<int> first_run;                ///< (cases) the first run of each case (cases in run order)
  int cases() const { return static_cast<int>(first_run.size()); }
  /// Factors on a column with more levels than they have.
  int dummies() const;
  /// (cases x factors) the factor levels of each case.
  std::vector<std::vector<int>> caseLevels() const;
};

/// True when every level of every factor is in some case and every pair of
/// factors has proportional frequencies over the cases (n_ab n = n_a n_b),
/// the condition under which the main effects are orthogonal and the SS from
/// level means are those of a least-squares fit. `why` (optional) says which
/// pair fails.
bool hasProportionalFrequencies(const std::vector<std::vector<int>>& case_levels, const std::vector<int>& factor_levels,
                                std::string* why = nullptr);

/// The design of the factors on `array` (assignColumns, dummyLevel, the
/// distinct cases). The dummy-level choices are tried in order (all 0
/// first): the first that repeats no run is taken, else the first with
/// orthogonal cases (proportional frequencies) and the most of them. Throws
/// std::invalid_argument when the array cannot hold the factors or no
/// choice gives orthogonal cases.
TaguchiDesign designFor(const OrthogonalArray& array, const std::vector<int>& factor_levels);

/// The design on the standard array with the fewest runs that holds the
/// factors (dummy levels allowed); among arrays of as many runs, the one
/// with the most distinct cases, then the fewest dummy levels, then the
/// first of standardArrayNames(). Throws std::invalid_argument naming what
/// no array holds.
TaguchiDesign smallestDesignFor(const std::vector<int>& factor_levels);

/// smallestDesignFor(factor_levels).array.
OrthogonalArray smallestArrayFor(const std::vector<int>& factor_levels);

/// True when every pair of columns holds every pair of levels equally often
/// (strength 2) and every column holds each level equally often.
bool isOrthogonal(const OrthogonalArray& array);

/// GF(4) on 0..3 (bit pairs, x^2 = x + 1): addition and multiplication.
int gf4Add(int a, int b);
int gf4Mul(int a, int b);

}  // namespace snakesim
