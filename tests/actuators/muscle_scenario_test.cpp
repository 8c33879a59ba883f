// Pneumatic muscles in scenario files (issue 11 item 5): the paper 003
// experiments load, build and run with the muscle columns; the valve table
// round-trips through the resolved tree; bad input gives FILE:LINE: KEY.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {
namespace {

constexpr const char* kFile = "p3.yaml";
constexpr int kJoints = 5;
// a short run: long enough for the first valves to fill (several time constants of 0.1 s)
constexpr double kShortRun_s = 0.6;
// pressures may overshoot the supply by no more than round-off of the RK4 lag
constexpr double kPressureTol_Pa = 1e-6;

std::string experiment(const std::string& name) {
  std::ifstream in(std::filesystem::path(SNAKESIM_SOURCE_DIR) / "experiments" / name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// text with the first `from` replaced by `to` (the test fails if absent)
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// 1-based line of the first occurrence of `what`
int lineOf(const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  EXPECT_NE(pos, std::string::npos) << what;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

// parse must fail at file:line with the key; returns the problem text
std::string failure(const std::string& text, int line, const std::string& key) {
  try {
    parseScenario(text, kFile, {});
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.problem();
  }
  ADD_FAILURE() << "no error for key " << key;
  return "";
}

TEST(MuscleScenario, LocomotionExperimentLoadsWithThePapersValues) {
  const Scenario sc = parseScenario(experiment("paper003_locomotion.yaml"), kFile, {});
  ASSERT_EQ(sc.actuators.tag, PneumaticMuscleParams::kTag);
  const auto& p = sc.actuators.get<PneumaticMuscleParams>();
  // geometry from the contraction 60.0 -> 46.7 mm at 30 deg (docs/muscle.md)
  EXPECT_NEAR(muscleLength(p.geometry, MuscleSide::kLeft, 0.0), 0.060, 1e-12);
  EXPECT_NEAR(muscleLength(p.geometry, MuscleSide::kLeft, std::numbers::pi / 6), 0.0467, 1e-12);
  EXPECT_EQ(p.supply_pressure, 210e3);
  EXPECT_EQ(p.time_constant, 0.1);
  EXPECT_EQ(p.command, MuscleCommand::kWaveSign);
  EXPECT_EQ(p.wave.direction, MuscleWave::Direction::kTailToHead);
}

TEST(MuscleScenario, ShortRunWritesTheMuscleColumns) {
  for (const char* name : {"paper003_locomotion.yaml", "paper003_valve_table.yaml"}) {
    SCOPED_TRACE(name);
    const Scenario sc =
        parseScenario(experiment(name), kFile, {parseOverride("run.duration=" + std::to_string(kShortRun_s))});
    const auto system = buildSystem(sc);
    Data data = initialData(sc, *system);
    const RunResult rr = runScenario(sc, *system, data, {});
    ASSERT_TRUE(rr.completed) << rr.failure;
    const Table& T = rr.trajectory;
    ASSERT_GT(T.rows(), 2u);
    const size_t last = T.rows() - 1;
    double max_pressure = 0.0;
    for (int j = 1; j <= kJoints; ++j)
      for (const char* side : {"L", "R"}) {
        const std::string s = std::to_string(j) + "_" + side;
        const int cp = T.column("pressure_" + s + "_Pa"), cl = T.column("muscle_length_" + s + "_m"),
                  cf = T.column("muscle_force_" + s + "_N"), cv = T.column("valve_" + s);
        ASSERT_GE(cp, 0) << s;
        ASSERT_GE(cl, 0) << s;
        ASSERT_GE(cf, 0) << s;
        ASSERT_GE(cv, 0) << s;
        // vented at the start, never above the supply, forces only pull
        EXPECT_EQ(T.at(0, cp), 0.0);
        for (size_t k = 0; k < T.rows(); ++k) {
          EXPECT_LE(T.at(k, cp), 210e3 + kPressureTol_Pa);
          EXPECT_GE(T.at(k, cf), 0.0);
          EXPECT_TRUE(T.at(k, cv) == 0.0 || T.at(k, cv) == 1.0);
        }
        max_pressure = std::max(max_pressure, T.at(last, cp));
      }
    EXPECT_GT(max_pressure, 0.5 * 210e3);  // some valve has been open for > 0.1 s
    EXPECT_GE(T.column("muscle_torque_1_Nm"), 0);
    EXPECT_GE(T.column("muscle_work_abs_J"), 0);
    EXPECT_GT(T.at(last, T.column("muscle_work_abs_J")), 0.0);
  }
}

TEST(MuscleScenario, ValveTableRoundTripsThroughTheResolvedTree) {
  const Scenario a = parseScenario(experiment("paper003_valve_table.yaml"), kFile, {});
  const Scenario b = parseScenario(resolvedYaml(a), "resolved.yaml", {});
  const auto& pa = a.actuators.get<PneumaticMuscleParams>();
  const auto& pb = b.actuators.get<PneumaticMuscleParams>();
  ASSERT_EQ(pa.command, MuscleCommand::kTable);
  ASSERT_EQ(pa.table.time.size(), 6u);
  EXPECT_EQ(pa.table.time, pb.table.time);
  EXPECT_EQ(pa.table.state, pb.table.state);
  EXPECT_EQ(pa.table.repeat_period, pb.table.repeat_period);
  EXPECT_EQ(pb.geometry.h2, pa.geometry.h2);
  EXPECT_EQ(pb.geometry.w, pa.geometry.w);
}

TEST(MuscleScenario, BadInputNamesFileLineAndKey) {
  const std::string loc = experiment("paper003_locomotion.yaml");
  // a supply pressure outside the force model's range
  {
    const std::string t = edited(loc, "supply_pressure: 210000", "supply_pressure: 300000");
    EXPECT_NE(failure(t, lineOf(t, "supply_pressure: 300000"), "robot.actuators.supply_pressure").find("range"),
              std::string::npos);
  }
  // a pressure limit where eq 37 diverges (a - c ln P <= 0 beyond 490 kPa)
  {
    const std::string t = edited(loc, "pressure_max: 210000", "pressure_max: 600000");
    failure(t, lineOf(t, "pressure_max: 600000"), "robot.actuators.force_model.pressure_max");
  }
  // coefficients that make the formula undefined inside the pressure range
  {
    const std::string t = edited(loc, "c: 0.0113", "c: 0.02");
    failure(t, lineOf(t, "pressure_max: 210000"), "robot.actuators.force_model.pressure_max");
  }
  // a joint range on which eq 3 has no unique root (not monotone beyond 71.9 deg)
  {
    const std::string t = edited(loc, "joint_limit: 0.5235987755982988", "joint_limit: 1.4");
    failure(t, lineOf(t, "joint_limit: 1.4"), "robot.actuators.joint_limit");
  }
  // a rest length the geometry cannot reach
  {
    std::string t = edited(loc, "from: contraction\n", "from: dimensions\n      h2: 0.0317365\n      w: 0.011896\n");
    t = edited(t, "rest_length: 0.060", "rest_length: 0.090");
    t = edited(t, "      contracted_length: 0.0467  # m, default 0.0467; paper Fig. 15 (46.7 mm at 200 kPa)\n", "");
    t = edited(t, "      contracted_angle: 0.5235987755982988  # rad, default pi/6; paper Fig. 16 (30 deg)\n", "");
    failure(t, lineOf(t, "rest_length: 0.090"), "robot.actuators.geometry.rest_length");
  }
  // keys of the other geometry form are unknown
  {
    const std::string t = edited(loc, "from: contraction\n", "from: contraction\n      h2: 0.03\n");
    failure(t, lineOf(t, "h2: 0.03"), "robot.actuators.geometry.h2");
  }
  // a misspelt key
  {
    const std::string t = edited(loc, "period: 0.9226", "perod: 0.9226");
    EXPECT_NE(failure(t, lineOf(t, "perod: 0.9226"), "robot.actuators.valves.perod").find("period"),
              std::string::npos);
  }
  // the muscles run their own valve schedule: no gait, no controller torque
  {
    const std::string t = edited(loc, "type: none ", "type: serpenoid ");
    failure(t, lineOf(t, "type: serpenoid"), "gait.type");
  }
  {
    const std::string t = edited(loc, "type: open_loop", "type: computed_torque");
    failure(t, lineOf(t, "type: computed_torque"), "controller.type");
  }
  // links too short for the attachments
  {
    const std::string t = edited(loc, "link_length: 0.07", "link_length: 0.05");
    failure(t, lineOf(t, "link_length: 0.05"), "robot.link_length");
  }

  const std::string tab = experiment("paper003_valve_table.yaml");
  // rows not time-ordered: the row at its own line
  {
    const std::string t = edited(tab, "[0.307533,", "[0.1,");
    EXPECT_NE(failure(t, lineOf(t, "[0.1,"), "robot.actuators.valves.table.rows[2]").find("increase"),
              std::string::npos);
  }
  // a row whose width is not the muscle count
  {
    const std::string t = edited(tab, "[0.4613, 0, 1, 1, 0, 1, 0, 1, 0, 0, 1]", "[0.4613, 0, 1, 1, 0, 1, 0, 1, 0, 0]");
    EXPECT_NE(failure(t, lineOf(t, "[0.4613,"), "robot.actuators.valves.table.rows[3]").find("11 numbers"),
              std::string::npos);
  }
  // a valve state other than 0 or 1
  {
    const std::string t = edited(tab, "[0.615067, 0, 1,", "[0.615067, 0, 2,");
    failure(t, lineOf(t, "[0.615067,"), "robot.actuators.valves.table.rows[4]");
  }
  // the table rows must fit robot.links
  {
    const std::string t = edited(tab, "links: 6 ", "links: 7 ");
    failure(t, lineOf(t, "[0.0, 1,"), "robot.actuators.valves.table.rows[0]");
  }
}

TEST(MuscleScenario, KeysAreListed) {
  const std::string keys = scenarioKeysText(false);
  for (const char* k : {"robot.actuators.geometry.contracted_length", "robot.actuators.force_model.a",
                        "robot.actuators.supply_pressure", "robot.actuators.time_constant",
                        "robot.actuators.valves.command", "robot.actuators.valves.table.rows",
                        "robot.actuators.joint_limit"})
    EXPECT_NE(keys.find(k), std::string::npos) << k;
}

// Muscle runs' metrics count the muscles' mechanical power (eq 38's moment
// times the joint rate = sum F (-d') per joint): energy_abs_J is the integral
// of sum_i |tau_i phi_i'| that the element integrates itself (muscle_work_abs_J,
// an RK4 state, against the metrics' trapezoidal rule on the same steps), and
// the integral of sum_i |sum_sides F (-dL/dt)| computed here from the
// trajectory's forces and lengths alone (central differences at 1 kHz).
TEST(MuscleScenario, MetricsCountTheMusclesPower) {
  // trapezoidal rule on 2e-4 s steps against the RK4 state: same integrand
  constexpr double kStateTolRel = 1e-4;  // measured 2.8e-6 (3 s), 1.7e-6 (36 s)
  // finite differences and trapezoids at the 1 ms output rows (joints hit the end stops)
  constexpr double kTrajectoryTolRel = 0.02;  // measured 0.4 %
  constexpr double kRun_s = 3.0;
  const Scenario sc = parseScenario(experiment("paper003_locomotion.yaml"), kFile,
                                    {parseOverride("run.duration=" + std::to_string(kRun_s)),
                                     parseOverride("output.rate=1000")});
  const auto system = buildSystem(sc);
  Data data = initialData(sc, *system);
  const RunResult rr = runScenario(sc, *system, data, {});
  ASSERT_TRUE(rr.completed) << rr.failure;
  const Table& T = rr.trajectory;
  const size_t last = T.rows() - 1;
  const double work_abs = T.at(last, T.column("muscle_work_abs_J"));
  const double work_net = T.at(last, T.column("muscle_work_J"));
  ASSERT_GT(work_abs, 0.0);
  EXPECT_NEAR(rr.metrics.energy_abs_J, work_abs, kStateTolRel * work_abs);
  EXPECT_NEAR(rr.metrics.energy_net_J, work_net, kStateTolRel * work_abs);
  EXPECT_NEAR(rr.metrics.average_power_W, rr.metrics.energy_abs_J / rr.metrics.duration_s, 1e-12);
  EXPECT_GT(rr.metrics.mean_square_torque_N2m2, 0.0);
  // the trajectory's power column is the same integrand
  const int c_power = T.column("power_abs_W");
  ASSERT_GE(c_power, 0);
  // independent: sum_i |sum_sides F (-dL/dt)| from the force and length columns
  const int c_t = T.column("time_s");
  std::vector<double> power(T.rows(), 0.0);
  for (size_t k = 1; k + 1 < T.rows(); ++k) {
    const double dt = T.at(k + 1, c_t) - T.at(k - 1, c_t);
    for (int j = 1; j <= kJoints; ++j) {
      double p = 0.0;
      for (const char* side : {"L", "R"}) {
        const std::string s = std::to_string(j) + "_" + side;
        const int cf = T.column("muscle_force_" + s + "_N"), cl = T.column("muscle_length_" + s + "_m");
        p -= T.at(k, cf) * (T.at(k + 1, cl) - T.at(k - 1, cl)) / dt;
      }
      power[k] += std::abs(p);
    }
  }
  double energy = 0.0, energy_column = 0.0;
  for (size_t k = 1; k < T.rows(); ++k) {
    const double h = T.at(k, c_t) - T.at(k - 1, c_t);
    energy += 0.5 * h * (power[k] + power[k - 1]);
    energy_column += 0.5 * h * (T.at(k, c_power) + T.at(k - 1, c_power));
  }
  EXPECT_NEAR(rr.metrics.energy_abs_J, energy, kTrajectoryTolRel * energy);
  EXPECT_NEAR(rr.metrics.energy_abs_J, energy_column, kTrajectoryTolRel * energy);
}

}  // namespace
}  // namespace snakesim
