#include "snakesim/studies/orthogonal_array.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

namespace {
// dummy-level combinations designFor tries (3^9: nine dummy factors on L32 in full)
constexpr int kMaxDummyCombinations = 19683;
}  // namespace

int gf4Add(int a, int b) { return a ^ b; }

int gf4Mul(int a, int b) {
  // polynomials over GF(2) of degree < 2, reduced by x^2 = x + 1
  int p = 0;
  for (int i = 0; i < 2; ++i)
    if (b & (1 << i)) p ^= a << i;
  if (p & 4) p ^= 0b111;
  return p;
}

namespace {

int gfAdd(int q, int a, int b) { return q == 4 ? gf4Add(a, b) : (a + b) % q; }
int gfMul(int q, int a, int b) { return q == 4 ? gf4Mul(a, b) : (a * b) % q; }

// The linear array over GF(q) with q^k runs: one column per projective point.
OrthogonalArray linearArray(const std::string& name, int q, int k) {
  // coefficient vectors in the order A, B, A+B, A+2B.., C, A+C, ...
  std::vector<std::vector<int>> cols;
  for (int t = 0; t < k; ++t) {
    std::vector<int> e(k, 0);
    e[t] = 1;
    const size_t before = cols.size();
    cols.push_back(e);
    for (size_t p = 0; p < before; ++p)
      for (int s = 1; s < q; ++s) {
        std::vector<int> c = cols[p];
        c[t] = s;
        cols.push_back(c);
      }
  }
  int runs = 1;
  for (int i = 0; i < k; ++i) runs *= q;
  OrthogonalArray a;
  a.name = name;
  a.levels.assign(cols.size(), q);
  a.table.assign(runs, std::vector<int>(cols.size(), 0));
  for (int r = 0; r < runs; ++r) {
    // digits of r in base q, u[0] the most significant
    std::vector<int> u(k);
    int rest = r;
    for (int i = k; i-- > 0;) {
      u[i] = rest % q;
      rest /= q;
    }
    for (size_t c = 0; c < cols.size(); ++c) {
      int v = 0;
      for (int i = 0; i < k; ++i) v = gfAdd(q, v, gfMul(q, cols[c][i], u[i]));
      a.table[r][c] = v;
    }
  }
  return a;
}

// A difference scheme D(6,6;3): 6 x 6 over GF(3), first row and column zero,
// every column difference holding 0, 1, 2 twice each. Lexicographic search.
std::vector<std::vector<int>> differenceScheme663() {
  std::vector<std::vector<int>> candidates;  // columns: entry 0 is 0, each value twice
  for (int code = 0; code < 243; ++code) {
    std::vector<int> c(6, 0);
    int rest = code;
    for (int i = 5; i >= 1; --i) {
      c[i] = rest % 3;
      rest /= 3;
    }
    int count[3] = {0, 0, 0};
    for (int v : c) ++count[v];
    if (count[0] == 2 && count[1] == 2 && count[2] == 2) candidates.push_back(c);
  }
  auto compatible = [](const std::vector<int>& x, const std::vector<int>& y) {
    int count[3] = {0, 0, 0};
    for (int i = 0; i < 6; ++i) ++count[(x[i] - y[i] + 3) % 3];
    return count[0] == 2 && count[1] == 2 && count[2] == 2;
  };
  std::vector<std::vector<int>> chosen = {std::vector<int>(6, 0)};
  std::function<bool(size_t)> extend = [&](size_t from) {
    if (chosen.size() == 6) return true;
    for (size_t i = from; i < candidates.size(); ++i) {
      bool ok = true;
      for (size_t j = 1; j < chosen.size() && ok; ++j) ok = compatible(candidates[i], chosen[j]);
      if (!ok) continue;
      chosen.push_back(candidates[i]);
      if (extend(i + 1)) return true;
      chosen.pop_back();
    }
    return false;
  };
  if (!extend(0)) throw std::logic_error("no difference scheme D(6,6;3) found");
  // as rows
  std::vector<std::vector<int>> d(6, std::vector<int>(6));
  for (int i = 0; i < 6; ++i)
    for (int c = 0; c < 6; ++c) d[i][c] = chosen[c][i];
  return d;
}

OrthogonalArray l18() {
  const auto d = differenceScheme663();
  OrthogonalArray a;
  a.name = "L18(2^1 3^7)";
  a.levels = {2, 3, 3, 3, 3, 3, 3, 3};
  for (int i = 0; i < 6; ++i)
    for (int x = 0; x < 3; ++x) {
      std::vector<int> row = {i / 3, i % 3};
      for (int c = 0; c < 6; ++c) row.push_back((d[i][c] + x) % 3);
      a.table.push_back(row);
    }
  return a;
}

// A GF(2)-linear 4-level column on 32 runs: level = 2 (hi . r) + (lo . r),
// the dot products of 5-bit masks taken mod 2.
struct Gf2Column {
  int hi = 0, lo = 0;
  int level(int r) const { return 2 * (std::popcount(static_cast<unsigned>(hi & r)) & 1) + (std::popcount(static_cast<unsigned>(lo & r)) & 1); }
  // the nonzero forms of its 2-dimensional subspace
  std::vector<int> forms() const { return {hi, lo, hi ^ lo}; }
};

// The masks of a column given as a function of the run (it must be GF(2)-linear).
Gf2Column columnFromFunction(const std::function<int(int)>& f) {
  Gf2Column c;
  for (int bit = 0; bit < 5; ++bit) {
    const int v = f(1 << bit);
    if (v & 2) c.hi |= 1 << bit;
    if (v & 1) c.lo |= 1 << bit;
  }
  for (int r = 0; r < 32; ++r)
    if (c.level(r) != f(r)) throw std::logic_error("L32: a column is not GF(2)-linear");
  return c;
}

OrthogonalArray l32() {
  const int k_form = 1 << 4;  // K = r div 16
  auto l_of = [](int r) { return (r >> 2) & 3; };
  auto m_of = [](int r) { return r & 3; };
  std::vector<Gf2Column> cols = {
      columnFromFunction(l_of), columnFromFunction(m_of),
      columnFromFunction([&](int r) { return gf4Add(m_of(r), gf4Mul(3, l_of(r))); })};
  // used forms: K's and those of the fixed columns
  std::vector<bool> used(32, false);
  used[k_form] = true;
  for (const auto& c : cols)
    for (int f : c.forms()) used[f] = true;
  // every 2-dimensional subspace {a, b, a^b} once (a < b < a^b)
  std::vector<Gf2Column> lines;
  for (int a = 1; a < 32; ++a)
    for (int b = a + 1; b < 32; ++b)
      if ((a ^ b) > b) lines.push_back({a, b});
  std::function<bool(size_t)> extend = [&](size_t from) {
    if (cols.size() == 9) return true;
    for (size_t i = from; i < lines.size(); ++i) {
      const auto forms = lines[i].forms();
      if (std::any_of(forms.begin(), forms.end(), [&](int f) { return used[f]; })) continue;
      for (int f : forms) used[f] = true;
      cols.push_back(lines[i]);
      if (extend(i + 1)) return true;
      cols.pop_back();
      for (int f : forms) used[f] = false;
    }
    return false;
  };
  if (!extend(0)) throw std::logic_error("L32: no 9 disjoint 4-level columns found");
  OrthogonalArray a;
  a.name = "L32(2^1 4^9)";
  a.levels = {2, 4, 4, 4, 4, 4, 4, 4, 4, 4};
  for (int r = 0; r < 32; ++r) {
    std::vector<int> row = {r >> 4};
    for (const auto& c : cols) row.push_back(c.level(r));
    a.table.push_back(row);
  }
  return a;
}

// Taguchi's mixed 2- and 4-level arrays by column merging: three 2-level
// columns a, b and a + b of a 2-level linear array (a line of its projective
// space) become one 4-level column 2 a + b. `merge` disjoint lines are found
// by a lexicographic search (for L16 the first `merge` lines of a spread of
// five); the 4-level columns come first, then the 2-level columns left, in order.
OrthogonalArray mergedArray(const OrthogonalArray& base, int merge, const std::string& name) {
  const int nc = base.columns();
  auto is_sum = [&](int i, int j, int k) {
    for (const auto& row : base.table)
      if (row[k] != (row[i] ^ row[j])) return false;
    return true;
  };
  std::vector<std::array<int, 3>> lines;
  for (int i = 0; i < nc; ++i)
    for (int j = i + 1; j < nc; ++j)
      for (int k = j + 1; k < nc; ++k)
        if (is_sum(i, j, k)) lines.push_back({i, j, k});
  const int wanted = nc == 15 ? 5 : merge;  // L16: a whole spread, so that the L16(4^k 2^m) nest
  std::vector<std::array<int, 3>> chosen;
  std::vector<bool> used(nc, false);
  std::function<bool(size_t)> extend = [&](size_t from) {
    if (static_cast<int>(chosen.size()) == wanted) return true;
    for (size_t l = from; l < lines.size(); ++l) {
      const auto& t = lines[l];
      if (used[t[0]] || used[t[1]] || used[t[2]]) continue;
      for (int c : t) used[c] = true;
      chosen.push_back(t);
      if (extend(l + 1)) return true;
      chosen.pop_back();
      for (int c : t) used[c] = false;
    }
    return false;
  };
  if (!extend(0)) throw std::logic_error(name + ": no disjoint lines of 2-level columns to merge");
  chosen.resize(merge);
  std::fill(used.begin(), used.end(), false);
  for (const auto& t : chosen)
    for (int c : t) used[c] = true;
  OrthogonalArray a;
  a.name = name;
  for (size_t i = 0; i < chosen.size(); ++i) a.levels.push_back(4);
  for (int c = 0; c < nc; ++c)
    if (!used[c]) a.levels.push_back(2);
  for (const auto& base_row : base.table) {
    std::vector<int> row;
    for (const auto& t : chosen) row.push_back(2 * base_row[t[0]] + base_row[t[1]]);
    for (int c = 0; c < nc; ++c)
      if (!used[c]) row.push_back(base_row[c]);
    a.table.push_back(row);
  }
  return a;
}

const std::map<std::string, std::string>& aliases() {
  static const std::map<std::string, std::string> m = {
      {"L4", "L4"},           {"L4(2^3)", "L4"},       {"L8", "L8"},       {"L8(2^7)", "L8"},
      {"L9", "L9"},           {"L9(3^4)", "L9"},       {"L16", "L16"},     {"L16(2^15)", "L16"},
      {"L16(4^5)", "L16_4"},  {"L16_4", "L16_4"},      {"L18", "L18"},     {"L18(2^1 3^7)", "L18"},
      {"L27", "L27"},         {"L27(3^13)", "L27"},    {"L32", "L32"},     {"L32(2^1 4^9)", "L32"},
      {"L8(4^1 2^4)", "L8_4"}, {"L8_4", "L8_4"},      {"L16(4^4 2^3)", "L16_44"}, {"L16(4^3 2^6)", "L16_43"},
      {"L16(4^2 2^9)", "L16_42"}, {"L16(4^1 2^12)", "L16_41"}};
  return m;
}

}  // namespace

std::vector<std::string> standardArrayNames() {
  return {"L4",           "L8",           "L8(4^1 2^4)",   "L9",  "L16", "L16(4^5)", "L16(4^4 2^3)",
          "L16(4^3 2^6)", "L16(4^2 2^9)", "L16(4^1 2^12)", "L18", "L27", "L32"};
}

OrthogonalArray standardArray(const std::string& name) {
  const auto it = aliases().find(name);
  if (it == aliases().end())
    throw std::invalid_argument(fmt::format("unknown array '{}'; one of {}", name, fmt::join(standardArrayNames(), ", ")));
  const std::string& n = it->second;
  if (n == "L4") return linearArray("L4(2^3)", 2, 2);
  if (n == "L8") return linearArray("L8(2^7)", 2, 3);
  if (n == "L16") return linearArray("L16(2^15)", 2, 4);
  if (n == "L9") return linearArray("L9(3^4)", 3, 2);
  if (n == "L27") return linearArray("L27(3^13)", 3, 3);
  if (n == "L16_4") return linearArray("L16(4^5)", 4, 2);
  if (n == "L8_4") return mergedArray(linearArray("L8(2^7)", 2, 3), 1, "L8(4^1 2^4)");
  if (n.rfind("L16_4", 0) == 0 && n.size() == 6) {
    const int k = n[5] - '0';
    return mergedArray(linearArray("L16(2^15)", 2, 4), k, fmt::format("L16(4^{} 2^{})", k, 15 - 3 * k));
  }
  if (n == "L18") return l18();
  return l32();
}

std::vector<int> assignColumns(const OrthogonalArray& array, const std::vector<int>& factor_levels) {
  std::vector<bool> taken(array.columns(), false);
  std::vector<int> cols(factor_levels.size(), -1);
  // first every factor on a column of its own level count, in order (no dummy levels)
  for (size_t f = 0; f < factor_levels.size(); ++f)
    for (int c = 0; c < array.columns() && cols[f] < 0; ++c)
      if (!taken[c] && array.levels[c] == factor_levels[f]) {
        taken[c] = true;
        cols[f] = c;
      }
  // then the rest on the free columns with the fewest more levels (dummy levels), the factors
  // with more levels first: they fit fewer columns
  for (int fl = 4; fl >= 2; --fl)
    for (size_t f = 0; f < factor_levels.size(); ++f) {
      if (cols[f] >= 0 || factor_levels[f] != fl) continue;
      for (int cl = fl + 1; cl <= 4 && cols[f] < 0; ++cl)
        for (int c = 0; c < array.columns() && cols[f] < 0; ++c)
          if (!taken[c] && array.levels[c] == cl) {
            taken[c] = true;
            cols[f] = c;
          }
    }
  for (size_t f = 0; f < factor_levels.size(); ++f)
    if (cols[f] < 0) {
      int wanted = 0, have = 0;
      for (int l : factor_levels) wanted += l >= factor_levels[f];
      for (int l : array.levels) have += l >= factor_levels[f];
      throw std::invalid_argument(fmt::format("{} has {} column(s) of {} or more levels; the factors need {}", array.name,
                                              have, factor_levels[f], wanted));
    }
  return cols;
}

int dummyChoices(int column_levels, int factor_levels) {
  if (factor_levels >= column_levels) return 1;
  return column_levels == 4 ? 3 : factor_levels;
}

int dummyLevel(int column_level, int column_levels, int factor_levels, int choice) {
  if (factor_levels >= column_levels) return column_level;
  // a 2-level factor on a 4-level column: one of the column's three 2-level parts (low bit, high bit, their sum)
  if (column_levels == 4 && factor_levels == 2) {
    const int lo = column_level & 1, hi = column_level >> 1;
    return choice == 0 ? lo : choice == 1 ? hi : lo ^ hi;
  }
  // else the column's levels past the factor's take the factor's level `choice`
  return column_level < factor_levels ? column_level : choice;
}

bool hasProportionalFrequencies(const std::vector<std::vector<int>>& case_levels, const std::vector<int>& factor_levels,
                                std::string* why) {
  const int n = static_cast<int>(case_levels.size());
  const int nf = static_cast<int>(factor_levels.size());
  std::vector<std::vector<int>> count(nf);
  for (int f = 0; f < nf; ++f) {
    count[f].assign(factor_levels[f], 0);
    for (const auto& c : case_levels) ++count[f][c[f]];
    for (int l = 0; l < factor_levels[f]; ++l)
      if (count[f][l] == 0) {
        if (why) *why = fmt::format("factor {} has no case at level {}", f + 1, l + 1);
        return false;
      }
  }
  // n_ij n = n_i n_j for every pair of factors: the main effects are orthogonal
  for (int f = 0; f < nf; ++f)
    for (int g = f + 1; g < nf; ++g) {
      std::vector<int> pairs(factor_levels[f] * factor_levels[g], 0);
      for (const auto& c : case_levels) ++pairs[c[f] * factor_levels[g] + c[g]];
      for (int a = 0; a < factor_levels[f]; ++a)
        for (int b = 0; b < factor_levels[g]; ++b)
          if (pairs[a * factor_levels[g] + b] * n != count[f][a] * count[g][b]) {
            if (why) *why = fmt::format("factors {} and {}: level pair ({}, {}) is in {} of {} cases, not in proportion to their levels' counts", f + 1, g + 1, a + 1, b + 1, pairs[a * factor_levels[g] + b], n);
            return false;
          }
    }
  return true;
}

int TaguchiDesign::dummies() const {
  int d = 0;
  for (size_t f = 0; f < columns.size(); ++f) d += array.levels[columns[f]] != factor_levels[f];
  return d;
}

std::vector<std::vector<int>> TaguchiDesign::caseLevels() const {
  std::vector<std::vector<int>> out;
  for (int r : first_run) out.push_back(run_levels[r]);
  return out;
}

namespace {

// The design for one choice of dummy level per factor.
TaguchiDesign designWith(const OrthogonalArray& array, const std::vector<int>& factor_levels,
                         const std::vector<int>& columns, const std::vector<int>& choice) {
  TaguchiDesign d;
  d.array = array;
  d.factor_levels = factor_levels;
  d.columns = columns;
  d.dummy_choice = choice;
  std::map<std::vector<int>, int> seen;
  for (int r = 0; r < array.runs(); ++r) {
    std::vector<int> lv;
    for (size_t f = 0; f < factor_levels.size(); ++f)
      lv.push_back(dummyLevel(array.table[r][columns[f]], array.levels[columns[f]], factor_levels[f], choice[f]));
    // a run with the parameter set of an earlier run is that run's case
    const auto [it, fresh] = seen.emplace(lv, static_cast<int>(d.first_run.size()));
    if (fresh) d.first_run.push_back(r);
    d.case_of_run.push_back(it->second);
    d.run_levels.push_back(lv);
  }
  return d;
}

}  // namespace

TaguchiDesign designFor(const OrthogonalArray& array, const std::vector<int>& factor_levels) {
  const std::vector<int> columns = assignColumns(array, factor_levels);
  const size_t nf = factor_levels.size();
  // every combination of dummy choices, the first factor's varying slowest (all 0 first):
  // the first with no repeated run wins, else the first orthogonal one with the most cases
  std::vector<int> n_choice(nf), choice(nf, 0);
  for (size_t f = 0; f < nf; ++f) n_choice[f] = dummyChoices(array.levels[columns[f]], factor_levels[f]);
  std::optional<TaguchiDesign> best;
  std::string why;
  for (int tries = 0; tries < kMaxDummyCombinations; ++tries) {
    TaguchiDesign d = designWith(array, factor_levels, columns, choice);
    std::string w;
    if (hasProportionalFrequencies(d.caseLevels(), factor_levels, &w)) {
      if (d.cases() == array.runs()) return d;
      if (!best || d.cases() > best->cases()) best = std::move(d);
    } else if (why.empty()) {
      why = fmt::format("{} distinct cases: {}", d.cases(), w);
    }
    // next combination
    size_t f = nf;
    while (f > 0 && ++choice[f - 1] == n_choice[f - 1]) choice[--f] = 0;
    if (f == 0) break;
  }
  if (best) return *best;
  throw std::invalid_argument(fmt::format(
      "the distinct cases of {} for these factors are not orthogonal for any choice of dummy levels ({}); choose "
      "another array",
      array.name, why));
}

TaguchiDesign smallestDesignFor(const std::vector<int>& factor_levels) {
  std::optional<TaguchiDesign> best;
  for (const auto& name : standardArrayNames()) {
    TaguchiDesign d;
    try {
      d = designFor(standardArray(name), factor_levels);
    } catch (const std::invalid_argument&) {
      continue;
    }
    // fewest runs, then the most distinct cases, then the fewest dummy levels, then the list order
    if (!best || d.array.runs() < best->array.runs() ||
        (d.array.runs() == best->array.runs() &&
         (d.cases() > best->cases() || (d.cases() == best->cases() && d.dummies() < best->dummies()))))
      best = std::move(d);
  }
  if (best) return *best;
  std::map<int, int> count;
  for (int l : factor_levels) ++count[l];
  std::string need;
  for (const auto& [l, n] : count) need += fmt::format("{}{} of {} levels", need.empty() ? "" : ", ", n, l);
  throw std::invalid_argument(fmt::format(
      "no standard array holds {} (largest: L16 2^15, L27 3^13, L32 2^1 4^9; a factor needs 2, 3 or 4 levels)", need));
}

OrthogonalArray smallestArrayFor(const std::vector<int>& factor_levels) { return smallestDesignFor(factor_levels).array; }

bool isOrthogonal(const OrthogonalArray& a) {
  const int n = a.runs();
  for (const auto& row : a.table)
    if (static_cast<int>(row.size()) != a.columns()) return false;
  for (int c = 0; c < a.columns(); ++c) {
    std::vector<int> count(a.levels[c], 0);
    for (const auto& row : a.table) {
      if (row[c] < 0 || row[c] >= a.levels[c]) return false;
      ++count[row[c]];
    }
    for (int x : count)
      if (x * a.levels[c] != n) return false;
    for (int d = c + 1; d < a.columns(); ++d) {
      std::vector<int> pairs(a.levels[c] * a.levels[d], 0);
      for (const auto& row : a.table) ++pairs[row[c] * a.levels[d] + row[d]];
      for (int x : pairs)
        if (x * a.levels[c] * a.levels[d] != n) return false;
    }
  }
  return true;
}

}  // namespace snakesim
