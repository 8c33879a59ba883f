// Orthogonal arrays: every array is orthogonal (every pair of columns holds
// every level pair equally often), has the standard size, the L32 layout
// reproduces the rows paper 002 prints, and the smallest array is chosen.
#include <gtest/gtest.h>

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
  const std::vector<Expected> expected = {
      {"L4", 4, repeat(3, 2)},       {"L8", 8, repeat(7, 2)}, {"L9", 9, repeat(4, 3)},  {"L16", 16, repeat(15, 2)},
      {"L16(4^5)", 16, repeat(5, 4)}, {"L18", 18, l18},        {"L27", 27, repeat(13, 3)}, {"L32", 32, l32}};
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

TEST(OrthogonalArray, TheSmallestArrayHoldingTheFactorsIsChosen) {
  EXPECT_EQ(smallestArrayFor({2, 2}).name, "L4(2^3)");
  EXPECT_EQ(smallestArrayFor({2, 2, 2, 2}).name, "L8(2^7)");
  EXPECT_EQ(smallestArrayFor({3, 3, 3}).name, "L9(3^4)");
  EXPECT_EQ(smallestArrayFor(repeat(8, 2)).name, "L16(2^15)");
  EXPECT_EQ(smallestArrayFor({4, 4, 4}).name, "L16(4^5)");
  EXPECT_EQ(smallestArrayFor({2, 3, 3}).name, "L18(2^1 3^7)");
  EXPECT_EQ(smallestArrayFor(repeat(7, 3)).name, "L18(2^1 3^7)");
  EXPECT_EQ(smallestArrayFor(repeat(8, 3)).name, "L27(3^13)");
  EXPECT_EQ(smallestArrayFor({2, 4, 4, 4}).name, "L32(2^1 4^9)");
  EXPECT_EQ(smallestArrayFor(repeat(6, 4)).name, "L32(2^1 4^9)");
  EXPECT_THROW(smallestArrayFor({5}), std::invalid_argument);
  EXPECT_THROW(smallestArrayFor(repeat(16, 2)), std::invalid_argument);
  EXPECT_THROW(smallestArrayFor({2, 2, 4}), std::invalid_argument);
  EXPECT_THROW(standardArray("L12"), std::invalid_argument);
  // factors take the first free column with their level count, in order
  EXPECT_EQ(assignColumns(standardArray("L18"), {3, 2, 3}), (std::vector<int>{1, 0, 2}));
  EXPECT_THROW(assignColumns(standardArray("L9"), {2}), std::invalid_argument);
}

}  // namespace
}  // namespace snakesim
