// Orthogonal arrays: every array is orthogonal (every pair of columns holds
// every level pair equally often), has the standard size, the L32 layout
// reproduces the rows paper 002 prints, and the smallest array is chosen.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "snakesim/studies/orthogonal_array.hpp"

namespace snakesim {
namespace {

struct Expected {
  std::string name;
  int runs;
  std::vector<int> levels;
};

std::vector<int> repeat(int n, int level) { return std::vector<int>(n, level); }

TEST(OrthogonalArray, EveryArrayIsOrthogonalWithTheStandardShape) {
  std::vector<int> l18 = {2};
  for (int i = 0; i < 7; ++i) l18.push_back(3);
  std::vector<int> l32 = {2};
  for (int i = 0; i < 9; ++i) l32.push_back(4);
  // Taguchi's mixed arrays by merging: the 4-level columns first
  auto mixed = [](int fours, int twos) {
    std::vector<int> v(fours, 4);
    v.insert(v.end(), twos, 2);
    return v;
  };
  const std::vector<Expected> expected = {
      {"L4", 4, repeat(3, 2)},          {"L8", 8, repeat(7, 2)},           {"L8(4^1 2^4)", 8, mixed(1, 4)},
      {"L9", 9, repeat(4, 3)},          {"L16", 16, repeat(15, 2)},        {"L16(4^5)", 16, repeat(5, 4)},
      {"L16(4^4 2^3)", 16, mixed(4, 3)}, {"L16(4^3 2^6)", 16, mixed(3, 6)}, {"L16(4^2 2^9)", 16, mixed(2, 9)},
      {"L16(4^1 2^12)", 16, mixed(1, 12)}, {"L18", 18, l18},               {"L27", 27, repeat(13, 3)},
      {"L32", 32, l32}};
  ASSERT_EQ(standardArrayNames().size(), expected.size());
  for (const auto& e : expected) {
    const OrthogonalArray a = standardArray(e.name);
    EXPECT_EQ(a.runs(), e.runs) << e.name;
    EXPECT_EQ(a.levels, e.levels) << e.name;
    EXPECT_TRUE(isOrthogonal(a)) << e.name;
    // the first run is every column at level 1 (the baseline of a study)
    for (int c = 0; c < a.columns(); ++c) EXPECT_EQ(a.table[0][c], 0) << e.name;
    // no two runs are equal
    for (int r = 0; r < a.runs(); ++r)
      for (int s = r + 1; s < a.runs(); ++s) EXPECT_NE(a.table[r], a.table[s]) << e.name << " runs " << r << ", " << s;
  }
}

TEST(OrthogonalArray, TheCheckDetectsABrokenArray) {
  OrthogonalArray a = standardArray("L9");
  ASSERT_TRUE(isOrthogonal(a));
  a.table[4][2] = (a.table[4][2] + 1) % 3;
  EXPECT_FALSE(isOrthogonal(a));
  OrthogonalArray b = standardArray("L8");
  std::swap(b.table[1][1], b.table[2][1]);  // columns stay balanced, a pair does not
  EXPECT_FALSE(isOrthogonal(b));
}

TEST(OrthogonalArray, TwoLevelColumnsFollowTaguchisOrder) {
  // L8: column 1 = A (1111 2222), 2 = B (1122 1122), 3 = A+B (1122 2211), 4 = C (1212 1212)
  const OrthogonalArray a = standardArray("L8");
  const std::vector<std::vector<int>> first_four = {
      {0, 0, 0, 0, 1, 1, 1, 1}, {0, 0, 1, 1, 0, 0, 1, 1}, {0, 0, 1, 1, 1, 1, 0, 0}, {0, 1, 0, 1, 0, 1, 0, 1}};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 8; ++r) EXPECT_EQ(a.table[r][c], first_four[c][r]) << "column " << c + 1 << " run " << r + 1;
}

TEST(OrthogonalArray, L32ReproducesPaper002sPrintedRows) {
  // paper 002 Tables 2-3 (K_n, l, m, alpha levels 1-based): rows 1-4 and 29-32
  const std::vector<std::vector<int>> rows_1_4 = {{1, 1, 1, 1}, {1, 1, 2, 2}, {1, 1, 3, 3}, {1, 1, 4, 4}};
  const std::vector<std::vector<int>> rows_29_32 = {{2, 4, 1, 3}, {2, 4, 2, 4}, {2, 4, 3, 1}, {2, 4, 4, 2}};
  const OrthogonalArray a = standardArray("L32");
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(a.table[i][c] + 1, rows_1_4[i][c]) << "row " << i + 1;
      EXPECT_EQ(a.table[28 + i][c] + 1, rows_29_32[i][c]) << "row " << 29 + i;
    }
}

TEST(OrthogonalArray, Gf4IsAField) {
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(gf4Add(a, 0), a);
    EXPECT_EQ(gf4Mul(a, 1), a);
    EXPECT_EQ(gf4Mul(a, 0), 0);
    if (a != 0) {
      int inverses = 0;
      for (int b = 1; b < 4; ++b) inverses += gf4Mul(a, b) == 1;
      EXPECT_EQ(inverses, 1) << a;
    }
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(gf4Mul(a, gf4Add(b, c)), gf4Add(gf4Mul(a, b), gf4Mul(a, c)));
  }
  EXPECT_EQ(gf4Mul(2, 2), 3);  // x^2 = x + 1
  EXPECT_EQ(gf4Mul(3, 3), 2);  // (x + 1)^2 = x
}

TEST(OrthogonalArray, L8MixedIsL8WithItsFirstThreeColumnsMerged) {
  // L8(4^1 2^4): column 1 = 2 A + B of L8(2^7) (A + B absorbed), columns 2-5 = C, A+C, B+C, A+B+C
  const OrthogonalArray l8 = standardArray("L8"), m = standardArray("L8(4^1 2^4)");
  ASSERT_EQ(m.runs(), 8);
  for (int r = 0; r < 8; ++r) {
    EXPECT_EQ(m.table[r][0], 2 * l8.table[r][0] + l8.table[r][1]) << r;
    for (int c = 1; c < 5; ++c) EXPECT_EQ(m.table[r][c], l8.table[r][c + 2]) << r;
  }
}

TEST(OrthogonalArray, TheSmallestArrayHoldingTheFactorsIsChosen) {
  EXPECT_EQ(smallestArrayFor({2, 2}).name, "L4(2^3)");
  EXPECT_EQ(smallestArrayFor({2, 2, 2, 2}).name, "L8(2^7)");
  EXPECT_EQ(smallestArrayFor({3, 3, 3}).name, "L9(3^4)");
  EXPECT_EQ(smallestArrayFor(repeat(8, 2)).name, "L16(2^15)");
  EXPECT_EQ(smallestArrayFor({4, 4, 4}).name, "L16(4^5)");
  EXPECT_EQ(smallestArrayFor(repeat(7, 3)).name, "L18(2^1 3^7)");
  EXPECT_EQ(smallestArrayFor(repeat(8, 3)).name, "L27(3^13)");
  EXPECT_EQ(smallestArrayFor(repeat(6, 4)).name, "L32(2^1 4^9)");
  // mixed arrays: the README's K_n (2) and alpha (4) fit L8(4^1 2^4), a full factorial
  EXPECT_EQ(smallestArrayFor({2, 4}).name, "L8(4^1 2^4)");
  EXPECT_EQ(smallestArrayFor({2, 2, 4}).name, "L8(4^1 2^4)");
  // paper 002's factors (2, 4, 4, 4) fit 16 runs (paper 002 itself used L32: --array L32)
  EXPECT_EQ(smallestArrayFor({2, 4, 4, 4}).name, "L16(4^4 2^3)");
  EXPECT_EQ(smallestArrayFor({2, 2, 2, 4, 4, 4}).name, "L16(4^4 2^3)");
  EXPECT_EQ(smallestArrayFor({4, 4, 2, 2, 2, 2, 2, 2, 2}).name, "L16(4^2 2^9)");
  // dummy levels: a 3-level factor on a 4-level column, a 2-level one on a 3-level column
  EXPECT_EQ(smallestArrayFor({3, 4, 4}).name, "L16(4^5)");
  EXPECT_EQ(smallestArrayFor({2, 3, 3}).name, "L9(3^4)");
  EXPECT_EQ(smallestArrayFor({2, 4, 4, 4, 4, 4, 4, 2}).name, "L32(2^1 4^9)");
  EXPECT_THROW(smallestArrayFor({5}), std::invalid_argument);
  EXPECT_THROW(smallestArrayFor(repeat(16, 2)), std::invalid_argument);
  EXPECT_THROW(smallestArrayFor(repeat(11, 4)), std::invalid_argument);
  EXPECT_THROW(standardArray("L12"), std::invalid_argument);
  // factors take the first free column with their level count, in order
  EXPECT_EQ(assignColumns(standardArray("L18"), {3, 2, 3}), (std::vector<int>{1, 0, 2}));
  // then a free column with more levels: L9 holds a 2-level factor on a 3-level column
  EXPECT_EQ(assignColumns(standardArray("L9"), {2}), (std::vector<int>{0}));
  EXPECT_THROW(assignColumns(standardArray("L9"), {4}), std::invalid_argument);
  EXPECT_THROW(assignColumns(standardArray("L4"), {3}), std::invalid_argument);
}

TEST(TaguchiDesign, DummyLevelsRepeatALevel) {
  // 3 levels on a 4-level column: 1 2 3 1 (choice 0), 1 2 3 2 (choice 1)
  EXPECT_EQ(dummyLevel(3, 4, 3), 0);
  EXPECT_EQ(dummyLevel(3, 4, 3, 1), 1);
  EXPECT_EQ(dummyLevel(2, 4, 3), 2);
  // 2 levels on a 3-level column: 1 2 1
  EXPECT_EQ(dummyLevel(2, 3, 2), 0);
  // 2 levels on a 4-level column: low bit, high bit, their sum
  EXPECT_EQ(dummyLevel(2, 4, 2, 0), 0);
  EXPECT_EQ(dummyLevel(2, 4, 2, 1), 1);
  EXPECT_EQ(dummyLevel(3, 4, 2, 2), 0);
  EXPECT_EQ(dummyLevel(3, 3, 3), 3);
  EXPECT_EQ(dummyChoices(4, 3), 3);
  EXPECT_EQ(dummyChoices(3, 2), 2);
  EXPECT_EQ(dummyChoices(4, 4), 1);
  // a 3-level factor on L16(4^5): level 1 on 8 runs, levels 2 and 3 on 4 each
  const TaguchiDesign d = designFor(standardArray("L16(4^5)"), {3, 4, 4});
  std::vector<int> count(3, 0);
  for (const auto& lv : d.run_levels) ++count[lv[0]];
  EXPECT_EQ(count, (std::vector<int>{8, 4, 4}));
  EXPECT_EQ(d.dummies(), 1);
  EXPECT_EQ(d.cases(), 16);  // columns 2 and 3 alone tell the runs apart
}

TEST(TaguchiDesign, ARunWithTheParameterSetOfAnEarlierRunIsTheSameCase) {
  // the README's K_n (2 levels) and alpha (4) on L32 (as --array L32 forces): 8 cases of 4 runs each
  const TaguchiDesign big = designFor(standardArray("L32"), {2, 4});
  EXPECT_EQ(big.cases(), 8);
  std::vector<int> runs_per_case(8, 0);
  for (int r = 0; r < 32; ++r) {
    const int k = big.case_of_run[r];
    ++runs_per_case[k];
    EXPECT_EQ(big.run_levels[r], big.run_levels[big.first_run[k]]) << r;
    EXPECT_LE(big.first_run[k], r);
  }
  EXPECT_EQ(runs_per_case, std::vector<int>(8, 4));
  // the distinct cases are the full factorial 2 x 4
  std::vector<std::vector<int>> cases = big.caseLevels();
  std::sort(cases.begin(), cases.end());
  EXPECT_EQ(std::unique(cases.begin(), cases.end()), cases.end());
  EXPECT_EQ(cases.size(), 8u);
  // the smallest array holds them with no repeat
  const TaguchiDesign small = smallestDesignFor({2, 4});
  EXPECT_EQ(small.array.runs(), 8);
  EXPECT_EQ(small.cases(), 8);
  // a 2-level factor on L9 (dummy level): 9 runs, 6 distinct cases (level 1 of the factor twice)
  const TaguchiDesign l9 = designFor(standardArray("L9"), {2, 3});
  EXPECT_EQ(l9.cases(), 6);
  // two 3-level factors on L16(4^5) beside a 4-level one: level 1 repeated on both would make
  // 2 pairs of runs the same case (any two columns fix the third), so the second repeats its level 2
  const TaguchiDesign three = designFor(standardArray("L16(4^5)"), {3, 3, 4});
  EXPECT_EQ(three.cases(), 16);
  EXPECT_EQ(three.dummy_choice, (std::vector<int>{0, 1, 0}));
}

TEST(TaguchiDesign, EveryChosenDesignHasOrthogonalCases) {
  // every list of 1 to 6 factors of 2, 3 or 4 levels (in non-decreasing order) that an array holds:
  // the distinct cases have proportional frequencies, so the ANOVA's SS are least-squares SS
  int designs = 0;
  std::function<void(std::vector<int>)> each = [&](std::vector<int> levels) {
    if (!levels.empty()) {
      try {
        const TaguchiDesign d = smallestDesignFor(levels);
        ++designs;
        EXPECT_TRUE(hasProportionalFrequencies(d.caseLevels(), levels)) << d.array.name;
        EXPECT_TRUE(isOrthogonal(d.array)) << d.array.name;
      } catch (const std::invalid_argument&) {
      }
    }
    if (levels.size() == 6) return;
    for (int l = levels.empty() ? 2 : levels.back(); l <= 4; ++l) {
      auto next = levels;
      next.push_back(l);
      each(next);
    }
  };
  each({});
  // of the 83 lists only 334, 233334 and 333334 were held by no array before the dummy choices
  EXPECT_EQ(designs, 83);
  // the check itself fails on cases that are not in proportion
  EXPECT_FALSE(hasProportionalFrequencies({{0, 0}, {0, 1}, {1, 0}}, {2, 2}));
  EXPECT_FALSE(hasProportionalFrequencies({{0, 0}, {0, 1}}, {2, 2}));  // level 2 of factor 1 missing
  EXPECT_TRUE(hasProportionalFrequencies({{0, 0}, {0, 1}, {1, 0}, {1, 1}, {0, 0}, {0, 1}}, {2, 2}));
}

}  // namespace
}  // namespace snakesim
