// The progress printer (io/progress.hpp): what each --progress mode writes,
// to a terminal and elsewhere; lines at the interval, the start and the end
// with `always`, the end not printed twice, nothing with `never`.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "snakesim/io/progress.hpp"

namespace snakesim {
namespace {

// Everything written to f so far.
std::string written(std::FILE* f) {
  std::fflush(f);
  std::string s;
  std::rewind(f);
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) s.push_back(static_cast<char>(c));
  return s;
}

// an interval no test reaches, and one every update passes
constexpr double kNever = 1e9;
constexpr double kAlways = 1e-12;

TEST(Progress, ModesByNameAndWhereStderrGoes) {
  EXPECT_EQ(progressModeByName("auto"), ProgressMode::Auto);
  EXPECT_EQ(progressModeByName("always"), ProgressMode::Always);
  EXPECT_EQ(progressModeByName("never"), ProgressMode::Never);
  EXPECT_FALSE(progressModeByName("sometimes"));
  EXPECT_EQ(progressOutput(ProgressMode::Auto, 10, true).style, ProgressOutput::Style::Terminal);
  EXPECT_EQ(progressOutput(ProgressMode::Auto, 10, false).style, ProgressOutput::Style::Lines);
  EXPECT_FALSE(progressOutput(ProgressMode::Auto, 10, false).ends);
  EXPECT_EQ(progressOutput(ProgressMode::Always, 10, true).style, ProgressOutput::Style::Lines);
  EXPECT_TRUE(progressOutput(ProgressMode::Always, 10, true).ends);
  EXPECT_FALSE(progressOutput(ProgressMode::Never, 10, false).enabled());
  EXPECT_EQ(progressOutput(ProgressMode::Auto, 2.5, false).interval_s, 2.5);
}

TEST(Progress, LinesAtTheIntervalAndTheEndOnce) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressPrinter p(progressOutput(ProgressMode::Auto, kAlways, false), f);
    p.update("a");
    p.update("b");
    p.finish("b");  // the line just printed: not again
    p.update("c");  // after the end: nothing
  }
  EXPECT_EQ(written(f), "a\nb\n");
  std::fclose(f);
}

TEST(Progress, AutoOffATerminalIsQuietForAShortJobAlwaysShowsItsEnds) {
  std::FILE* quiet = std::tmpfile();
  std::FILE* ends = std::tmpfile();
  ASSERT_TRUE(quiet && ends);
  {
    ProgressPrinter a(progressOutput(ProgressMode::Auto, kNever, false), quiet);
    ProgressPrinter b(progressOutput(ProgressMode::Always, kNever, false), ends);
    for (const char* s : {"1", "2", "3"}) {
      a.update(s);
      b.update(s);
    }
    a.finish("done");
    b.finish("done");
  }
  EXPECT_EQ(written(quiet), "");
  EXPECT_EQ(written(ends), "1\ndone\n");
  std::fclose(quiet);
  std::fclose(ends);
}

TEST(Progress, ATerminalLineIsRedrawnThenKeptOrWiped) {
  std::FILE* kept = std::tmpfile();
  std::FILE* wiped = std::tmpfile();
  std::FILE* never = std::tmpfile();
  ASSERT_TRUE(kept && wiped && never);
  {
    ProgressPrinter k(progressOutput(ProgressMode::Auto, kNever, true), kept);
    k.update("long line");
    k.update("short");
    k.finish("end");
    ProgressPrinter w(progressOutput(ProgressMode::Auto, kNever, true), wiped);
    w.update("abc");
    w.finish("abc", /*clear=*/true);
    // a job that ends before its first update still shows its last state (a study's line)
    ProgressPrinter quick(progressOutput(ProgressMode::Auto, kNever, true), kept);
    quick.finish("quick");
    ProgressPrinter n(progressOutput(ProgressMode::Never, kAlways, true), never);
    n.update("x");
    n.finish("y");
  }
  // each redraw blanks what is left of the longer line before it
  EXPECT_EQ(written(kept), "\rlong line\rshort    \rend  \n\rquick\n");
  EXPECT_EQ(written(wiped), "\rabc\r   \r");
  EXPECT_EQ(written(never), "");
  for (std::FILE* f : {kept, wiped, never}) std::fclose(f);
}

TEST(Progress, ClockText) {
  EXPECT_EQ(clockText(0.0), "0:00");
  EXPECT_EQ(clockText(61.4), "1:01");
  EXPECT_EQ(clockText(3725.0), "1:02:05");
  EXPECT_EQ(clockText(-3.0), "0:00");
}

}  // namespace
}  // namespace snakesim
