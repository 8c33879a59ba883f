#include "snakesim/io/scenario_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "map_reader.hpp"

namespace snakesim {

namespace {

// A small typed reader over one map node (the keys of this file only).
class MapReader : public io_detail::MapReaderBase {
 public:
  MapReader(const YAML::Node& node, std::string path, YAML::Node out, const ScenarioFail& fail)
      : MapReaderBase(node, std::move(path), fail), out_(out) {}
  static bool toDouble(const YAML::Node& n, double& v) {
    if (!n.IsScalar()) return false;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      return false;
    }
    return std::isfinite(v);
  }
  // number with bound: 0 any, 1 > 0, 2 >= 0
  double number(const std::string& key, double def, int bound, const char* unit) {
    double v = def;
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      if (!toDouble(n, v)) fail(key, fmt::format("expected a number ({}), got '{}'", unit, n.IsScalar() ? n.Scalar() : "a list or map"));
      if (bound == 1 && !(v > 0.0)) fail(key, fmt::format("must be > 0 {}, got {}", unit, n.Scalar()));
      if (bound == 2 && v < 0.0) fail(key, fmt::format("must be >= 0 {}, got {}", unit, n.Scalar()));
    }
    out_[key] = v;
    return v;
  }
  // a number, or a list of n numbers
  std::vector<double> numbers(const std::string& key, double def, int n, const char* unit) {
    const YAML::Node v = get(key);
    if (!v.IsDefined()) {
      out_[key] = def;
      return {def};
    }
    std::vector<double> out;
    double d = 0.0;
    if (v.IsScalar()) {
      if (!toDouble(v, d)) fail(key, fmt::format("expected a number ({}) or a list of {}", unit, n));
      out = {d};
      out_[key] = d;
      return out;
    }
    if (!v.IsSequence() || static_cast<int>(v.size()) != n)
      fail(key, fmt::format("expected a number ({}) or a list of {} numbers (one per joint)", unit, n));
    for (const auto& e : v) {
      if (!toDouble(e, d)) fail(key, "every entry must be a number");
      out.push_back(d);
    }
    out_[key] = out;
    return out;
  }
  std::string choice(const std::string& key, const std::string& def, const std::vector<std::string>& options) {
    std::string v = def;
    const YAML::Node n = get(key);
    if (n.IsDefined()) {
      v = n.IsScalar() ? n.Scalar() : "";
      if (std::find(options.begin(), options.end(), v) == options.end()) {
        std::string list;
        for (const auto& s : options) list += (list.empty() ? "" : " | ") + s;
        fail(key, fmt::format("unknown value '{}'; expected one of: {}", v, list));
      }
    }
    out_[key] = v;
    return v;
  }
  MapReader child(const std::string& key) {
    out_[key] = YAML::Node(YAML::NodeType::Map);
    return MapReader(get(key), sub(key), out_[key], fail_);
  }
  YAML::Node out() { return out_; }

 private:
  YAML::Node out_;
};

}  // namespace

TerrainSpec parseTerrainSpec(const YAML::Node& node, const std::string& path, YAML::Node out, const ScenarioFail& fail) {
  TerrainSpec spec;
  if (!node.IsDefined() || node.IsNull()) return spec;
  MapReader r(node, path, out, fail);
  r.allowOnly({"ground", "ground_height", "stair", "step", "polygons", "contact"}, " of environment.terrain");
  spec.enabled = true;
  // flat ground, optional stair / step, any polygons (paper 000 Fig. 10)
  const bool flat = r.choice("ground", "flat", {"flat", "none"}) == "flat";
  const double h0 = r.number("ground_height", 0.0, 0, "m");
  if (flat) spec.polygons.push_back(flatGroundPolygon(h0));
  if (r.has("stair")) {
    MapReader s = r.child("stair");
    s.allowOnly({"x0", "height", "width"}, " of a stair");
    const double x0 = s.number("x0", 0.0, 0, "m");
    const double h = s.number("height", 0.06, 1, "m");
    const double w = s.number("width", 0.11, 1, "m");
    spec.polygons.push_back(stairPolygon(x0, h0 + h, w, h0 + 0.05));
    // the block's base sits below the ground surface (buried corners)
    spec.polygons.back()[0].y() = spec.polygons.back()[1].y() = h0 - 0.05;
  }
  if (r.has("step")) {
    MapReader s = r.child("step");
    s.allowOnly({"x0", "height"}, " of a step");
    const double x0 = s.number("x0", 0.0, 0, "m");
    const double h = s.number("height", 0.05, 1, "m");
    auto P = stepPolygon(x0, h0 + h);
    P[0].y() = P[1].y() = h0 - 1.0;
    spec.polygons.push_back(P);
  }
  if (r.has("polygons")) {
    const YAML::Node ps = r.get("polygons");
    if (!ps.IsSequence()) r.fail("polygons", "expected a list of polygons, each a list of [x, y] vertices");
    YAML::Node ps_out(YAML::NodeType::Sequence);
    for (size_t k = 0; k < ps.size(); ++k) {
      const std::string key = fmt::format("{}.polygons[{}]", path, k);
      const YAML::Node P = ps[k];
      if (!P.IsSequence()) fail(key, P.Mark(), "expected a list of [x, y] vertices");
      std::vector<Vec2> v;
      for (size_t i = 0; i < P.size(); ++i) {
        const YAML::Node p = P[i];
        double x = 0, y = 0;
        if (!p.IsSequence() || p.size() != 2 || !MapReader::toDouble(p[0], x) || !MapReader::toDouble(p[1], y))
          fail(fmt::format("{}[{}]", key, i), p.Mark(), "expected a vertex [x, y] of two numbers (m)");
        v.emplace_back(x, y);
      }
      // closed: the last vertex repeats the first
      if (v.size() < 4 || (v.front() - v.back()).norm() != 0.0)
        fail(key, P.Mark(),
             fmt::format("polygon is not closed: its last vertex must repeat the first (got {} vertices)", v.size()));
      try {
        Terrain{{v}};
      } catch (const std::invalid_argument& e) {
        std::string what = e.what();
        const auto pos = what.find(": ");
        fail(key, P.Mark(), pos == std::string::npos ? what : what.substr(pos + 2));
      }
      spec.polygons.push_back(v);
      YAML::Node vo(YAML::NodeType::Sequence);
      for (const auto& q : v) {
        YAML::Node xy(YAML::NodeType::Sequence);
        xy.push_back(q.x());
        xy.push_back(q.y());
        vo.push_back(xy);
      }
      ps_out.push_back(vo);
    }
    r.out()["polygons"] = ps_out;
  }
  // paper 000 eqs 29-30
  MapReader c = r.child("contact");
  c.allowOnly({"k", "d", "mu", "v_reg", "mode", "radius"}, " of environment.terrain.contact");
  const ContactParams d;
  ContactParams& p = spec.contact;
  p.k = c.number("k", d.k, 2, "N/m");
  p.c = c.number("d", d.c, 2, "N s/m");
  p.mu = c.number("mu", d.mu, 2, "");
  p.v_reg = c.number("v_reg", d.v_reg, 1, "m/s");
  p.mode = c.choice("mode", "points_2n1", {"points_2n1", "exact"}) == "exact" ? ContactParams::Mode::kExact
                                                                            : ContactParams::Mode::kPoints2N1;
  p.radius = c.number("radius", p.mode == ContactParams::Mode::kExact ? 0.01 : 0.0, 2, "m");
  if (p.mode == ContactParams::Mode::kExact && !(p.radius > 0.0))
    c.fail("radius", "exact contact models each link as a capsule: radius must be > 0 m");
  try {
    Terrain t(spec.polygons);
  } catch (const std::invalid_argument& e) {
    r.fail(r.has("polygons") ? "polygons" : "stair", e.what());
  }
  return spec;
}

ActuatorSpec parseActuatorSpec(const YAML::Node& node, const std::string& path, YAML::Node out,
                               const ScenarioFail& fail) {
  ActuatorSpec spec;
  if (!node.IsDefined() || node.IsNull()) return spec;
  MapReader r(node, path, out, fail);
  const std::string type = r.choice("type", "rigid", {"rigid", "series_elastic"});
  if (type == "rigid") {
    r.allowOnly({"type"}, " of actuators type 'rigid'");
    return spec;
  }
  r.allowOnly({"type", "rotor_mass", "rotor_inertia", "gear", "stiffness", "damping"},
              " of actuators type 'series_elastic'");
  spec.series_elastic = true;
  const SeriesElasticParams d;
  SeriesElasticParams& p = spec.sea;
  p.rotor_mass = r.number("rotor_mass", d.rotor_mass, 2, "kg");
  p.rotor_inertia = r.number("rotor_inertia", d.rotor_inertia, 2, "kg m^2");
  p.gear = r.number("gear", d.gear, 1, "");
  p.stiffness = r.number("stiffness", d.stiffness, 1, "N m/rad");
  p.damping = r.number("damping", d.damping, 2, "N m s/rad");
  return spec;
}

PedalWaveGait parsePedalWaveGait(const YAML::Node& node, const std::string& path, YAML::Node out, int njoint,
                                 const ScenarioFail& fail) {
  MapReader r(node, path, out, fail);
  r.allowOnly({"type", "A_p", "omega", "eta"}, " of gait type 'pedal_wave'");
  const PedalWaveGait d;
  PedalWaveGait g;
  // paper 000 eq 1 / eq 34
  g.A_p = r.number("A_p", d.A_p, 0, "rad");
  g.omega = r.number("omega", d.omega, 0, "rad/s");
  const std::vector<double> eta = r.numbers("eta", d.eta, njoint, "rad");
  if (eta.size() == 1) g.eta = eta[0];
  else g.eta_joint = eta;
  return g;
}

const std::vector<std::string>& adaptiveGaitKeys() {
  static const std::vector<std::string> keys = {"M_d", "D_d", "K_d", "k_c", "Pi_n"};
  return keys;
}

AdaptiveGaitParams parseAdaptiveGait(const YAML::Node& node, const std::string& path, YAML::Node out, int njoint,
                                     bool adaptive, const ScenarioFail& fail) {
  MapReader r(node, path, out, fail);
  AdaptiveGaitParams a;
  if (!adaptive) {
    for (const auto& k : adaptiveGaitKeys())
      if (r.has(k)) r.fail(k, "applies to controller type 'adaptive_pedal' only");
    return a;
  }
  // paper 000 eq 35
  const AdaptiveGaitParams d;
  a.M_d = r.number("M_d", d.M_d, 1, "N m s^2/rad");
  a.D_d = r.number("D_d", d.D_d, 2, "N m s/rad");
  a.K_d = r.number("K_d", d.K_d, 2, "N m/rad");
  a.k_c = r.number("k_c", d.k_c, 0, "");
  if (r.has("Pi_n")) a.Pi_n = r.numbers("Pi_n", 0.0, njoint, "rad");
  return a;
}

void addTerrainAndActuators(const TerrainSpec& terrain, const ActuatorSpec& actuators, Model& model,
                            std::vector<std::unique_ptr<ForceElement>>& elements) {
  if (actuators.series_elastic) addSeriesElasticActuators(model, actuators.sea);
  if (terrain.enabled) elements.push_back(std::make_unique<TerrainContact>(Terrain(terrain.polygons), terrain.contact));
  if (actuators.series_elastic)
    elements.push_back(std::make_unique<SeriesElasticSpring>(std::vector<double>{actuators.sea.stiffness},
                                                             std::vector<double>{actuators.sea.damping}));
}

nlohmann::ordered_json terrainJson(const TerrainSpec& terrain) {
  nlohmann::ordered_json polys = nlohmann::ordered_json::array();
  if (terrain.enabled) {
    for (const auto& P : Terrain(terrain.polygons).polygonVertices()) {
      nlohmann::ordered_json poly = nlohmann::ordered_json::array();
      for (const auto& v : P) poly.push_back({v.x(), v.y()});
      polys.push_back(poly);
    }
  }
  return {{"polygons", polys}};
}

}  // namespace snakesim
