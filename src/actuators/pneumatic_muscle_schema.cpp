// Scenario keys of the pneumatic muscle pairs (robot.actuators.type:
// pneumatic_muscle, paper 003). Every key maps onto PneumaticMuscleParams;
// the cross-field rules are validatePneumaticMuscleParams', reported here at
// the scenario key that holds the offending value.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "snakesim/actuators/pneumatic_muscle.hpp"
#include "snakesim/schema/schema.hpp"

namespace snakesim {

namespace {

// Splits "KEY: what" (the library's messages) into its parts.
std::pair<std::string, std::string> splitMessage(const std::string& message) {
  const auto pos = message.find(": ");
  if (pos == std::string::npos) return {"", message};
  return {message.substr(0, pos), message.substr(pos + 2)};
}

// The scenario key (relative to robot.actuators) of a library key, and the
// message without a "row k: " prefix for table rows.
std::pair<std::string, std::string> scenarioKey(const std::string& key, std::string what, bool dimensions) {
  if (key == "h2" || key == "w") return {dimensions ? "geometry." + key : "geometry.contracted_length", what};
  if (key == "l" || key == "alpha" || key == "rest_length") return {"geometry." + key, what};
  if (key == "a" || key == "b" || key == "c" || key == "d" || key == "pressure_min" || key == "pressure_max" ||
      key == "length_max")
    return {"force_model." + key, what};
  if (key == "period" || key == "delta" || key == "amplitude" || key == "preload_force") return {"valves." + key, what};
  if (key == "repeat_period") return {"valves.table.repeat_period", what};
  if (key == "table") {
    int row = 0;
    if (std::sscanf(what.c_str(), "row %d: ", &row) == 1 && row > 0) {
      const auto pos = what.find(": ");
      return {fmt::format("valves.table.rows[{}]", row - 1), what.substr(pos + 2)};
    }
    return {"valves.table.rows", what};
  }
  if (key.empty()) return {"type", what};
  return {key, what};
}

}  // namespace

void describe(Archive& a, PneumaticMuscleParams& p) {
  // ---- geometry (paper 003 eqs 1-3) --------------------------------------------
  bool dimensions = false;
  a.section("geometry", [&](Archive& g) {
    std::string from = "contraction";
    g.choice("from", from, {"contraction", "dimensions"},
             {"", "contraction: h2 and w from the lengths at 0 deg and at contracted_angle; dimensions: h2 and w given",
              "paper 003 eq 3, Figs 15-16"});
    dimensions = from == "dimensions";
    g.number("rest_length", p.rest_length, Bound::kPositive,
             {"m", "muscle length at 0 kPa and 0 deg (paper: 60.0 mm); checked against the geometry",
              "paper 003 Fig. 15"});
    g.number("l", p.geometry.l, Bound::kNonNegative,
             {"m", "arm of the rotating attachment feature (not dimensioned in the paper; no effect once a, b are fixed)",
              "paper 003 eqs 1-2, Fig. 6"});
    g.number("alpha", p.geometry.alpha, Bound::kAny,
             {"rad", "attachment angle, held constant as the paper's model does (about 10 deg)", "paper 003 Fig. 17"});
    double contracted_length = 0.0467, contracted_angle = std::numbers::pi / 6;
    if (g.listing() || !dimensions) {
      g.when("from: contraction");
      g.number("contracted_length", contracted_length, Bound::kPositive,
               {"m", "muscle length at 200 kPa (paper: 46.7 mm)", "paper 003 Fig. 15"});
      g.number("contracted_angle", contracted_angle, Bound::kPositive,
               {"rad", "joint angle at contracted_length (paper: 30 deg)", "paper 003 Fig. 16, eq 3"});
    }
    if (g.listing() || dimensions) {
      g.when("from: dimensions");
      g.number("h2", p.geometry.h2, Bound::kPositive,
               {"m", "joint to the attachment feature along the link", "paper 003 eqs 1-2"});
      g.number("w", p.geometry.w, Bound::kPositive, {"m", "half width of the link", "paper 003 eqs 1-2"});
    }
    g.when("");
    if (!dimensions) {
      try {
        p.geometry = geometryFromContraction(p.rest_length, contracted_length, contracted_angle, p.geometry.l,
                                             p.geometry.alpha);
      } catch (const std::invalid_argument& e) {
        const auto [key, what] = splitMessage(e.what());
        g.fail(key.empty() ? "contracted_length" : key, what);
      }
    }
  }, {"", "attachment geometry of every joint's muscle pair", "paper 003 eqs 1-6"});

  // ---- force-pressure-length model (paper 003 eqs 34-37) ------------------------
  a.section("force_model", [&](Archive& f) {
    MuscleForceModel& m = p.force;
    f.number("a", m.a, Bound::kAny, {"1/N", "ln m = a F + b (natural log, L in mm)", "paper 003 eq 35"});
    f.number("b", m.b, Bound::kAny, {"ln(mm)", "ln m = a F + b", "paper 003 eq 35"});
    f.number("c", m.c, Bound::kAny, {"1/N", "n = c F + d (P in kPa)", "paper 003 eq 36"});
    f.number("d", m.d, Bound::kAny, {"", "n = c F + d", "paper 003 eq 36"});
    f.number("pressure_min", m.pressure_min, Bound::kPositive,
             {"Pa", "below it the muscle is deflated, F = 0 (ln P undefined at 0)", "paper 003 eq 37"});
    f.number("pressure_max", m.pressure_max, Bound::kPositive,
             {"Pa", "pressures are clamped here; rejected where a - c ln P <= 0 (490 kPa with the paper's values)",
              "paper 003 eq 37, Fig. 19"});
    f.number("length_max", m.length_max, Bound::kPositive,
             {"m", "longer muscles are clamped here (paper data 46-60 mm)", "paper 003 Figs 20-21"});
  }, {"", "force-pressure-length model F = (ln L - b + d ln P) / (a - c ln P)", "paper 003 eqs 34-37"});

  // ---- supply, lag, end stops -------------------------------------------------
  a.number("supply_pressure", p.supply_pressure, Bound::kPositive,
           {"Pa", "valve supply pressure, inside [pressure_min, pressure_max]", "paper 003 sec. 4.3 (210 kPa)"});
  a.number("time_constant", p.time_constant, Bound::kPositive,
           {"s", "first-order pressure lag dP/dt = (P_cmd - P) / time_constant", "paper 003 sec. 4.3 (0.1 s)"});
  a.number("joint_limit", p.joint_limit, Bound::kPositive,
           {"rad",
            "range the geometry is checked over, and the end stop at +-joint_limit unless robot.joint_limit is given "
            "(both are the robot's one joint-limit stop)",
            "paper 003 sec. 6.1 (+-30 deg)"});
  a.number("stop_stiffness", p.stop_stiffness, Bound::kNonNegative,
           {"N m/rad",
            "end-stop spring beyond the limit, also of a narrower robot.joint_limit (not in the paper: 1 deg past "
            "holds 0.35 N m)",
            ""});
  a.number("stop_damping", p.stop_damping, Bound::kNonNegative,
           {"N m s/rad",
            "end-stop damping beyond the limit, also of a narrower robot.joint_limit (not in the paper: about half of "
            "critical)",
            ""});

  // ---- valves -------------------------------------------------------------------
  a.section("valves", [&](Archive& v) {
    enumeration<MuscleCommand>(v, "command", p.command,
                               {{"wave_sign", MuscleCommand::kWaveSign},
                                {"table", MuscleCommand::kTable},
                                {"proportional", MuscleCommand::kProportional}},
                               {"", "wave_sign: valves from the sign of the travelling curvature wave; table: valve "
                                    "states over time; proportional: pressure from a joint reference through eqs 3, 37",
                                "paper 003 sec. 4.3, Fig. 10"});
    const bool wave = p.command != MuscleCommand::kTable;
    if (v.listing() || wave) {
      v.when("command: wave_sign or proportional");
      v.number("period", p.wave.period, Bound::kPositive,
               {"s", "one full valve cycle (not in the paper: 4 (pi/6) / 2.27 rad/s from eq 39's numbers)",
                "paper 003 eq 39"});
      v.number("delta", p.wave.delta, Bound::kAny,
               {"rad", "phase lag between neighbouring joints (serpenoid K_n = 1 on 6 links: 2 pi / 6)",
                "paper 003 Fig. 10"});
      enumeration<MuscleWave::Direction>(
          v, "direction", p.wave.direction,
          {{"tail_to_head", MuscleWave::Direction::kTailToHead}, {"head_to_tail", MuscleWave::Direction::kHeadToTail}},
          {"", "the way the wave travels (the paper says both)", "paper 003 sec. 6.3 (Fig. 27) vs sec. 4.3"});
    }
    if (v.listing() || p.command == MuscleCommand::kProportional) {
      v.when("command: proportional");
      v.number("amplitude", p.wave.amplitude, Bound::kNonNegative,
               {"rad", "joint reference amplitude phi* = amplitude s_i(t), within joint_limit", ""});
      v.number("preload_force", p.preload_force, Bound::kNonNegative,
               {"N", "tension of each muscle at its reference length", "paper 003 eqs 34-36 solved for P"});
    }
    if (v.listing() || p.command == MuscleCommand::kTable) {
      v.when("command: table");
      v.section("table", [&](Archive& t) {
        const int width = 1 + 2 * (t.links() - 1);
        std::vector<std::vector<double>> rows;
        for (size_t k = 0; k < p.table.time.size(); ++k) {
          std::vector<double> r = {p.table.time[k]};
          for (int s : p.table.state[k]) r.push_back(s);
          rows.push_back(r);
        }
        t.rows("rows", rows, width, "t s, 1L, 1R, 2L, 2R, ... (0 vented, 1 open)",
               {"s, -", "valve states from each row's time on (zero-order hold), time-ordered", "paper 003 Fig. 10"});
        p.table.time.clear();
        p.table.state.clear();
        for (size_t k = 0; k < rows.size(); ++k) {
          p.table.time.push_back(rows[k][0]);
          std::vector<int> states;
          for (size_t i = 1; i < rows[k].size(); ++i) {
            const double s = rows[k][i];
            if (s != 0.0 && s != 1.0)
              t.fail(fmt::format("rows[{}]", k), fmt::format("valve states are 0 or 1, got {} in column {}", s, i + 1));
            states.push_back(static_cast<int>(s));
          }
          p.table.state.push_back(std::move(states));
        }
        t.number("repeat_period", p.table.repeat_period, Bound::kNonNegative,
                 {"s", "the table repeats with this period; 0 holds the last row", ""});
      }, {"", "valve table", "paper 003 Fig. 10"});
    }
    v.when("");
  }, {"", "how the valves are commanded", "paper 003 sec. 4.3"});

  // the cross-field rules (eq 3's root in the joint range, eq 37 defined on the pressure range, ...)
  if (a.listing()) return;
  if (const std::string e = validatePneumaticMuscleParams(p, a.links() - 1); !e.empty()) {
    const auto [key, what] = splitMessage(e);
    const auto [scenario_key, message] = scenarioKey(key, what, dimensions);
    a.fail(scenario_key, message);
  }
}

}  // namespace snakesim
