#pragma once
/// Standard orthogonal arrays of Taguchi designs (paper 002 sec. III), built
/// by their constructions rather than typed tables:
///  - L4(2^3), L8(2^7), L16(2^15), L9(3^4), L27(3^13), L16(4^5): the linear
///    arrays over GF(q) (q = 2, 3, 4). Runs are the q^k points u of GF(q)^k
///    (u_0 the most significant digit of the run number); a column is a
///    coefficient vector c with first nonzero entry 1 and level c . u; every
///    such projective point is one column, in the order A, B, A+B, (A+2B, ...),
///    C, A+C, ... (the order of Taguchi's tables for the 2-level arrays).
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

/// The arrays this module builds, smallest first:
/// L4, L8, L9, L16, L16(4^5), L18, L27, L32 (the names accepted by --array).
std::vector<std::string> standardArrayNames();

/// Builds one array by name ("L4", "L8", "L9", "L16" (2^15), "L16(4^5)" or
/// "L16_4", "L18", "L27", "L32"; the full names "L4(2^3)" etc. also work).
/// Throws std::invalid_argument for an unknown name.
OrthogonalArray standardArray(const std::string& name);

/// The smallest standard array with at least as many columns of each level
/// count as `factor_levels` asks for (a factor takes a column with its own
/// level count). Throws std::invalid_argument naming what cannot be held.
OrthogonalArray smallestArrayFor(const std::vector<int>& factor_levels);

/// Columns for the factors in order: factor f takes the first free column
/// whose level count is factor_levels[f]. Throws std::invalid_argument when
/// the array cannot hold them.
std::vector<int> assignColumns(const OrthogonalArray& array, const std::vector<int>& factor_levels);

/// True when every pair of columns holds every pair of levels equally often
/// (strength 2) and every column holds each level equally often.
bool isOrthogonal(const OrthogonalArray& array);

/// GF(4) on 0..3 (bit pairs, x^2 = x + 1): addition and multiplication.
int gf4Add(int a, int b);
int gf4Mul(int a, int b);

}  // namespace snakesim
