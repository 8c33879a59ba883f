#include "snakesim/io/scenario_water.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "snakesim/io/scenario.hpp"
#include "map_reader.hpp"

namespace snakesim {

namespace {

// A typed reader over one map node of this file's keys.
class WaterReader : public io_detail::MapReaderBase {
 public:
  using MapReaderBase::MapReaderBase;
  // a finite number, > 0 (positive) or >= 0
  double number(const std::string& key, double def, bool positive, const char* unit) const {
    const YAML::Node n = get(key);
    if (!n.IsDefined()) return def;
    double v = 0.0;
    bool ok = n.IsScalar() && n.Tag() != "!";
    if (ok) {
      try {
        v = n.as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok || !std::isfinite(v))
      fail(key, fmt::format("expected a number{}{}, got '{}'", *unit ? " in " : "", unit, n.IsScalar() ? n.Scalar() : "a non-number"));
    if (positive ? !(v > 0.0) : !(v >= 0.0)) fail(key, fmt::format("must be {} 0, got {}", positive ? ">" : ">=", v));
    return v;
  }
  bool boolean(const std::string& key, bool def) const {
    const YAML::Node n = get(key);
    if (!n.IsDefined()) return def;
    bool v = def;
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, fmt::format("expected true or false, got '{}'", n.IsScalar() ? n.Scalar() : "a non-scalar"));
    }
    return v;
  }
  Vec2 pair(const std::string& key, const Vec2& def) const {
    const YAML::Node n = get(key);
    if (!n.IsDefined()) return def;
    if (!n.IsSequence() || n.size() != 2) fail(key, "expected a list [x, y] in m/s");
    Vec2 v;
    for (int i = 0; i < 2; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(key, "expected a list of two numbers [x, y] in m/s");
      }
      if (!std::isfinite(v[i])) fail(key, "expected finite numbers");
    }
    return v;
  }
};

// The one value of a "one for all" list, or fail.
double uniform(const std::vector<double>& v, const char* key, const ScenarioFail& fail, const YAML::Node& robot) {
  for (double x : v)
    if (x != v[0]) {
      fail(fmt::format("robot.{}", key), robot.IsDefined() ? robot[key].Mark() : YAML::Mark::null_mark(),
           "the control-oriented model (paper 001 eqs 14-19) needs one value for all links");
      throw std::logic_error("ScenarioFail returned");
    }
  return v.at(0);
}

}  // namespace

WaterSpec parseWaterSpec(const YAML::Node& root, YAML::Node resolved, const Scenario& sc, const ScenarioFail& fail) {
  WaterSpec w;
  // model: full | control_oriented
  const YAML::Node model = root["model"];
  std::string model_name = "full";
  if (model.IsDefined()) {
    if (!model.IsScalar() || (model.Scalar() != "full" && model.Scalar() != "control_oriented")) {
      fail("model", model.Mark(), fmt::format("expected full or control_oriented, got '{}'",
                                              model.IsScalar() ? model.Scalar() : "a non-scalar"));
      throw std::logic_error("ScenarioFail returned");
    }
    model_name = model.Scalar();
    resolved["model"] = model_name;
  }
  w.control_oriented = model_name == "control_oriented";
  const YAML::Node env = root["environment"];
  const YAML::Node water = env.IsDefined() && env.IsMap() ? env["water"] : YAML::Node(YAML::NodeType::Undefined);
  const WaterReader r(water, "environment.water", fail);
  const bool given = water.IsDefined() && !water.IsNull();
  YAML::Node out = YAML::Node(YAML::NodeType::Map);

  if (!w.control_oriented) {
    if (!given) return w;
    // paper 001 eqs 5-10 (complex model); defaults: paper 001's simulation study
    const std::string ctx = " of environment.water for model full";
    r.allowOnly({"c_t", "c_n", "c_t2", "c_n2", "mu_n", "lambda1", "lambda2", "lambda3", "geometry", "current",
                 "added_mass_current_term"},
                ctx);
    HydroCoefficients c;
    if (r.has("geometry")) {
      for (const char* k : {"c_t", "c_n", "c_t2", "c_n2", "mu_n", "lambda1", "lambda2", "lambda3"})
        if (r.has(k)) r.fail(k, "give either geometry or the coefficients, not both");
      const WaterReader g(r.get("geometry"), "environment.water.geometry", fail);
      g.allowOnly({"a", "b", "rho", "C_f", "C_D", "C_A", "C_M"}, " of environment.water.geometry");
      FluidGeometry fg;
      fg.a = g.number("a", fg.a, true, "m");
      fg.b = g.number("b", fg.b, true, "m");
      fg.rho = g.number("rho", fg.rho, true, "kg/m^3");
      fg.C_f = g.number("C_f", fg.C_f, false, "");
      fg.C_D = g.number("C_D", fg.C_D, false, "");
      fg.C_A = g.number("C_A", fg.C_A, false, "");
      fg.C_M = g.number("C_M", fg.C_M, false, "");
      YAML::Node go(YAML::NodeType::Map);
      go["a"] = fg.a, go["b"] = fg.b, go["rho"] = fg.rho, go["C_f"] = fg.C_f, go["C_D"] = fg.C_D, go["C_A"] = fg.C_A,
      go["C_M"] = fg.C_M;
      out["geometry"] = go;
      // one coefficient set per link: l is half of each link's length
      w.hydro.coefficients.clear();
      for (int i = 0; i < sc.robot.links; ++i) {
        fg.half_length = 0.5 * (sc.robot.length.size() == 1 ? sc.robot.length[0] : sc.robot.length[i]);
        w.hydro.coefficients.push_back(hydroCoefficientsFromGeometry(fg));
      }
    } else {
      c.c_t = r.number("c_t", 0.2639, false, "N s/m");
      c.c_n = r.number("c_n", 4.2, false, "N s/m");
      c.c_t2 = r.number("c_t2", c.c_t, false, "N s^2/m^2");
      c.c_n2 = r.number("c_n2", c.c_n, false, "N s^2/m^2");
      c.mu_n = r.number("mu_n", 0.3957, false, "kg");
      c.lambda1 = r.number("lambda1", 2.2988e-7, false, "kg m^2");
      c.lambda2 = r.number("lambda2", 4.3103e-4, false, "N m s");
      c.lambda3 = r.number("lambda3", 2.2629e-5, false, "N m s^2");
      out["c_t"] = c.c_t, out["c_n"] = c.c_n, out["c_t2"] = c.c_t2, out["c_n2"] = c.c_n2, out["mu_n"] = c.mu_n;
      out["lambda1"] = c.lambda1, out["lambda2"] = c.lambda2, out["lambda3"] = c.lambda3;
      w.hydro.coefficients = {c};
    }
    w.hydro.current = r.pair("current", Vec2::Zero());
    w.hydro.added_mass_current_term = r.boolean("added_mass_current_term", true);
    YAML::Node cur(YAML::NodeType::Sequence);
    cur.push_back(w.hydro.current.x());
    cur.push_back(w.hydro.current.y());
    cur.SetStyle(YAML::EmitterStyle::Flow);
    out["current"] = cur;
    out["added_mass_current_term"] = w.hydro.added_mass_current_term;
    w.enabled = true;
    resolved["environment"]["water"] = out;
    return w;
  }

  // model: control_oriented (paper 001 eqs 14-21); defaults: paper 001's values
  r.allowOnly({"c_t", "c_n", "mu_n", "lambda1", "lambda2", "lambda3", "gait_scale"},
              " of environment.water for model control_oriented");
  ControlOrientedParams& p = w.co;
  p.links = sc.robot.links;
  p.l = 0.5 * uniform(sc.robot.length, "link_length", fail, root["robot"]);
  p.m = uniform(sc.robot.mass, "link_mass", fail, root["robot"]);
  p.g = sc.robot.g > 0.0 ? sc.robot.g : 9.81;
  p.c_t = r.number("c_t", 0.45, false, "N s/m");
  p.c_n = r.number("c_n", 5.0, false, "N s/m");
  p.mu_n = r.number("mu_n", 0.4, false, "kg");
  p.lambda1 = r.number("lambda1", 0.5, false, "1/s");
  p.lambda2 = r.number("lambda2", 20.0, false, "");
  p.lambda3 = r.number("lambda3", 0.01, false, "");
  // a joint angle phi moves the next link's CoM sideways by about l phi
  p.gait_scale = p.l;
  const YAML::Node gs = r.get("gait_scale");
  if (gs.IsDefined()) {
    double v = 0.0;
    try {
      v = gs.as<double>();
    } catch (const YAML::Exception&) {
      r.fail("gait_scale", "expected a number in m/rad");
    }
    if (!std::isfinite(v)) r.fail("gait_scale", "expected a finite number");
    p.gait_scale = v;
  }
  out["c_t"] = p.c_t, out["c_n"] = p.c_n, out["mu_n"] = p.mu_n, out["lambda1"] = p.lambda1;
  out["lambda2"] = p.lambda2, out["lambda3"] = p.lambda3, out["gait_scale"] = p.gait_scale;
  resolved["environment"]["water"] = out;
  // what the reduced model can run
  auto mismatch = [&](const std::string& key, const YAML::Node& n, const std::string& what) {
    fail(key, n.IsDefined() ? n.Mark() : model.Mark(), what);
    throw std::logic_error("ScenarioFail returned");
  };
  const YAML::Node gait = root["gait"], ctl = root["controller"], ground = env.IsDefined() ? env["ground"] : YAML::Node();
  if (!std::holds_alternative<SinusoidGait>(sc.gait))
    mismatch("gait.type", gait.IsDefined() ? gait["type"] : YAML::Node(),
             "the control-oriented model runs a sinusoid gait (paper 001 eq 22)");
  if (sc.controller.type != JointController::Type::kComputedTorque)
    mismatch("controller.type", ctl.IsDefined() ? ctl["type"] : YAML::Node(),
             "the control-oriented model runs the feedback-linearising controller of paper 001 eq 20: computed_torque");
  if (sc.ground.enabled)
    mismatch("environment.ground.model", ground.IsDefined() ? ground["model"] : YAML::Node(),
             "the control-oriented model swims: set environment.ground.model: none");
  if (sc.terrain.enabled || sc.actuators.series_elastic || sc.robot.plane != Plane::kHorizontal)
    mismatch("model", model, "the control-oriented model has no terrain, series elastic actuators or vertical plane");
  try {
    ControlOrientedModel check(p);
  } catch (const std::invalid_argument& e) {
    mismatch("environment.water", water, e.what());
  }
  return w;
}

void addWater(const WaterSpec& water, std::vector<std::unique_ptr<ForceElement>>& elements) {
  if (water.enabled && !water.control_oriented) elements.push_back(std::make_unique<Hydrodynamics>(water.hydro));
}

RunResult runScenario(const Scenario& sc, const System& system, Data& data, const std::function<void(double)>& progress) {
  if (!sc.water.control_oriented) return simulate(system, data, sc.integrator, sc.run, progress);
  const ControlOrientedModel model(sc.water.co);
  ControlOrientedRun run;
  run.gait = std::get<SinusoidGait>(sc.gait);
  run.controller = sc.controller;
  run.initial_pose = sc.initial.base_pose;
  run.joints_on_reference = sc.initial.joints_on_reference;
  return simulateControlOriented(model, run, sc.integrator, sc.run, progress);
}

}  // namespace snakesim
