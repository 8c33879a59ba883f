#include "snakesim/studies/orthogonal_array.hpp"

#include <algorithm>
#include <bit>
#include <functional>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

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

const std::map<std::string, std::string>& aliases() {
  static const std::map<std::string, std::string> m = {
      {"L4", "L4"},           {"L4(2^3)", "L4"},       {"L8", "L8"},       {"L8(2^7)", "L8"},
      {"L9", "L9"},           {"L9(3^4)", "L9"},       {"L16", "L16"},     {"L16(2^15)", "L16"},
      {"L16(4^5)", "L16_4"},  {"L16_4", "L16_4"},      {"L18", "L18"},     {"L18(2^1 3^7)", "L18"},
      {"L27", "L27"},         {"L27(3^13)", "L27"},    {"L32", "L32"},     {"L32(2^1 4^9)", "L32"}};
  return m;
}

}  // namespace

std::vector<std::string> standardArrayNames() { return {"L4", "L8", "L9", "L16", "L16(4^5)", "L18", "L27", "L32"}; }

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
  if (n == "L18") return l18();
  return l32();
}

std::vector<int> assignColumns(const OrthogonalArray& array, const std::vector<int>& factor_levels) {
  std::vector<bool> taken(array.columns(), false);
  std::vector<int> cols;
  for (size_t f = 0; f < factor_levels.size(); ++f) {
    int found = -1;
    for (int c = 0; c < array.columns() && found < 0; ++c)
      if (!taken[c] && array.levels[c] == factor_levels[f]) found = c;
    if (found < 0) {
      int wanted = 0, have = 0;
      for (int l : factor_levels) wanted += l == factor_levels[f];
      for (int l : array.levels) have += l == factor_levels[f];
      throw std::invalid_argument(fmt::format("{} has {} column(s) of {} levels; the factors need {}", array.name, have,
                                              factor_levels[f], wanted));
    }
    taken[found] = true;
    cols.push_back(found);
  }
  return cols;
}

OrthogonalArray smallestArrayFor(const std::vector<int>& factor_levels) {
  for (const auto& name : standardArrayNames()) {
    OrthogonalArray a = standardArray(name);
    try {
      assignColumns(a, factor_levels);
      return a;
    } catch (const std::invalid_argument&) {
    }
  }
  std::map<int, int> count;
  for (int l : factor_levels) ++count[l];
  std::string need;
  for (const auto& [l, n] : count) need += fmt::format("{}{} of {} levels", need.empty() ? "" : ", ", n, l);
  throw std::invalid_argument(fmt::format(
      "no standard array holds {} (largest: L16 2^15, L27 3^13, L32 2^1 4^9; a factor needs 2, 3 or 4 levels)", need));
}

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
