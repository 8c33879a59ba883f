// Paper 001's Propositions 2 and 3 (and Proposition 4's near-linear
// dependence on omega), checked case by case on the grids of
// experiments/paper001_run_all.sh (alpha 5-60 deg by 5, omega 30-210 deg/s
// by 30, delta 10-90 deg by 10) through the experiment files themselves:
// the complex model, the control-oriented model under both readings of its
// l (environment.water.l_reading), N = 5, 10, 20, and the robot-like case
// (n = 9), each with lateral undulation and eel-like motion.
//
// The runs are the files' own 30 s: one 30 s swim costs about 0.1-0.2 s
// (Dormand-Prince with steps of at most 1 ms, docs/convergence.md), so
// nothing is shortened and every claim
// here is the one docs/water.md and the ledger (experiments/ledger.py)
// report from the same grids. Where a claim does not hold, the case is
// listed below as an expected failure: a claim that starts to hold, or one
// that stops, fails the test (update the list, docs/water.md and the ledger
// together).
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Prop 4, "almost linearly": max/min of v/omega over the omega grid at most
// 1 + kLinearityTol (docs/water.md states 10 %).
constexpr double kLinearityTol = 0.10;
// Prop 2.2 read for small alpha (Remark 2): the first three alpha, 5-15 deg.
constexpr int kSmallAlphaPoints = 3;

struct Model001 {
  const char* name;
  const char* file;
  std::vector<std::string> sets;
  std::vector<int> links;  // empty: the file's own (the robot-like case, n = 9)
};
const std::vector<Model001> kModels = {
    {"complex", "paper001_complex.yaml", {}, {5, 10, 20}},
    {"co_half", "paper001_control_oriented.yaml", {"environment.water.l_reading=half_length"}, {5, 10, 20}},
    {"co_link", "paper001_control_oriented.yaml", {"environment.water.l_reading=link_length"}, {5, 10, 20}},
    {"robot", "paper001_robot.yaml", {}, {}}};
const char* const kGaits[] = {"lateral_undulation", "eel_like"};

struct Point {
  double velocity;  // paper 001 eq 24
  double power_cycles;  // eq 28 over whole gait cycles
  double power_last;    // eq 28 over the last whole cycle
};

// A case whose initial state is refused (scenario/initial_check: the body
// starts inside itself) has no point: nullopt, and `refused` says why.
std::optional<Point> runCase(const Model001& m, const std::vector<std::string>& sets, std::string* refused) {
  std::vector<Override> ov;
  for (const auto& s : m.sets) ov.push_back(parseOverride(s));
  for (const auto& s : sets) ov.push_back(parseOverride(s));
  const Scenario sc = loadScenario(std::string(SNAKESIM_SOURCE_DIR) + "/experiments/" + m.file, ov);
  const auto sys = buildSystem(sc);
  std::optional<Data> d;
  try {
    d.emplace(initialData(sc, *sys));
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("cross"), std::string::npos) << e.what();
    *refused = "starts inside itself";
    return std::nullopt;
  }
  const RunResult r = runScenario(sc, *sys, *d);
  EXPECT_TRUE(r.completed) << m.name << ": " << r.failure;
  EXPECT_TRUE(r.metrics.average_power_cycles_W.has_value() && r.metrics.power_last_cycle_W.has_value());
  return Point{r.metrics.average_speed_m_per_s, r.metrics.average_power_cycles_W.value_or(NAN),
               r.metrics.power_last_cycle_W.value_or(NAN)};
}

std::vector<double> grid(double first_deg, double last_deg, double step_deg) {
  std::vector<double> out;
  for (double x = first_deg; x <= last_deg + 1e-9; x += step_deg) out.push_back(x * kDeg);
  return out;
}

bool rising(const std::vector<double>& y) {
  for (size_t i = 1; i < y.size(); ++i)
    if (!(y[i] > y[i - 1])) return false;
  return true;
}
bool falling(const std::vector<double>& y) {
  for (size_t i = 1; i < y.size(); ++i)
    if (!(y[i] < y[i - 1])) return false;
  return true;
}

struct Series {
  std::vector<double> x, v, p_cycles, p_last;
};

// A claim on one case's sweep: true when it holds.
struct Claim {
  const char* text;
  bool (*holds)(const Series&);
};

// Runs every (model, N, gait) case over `values` of `key` and returns the
// failing claims as "model N gait: claim".
std::set<std::string> failures(const char* key, const std::vector<double>& values, const std::vector<Claim>& claims) {
  std::set<std::string> out;
  for (const Model001& m : kModels) {
    std::vector<int> links = m.links.empty() ? std::vector<int>{0} : m.links;
    for (int n : links) {
      for (const char* gait : kGaits) {
        Series s;
        for (double x : values) {
          std::vector<std::string> sets = {std::string("gait.pattern=") + gait, fmt::format("{}={}", key, x)};
          if (n > 0) sets.push_back(fmt::format("robot.links={}", n));
          std::string refused;
          const std::optional<Point> pt = runCase(m, sets, &refused);
          const std::string label = fmt::format("{} N{} {}", m.name, n > 0 ? n : 9, gait);
          // a refused case is named, and the claims are read on the others
          if (!pt) {
            out.insert(fmt::format("{}: refused at {} = {:.0f} deg ({})", label, key, x / kDeg, refused));
            continue;
          }
          const Point& p = *pt;
          s.x.push_back(x);
          s.v.push_back(p.velocity);
          s.p_cycles.push_back(p.power_cycles);
          s.p_last.push_back(p.power_last);
        }
        const std::string label = fmt::format("{} N{} {}", m.name, n > 0 ? n : 9, gait);
        for (const Claim& c : claims)
          if (!c.holds(s)) out.insert(label + ": " + c.text);
      }
    }
  }
  return out;
}

// Every failing claim is expected, and every expected one fails.
void expectExactly(const std::set<std::string>& got, const std::set<std::string>& expected) {
  for (const auto& f : got) EXPECT_TRUE(expected.count(f)) << "unexpected failure: " << f;
  for (const auto& f : expected)
    EXPECT_TRUE(got.count(f)) << "expected failure now holds (update the list, docs/water.md): " << f;
}

// Prop 2.1 and Prop 4: velocity rises, almost linearly, with omega; Prop
// 3.1: so does power. alpha 30 deg, delta 40 deg (the files' values; the
// robot-like case 30 deg, 30 deg).
TEST(Proposition001, OmegaSweep) {
  const std::vector<Claim> claims = {
      {"v rises with omega", [](const Series& s) { return rising(s.v); }},
      {"v/omega within 10 %",
       [](const Series& s) {
         double lo = INFINITY, hi = 0.0;
         for (size_t i = 0; i < s.x.size(); ++i) {
           lo = std::min(lo, s.v[i] / s.x[i]);
           hi = std::max(hi, s.v[i] / s.x[i]);
         }
         return hi <= (1.0 + kLinearityTol) * lo;
       }},
      {"P (whole cycles) rises with omega", [](const Series& s) { return rising(s.p_cycles); }},
      {"P (last cycle) rises with omega", [](const Series& s) { return rising(s.p_last); }},
  };
  // v/omega drifts by more than 10 % for the short (N = 5) swimmers, the
  // complex N = 10 lateral undulation and the robot-like lateral undulation;
  // the control-oriented lateral undulation at N = 10, 20 is linear.
  const std::set<std::string> expected = {
      "co_half N5 eel_like: v/omega within 10 %",
      "co_half N5 lateral_undulation: v/omega within 10 %",
      "co_link N5 eel_like: v/omega within 10 %",
      "complex N10 lateral_undulation: v/omega within 10 %",
      "complex N5 eel_like: v/omega within 10 %",
      "complex N5 lateral_undulation: v/omega within 10 %",
      "robot N9 lateral_undulation: v/omega within 10 %",
  };
  expectExactly(failures("gait.omega", grid(30, 210, 30), claims), expected);
}

// Prop 2.2 (at small alpha, Remark 2's range, and over the whole grid) and
// Prop 3.2: velocity and power rise with alpha. omega 120 deg/s, delta 40 deg
// (robot-like: 30 deg).
TEST(Proposition001, AlphaSweep) {
  const std::vector<Claim> claims = {
      {"v rises with alpha, 5-15 deg",
       [](const Series& s) { return rising({s.v.begin(), s.v.begin() + kSmallAlphaPoints}); }},
      {"v rises with alpha, 5-60 deg", [](const Series& s) { return rising(s.v); }},
      {"P (whole cycles) rises with alpha", [](const Series& s) { return rising(s.p_cycles); }},
      {"P (last cycle) rises with alpha", [](const Series& s) { return rising(s.p_last); }},
  };
  // Every case rises at 5-15 deg. Over 5-60 deg the complex model and the
  // robot-like case peak (lateral undulation near 30 deg, eel-like near
  // 45-50 deg); the control-oriented power falls at large alpha for eel-like
  // N = 10, 20 and lateral undulation N = 5 under l = link_length / 2.
  const std::set<std::string> expected = {
      "co_half N10 eel_like: P (last cycle) rises with alpha",
      "co_half N10 eel_like: P (whole cycles) rises with alpha",
      "co_half N20 eel_like: P (last cycle) rises with alpha",
      "co_half N20 eel_like: P (whole cycles) rises with alpha",
      "co_half N5 lateral_undulation: P (last cycle) rises with alpha",
      "co_half N5 lateral_undulation: P (whole cycles) rises with alpha",
      "co_half N5 lateral_undulation: v rises with alpha, 5-60 deg",
      "complex N10 eel_like: v rises with alpha, 5-60 deg",
      "complex N10 lateral_undulation: v rises with alpha, 5-60 deg",
      "complex N20 eel_like: v rises with alpha, 5-60 deg",
      "complex N20 lateral_undulation: v rises with alpha, 5-60 deg",
      "complex N5 lateral_undulation: v rises with alpha, 5-60 deg",
      "robot N9 eel_like: v rises with alpha, 5-60 deg",
      "robot N9 lateral_undulation: v rises with alpha, 5-60 deg",
  };
  expectExactly(failures("gait.alpha", grid(5, 60, 5), claims), expected);
}

// Prop 2.4: an interior delta_max; Prop 3.1-3.2: power falls with delta.
// alpha 30 deg, omega 120 deg/s; delta 10-90 deg by 10 (70-80 included).
TEST(Proposition001, DeltaSweep) {
  const std::vector<Claim> claims = {
      {"interior maximum of v in delta",
       [](const Series& s) {
         size_t best = 0;
         for (size_t i = 1; i < s.v.size(); ++i)
           if (s.v[i] > s.v[best]) best = i;
         return best > 0 && best + 1 < s.v.size();
       }},
      {"P (whole cycles) falls with delta", [](const Series& s) { return falling(s.p_cycles); }},
      {"P (last cycle) falls with delta", [](const Series& s) { return falling(s.p_last); }},
  };
  // The control-oriented model is fastest at the smallest delta for N = 20
  // (and lateral undulation N = 10 under l = link_length / 2); power rises
  // again from 70 to 80 deg (robot-like: 80 to 90) for lateral undulation of
  // the complex model with N = 10, 20.
  // Lateral undulation at N = 20 and delta 10 deg starts coiled through
  // itself (the joints sum to about 340 deg of turning): refused
  // (scenario/initial_check), so the complex model's peak at 20 deg is now
  // the grid's first point and no longer interior.
  const std::set<std::string> expected = {
      "co_half N20 lateral_undulation: refused at gait.delta = 10 deg (starts inside itself)",
      "co_link N20 lateral_undulation: refused at gait.delta = 10 deg (starts inside itself)",
      "complex N20 lateral_undulation: refused at gait.delta = 10 deg (starts inside itself)",
      "complex N20 lateral_undulation: interior maximum of v in delta",
      "co_half N10 lateral_undulation: interior maximum of v in delta",
      "co_half N20 eel_like: interior maximum of v in delta",
      "co_half N20 lateral_undulation: interior maximum of v in delta",
      "co_link N20 eel_like: interior maximum of v in delta",
      "co_link N20 lateral_undulation: interior maximum of v in delta",
      "complex N10 lateral_undulation: P (last cycle) falls with delta",
      "complex N10 lateral_undulation: P (whole cycles) falls with delta",
      "complex N20 lateral_undulation: P (last cycle) falls with delta",
      "complex N20 lateral_undulation: P (whole cycles) falls with delta",
      "robot N9 lateral_undulation: P (last cycle) falls with delta",
      "robot N9 lateral_undulation: P (whole cycles) falls with delta",
  };
  expectExactly(failures("gait.delta", grid(10, 90, 10), claims), expected);
}

}  // namespace
}  // namespace snakesim
