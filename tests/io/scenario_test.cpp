// Scenario files: parsing, defaults, overrides, the resolved tree, building
// the System, and every bad-input case of issue 2 item 9 (file, line, key).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "snakesim/environment/ground.hpp"
#include "snakesim/scenario/scenario.hpp"

namespace snakesim {
namespace {

constexpr const char* kFile = "s.yaml";

// the example of the brief: every section, every key
const char* kFull = R"(name: demo_serpentine_002
description: "a test"
robot:
  links: 4
  link_length: [0.1, 0.2, 0.3, 0.4]
  link_mass: 0.2
  link_inertia: 0.001
  com_offset: [0.05, 0.1, 0.1, 0.2]
  plane: horizontal
environment:
  gravity: 9.5
  ground:
    model: coulomb
    mu_t: 0.02
    mu_n: 0.6
    v_threshold: 0.002
gait:
  type: serpenoid
  alpha: 0.4
  K_n: 2
  body_length: 1.5
  speed: 0.3
  accel: 1
  profile_T: 6
controller:
  type: pd_torque
  kp: 30
  kd: 6
  tau_limit: 2
integrator:
  method: dormand_prince
  dt: 1.0e-3
  rtol: 1.0e-7
  atol: 1.0e-9
initial:
  pose: [1, 2, 0.5]
  joints: straight
  base_velocity: zero
run:
  duration: 3
output:
  rate: 50
  forward: [0, 2]
)";

Scenario parse(const std::string& yaml, const std::vector<Override>& ovs = {}) {
  return parseScenario(yaml, kFile, ovs);
}

std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SNAKESIM_TEST_TMP) / "scenario_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

// ---- parsing and defaults -----------------------------------------------------

TEST(Scenario, DefaultsFillEveryKey) {
  const Scenario s = parse("name: x\n");
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.file, kFile);
  EXPECT_EQ(s.robot.links, 16);
  EXPECT_EQ(s.robot.length, std::vector<double>{0.1});
  EXPECT_EQ(s.robot.mass, std::vector<double>{0.1});
  EXPECT_TRUE(s.robot.inertia.empty());     // rod
  EXPECT_TRUE(s.robot.com_offset.empty());  // center
  EXPECT_EQ(s.robot.plane, Plane::kHorizontal);
  EXPECT_EQ(s.robot.g, 9.81);
  ASSERT_TRUE(s.groundFriction());
  const auto& c = s.ground.get<CoulombFriction>();
  EXPECT_EQ(c.mu_t, 0.01);
  EXPECT_EQ(c.mu_n, 0.55);
  EXPECT_EQ(c.v_c, 1e-3);
  const auto& g = s.gait.get<SerpenoidGait>();
  EXPECT_EQ(g.alpha, SerpenoidGait{}.alpha);
  EXPECT_EQ(g.speed, SerpenoidGait{}.speed);
  EXPECT_EQ(controllerTag(s), "computed_torque");
  EXPECT_EQ(s.controller.get<ComputedTorqueControl>().kp, 20.0);
  EXPECT_EQ(s.controller.get<ComputedTorqueControl>().kd, 5.0);
  EXPECT_EQ(s.integrator.type, IntegratorParams::Type::kRK4);
  EXPECT_EQ(s.integrator.dt, 1e-4);
  EXPECT_EQ(s.initial.base_pose, Vec3::Zero());
  EXPECT_TRUE(s.initial.joints_on_reference);
  EXPECT_TRUE(s.initial.base_from_momentum);
  EXPECT_EQ(s.run.duration, 10.0);
  EXPECT_EQ(s.run.output_rate, 100.0);
  EXPECT_FALSE(s.run.forward.has_value());
}

TEST(Scenario, NameDefaultsToFileStem) {
  EXPECT_EQ(parseScenario("robot: {links: 3}\n", "dir/my_run.yaml").name, "my_run");
}

TEST(Scenario, EveryKeyReachesTheStructs) {
  const Scenario s = parse(kFull);
  EXPECT_EQ(s.name, "demo_serpentine_002");
  EXPECT_EQ(s.description, "a test");
  EXPECT_EQ(s.robot.links, 4);
  EXPECT_EQ(s.robot.length, (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(s.robot.mass, std::vector<double>{0.2});
  EXPECT_EQ(s.robot.inertia, std::vector<double>{0.001});
  EXPECT_EQ(s.robot.com_offset, (std::vector<double>{0.05, 0.1, 0.1, 0.2}));
  EXPECT_EQ(s.robot.g, 9.5);
  const auto& c = s.ground.get<CoulombFriction>();
  EXPECT_EQ(c.mu_t, 0.02);
  EXPECT_EQ(c.mu_n, 0.6);
  EXPECT_EQ(c.v_c, 0.002);
  const auto& g = s.gait.get<SerpenoidGait>();
  EXPECT_EQ(g.alpha, 0.4);
  EXPECT_EQ(g.K_n, 2.0);
  EXPECT_EQ(g.body_length, 1.5);
  EXPECT_EQ(g.speed, 0.3);
  EXPECT_EQ(g.accel, 1.0);
  EXPECT_EQ(g.profile_T, 6.0);
  EXPECT_EQ(controllerTag(s), "pd_torque");
  EXPECT_EQ(s.controller.get<PdTorqueControl>().kp, 30.0);
  EXPECT_EQ(s.controller.get<PdTorqueControl>().kd, 6.0);
  EXPECT_EQ(s.controller.get<PdTorqueControl>().tau_limit, 2.0);
  EXPECT_EQ(s.integrator.type, IntegratorParams::Type::kDormandPrince);
  EXPECT_EQ(s.integrator.dt, 1e-3);
  EXPECT_EQ(s.integrator.rtol, 1e-7);
  EXPECT_EQ(s.integrator.atol, 1e-9);
  EXPECT_EQ(s.initial.base_pose, Vec3(1, 2, 0.5));
  EXPECT_FALSE(s.initial.joints_on_reference);
  EXPECT_FALSE(s.initial.base_from_momentum);
  EXPECT_EQ(s.run.duration, 3.0);
  EXPECT_EQ(s.run.output_rate, 50.0);
  ASSERT_TRUE(s.run.forward.has_value());
  EXPECT_EQ(*s.run.forward, Vec2(0, 1));  // normalised
}

TEST(Scenario, GroundModels) {
  const auto viscous = parse("environment: {ground: {model: viscous, c_t: 1, c_n: 5.5}}\n");
  EXPECT_EQ(viscous.ground.get<ViscousFriction>().c_t, 1.0);
  EXPECT_EQ(viscous.ground.get<ViscousFriction>().c_n, 5.5);

  const auto st = parse(
      "environment:\n  ground: {model: coulomb_static, mu_t: 0.2, mu_n: 0.5, f_static_t: 4, f_static_n: 1,\n"
      "    l_t: 1.0e-5, l_n: 2.0e-5, damping_t: 3, damping_n: 4, v_threshold: 0.01}\n");
  const auto& p = st.ground.get<StaticCoulombFriction>();
  EXPECT_EQ(p.mu_t, 0.2);
  EXPECT_EQ(p.mu_n, 0.5);
  EXPECT_EQ(p.f_s_t, 4.0);
  EXPECT_EQ(p.f_s_n, 1.0);
  EXPECT_EQ(p.l_t, 1e-5);
  EXPECT_EQ(p.l_n, 2e-5);
  EXPECT_EQ(p.c_s_t, 3.0);
  EXPECT_EQ(p.c_s_n, 4.0);
  EXPECT_EQ(p.v_reg, 0.01);

  const auto iso = parse("environment: {ground: {model: coulomb, isotropic: 0.3}}\n");
  EXPECT_EQ(iso.ground.get<CoulombFriction>().mu_t, 0.3);
  EXPECT_EQ(iso.ground.get<CoulombFriction>().mu_n, 0.3);
  const auto iso_v = parse("environment: {ground: {model: viscous, isotropic: 2}}\n");
  EXPECT_EQ(iso_v.ground.get<ViscousFriction>().c_t, 2.0);
  EXPECT_EQ(iso_v.ground.get<ViscousFriction>().c_n, 2.0);

  EXPECT_FALSE(parse("environment: {ground: {model: none}}\n").groundFriction());
}

TEST(Scenario, Gaits) {
  const auto sin = parse("gait: {type: sinusoid, alpha: 0.3, omega: 4, delta: 0.7, phi0: 0.1, pattern: eel_like}\n");
  const auto& g = sin.gait.get<SinusoidGait>();
  EXPECT_EQ(g.alpha, 0.3);
  EXPECT_EQ(g.omega, 4.0);
  EXPECT_EQ(g.delta, 0.7);
  EXPECT_EQ(g.phi0, 0.1);
  EXPECT_EQ(g.scaling, SinusoidGait::Scaling::kEelLike);
  EXPECT_EQ(parse("gait: {type: sinusoid}\n").gait.get<SinusoidGait>().scaling,
            SinusoidGait::Scaling::kLateralUndulation);

  // a torque wave runs open loop unless told otherwise
  const auto tw = parse("gait: {type: torque_wave, tau_max: 0.5, omega: 2}\n");
  EXPECT_EQ(tw.gait.get<TorqueWaveGait>().tau_max, 0.5);
  EXPECT_EQ(tw.gait.get<TorqueWaveGait>().omega, 2.0);
  EXPECT_EQ(controllerTag(tw), "open_loop");

  EXPECT_TRUE(parse("gait: {type: none}\n").gait.is<NoGait>());
  EXPECT_EQ(controllerTag(parse("gait: {type: none}\ncontroller: {type: open_loop}\n")), "open_loop");
}

TEST(Scenario, LoadsAFile) {
  const auto path = scratch("loads.yaml");
  std::ofstream(path) << kFull;
  const Scenario s = loadScenario(path.string());
  EXPECT_EQ(s.file, path.string());
  EXPECT_EQ(s.robot.links, 4);
}

// ---- overrides ----------------------------------------------------------------

TEST(Scenario, ParseOverride) {
  const Override a = parseOverride("gait.alpha=0.5");
  EXPECT_EQ(a.key, "gait.alpha");
  EXPECT_EQ(a.value, "0.5");
  EXPECT_EQ(a.source, "--set");
  // the value may itself hold '='
  EXPECT_EQ(parseOverride("description=a=b").value, "a=b");
  EXPECT_EQ(parseOverride("robot.link_mass=[0.1, 0.2]").value, "[0.1, 0.2]");
  for (const char* bad : {"gait.alpha", "=1", "gait..alpha=1", ".alpha=1", "gait.al pha=1", "gait.alpha.=1"}) {
    try {
      parseOverride(bad);
      ADD_FAILURE() << bad << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--set") << bad;
      EXPECT_EQ(std::string(e.what()).rfind("--set: ", 0), 0u) << e.what();
    }
  }
}

TEST(Scenario, OverridesApplyBeforeValidation) {
  // links=2 alone would clash with the file's 4-value lists: overrides act on the tree first
  const Scenario s = parse(kFull, {parseOverride("robot.links=2"), parseOverride("robot.link_length=[0.3, 0.4]"),
                                   parseOverride("robot.com_offset=center"), parseOverride("gait.alpha=0.7"),
                                   parseOverride("gait.alpha=0.8")});
  EXPECT_EQ(s.robot.links, 2);
  EXPECT_EQ(s.robot.length, (std::vector<double>{0.3, 0.4}));
  EXPECT_TRUE(s.robot.com_offset.empty());
  EXPECT_EQ(s.gait.get<SerpenoidGait>().alpha, 0.8);  // the later override wins
  EXPECT_EQ(s.resolved["gait"]["alpha"].as<std::string>(), "0.8");
  EXPECT_EQ(s.resolved["robot"]["links"].as<int>(), 2);
}

TEST(Scenario, OverridesCreateMissingSections) {
  const Scenario s = parse("name: x\n", {parseOverride("integrator.method=semi_implicit_euler"),
                                         parseOverride("environment.ground.model=viscous"),
                                         parseOverride("environment.ground.c_n=7")});
  EXPECT_EQ(s.integrator.type, IntegratorParams::Type::kSemiImplicitEuler);
  EXPECT_EQ(s.ground.get<ViscousFriction>().c_n, 7.0);
  EXPECT_EQ(s.ground.get<ViscousFriction>().c_t, ViscousFriction{}.c_t);
}

// ---- the resolved scenario ------------------------------------------------------

bool hasPath(const YAML::Node& node, const std::vector<std::string>& path, size_t i = 0) {
  if (i == path.size()) return node.IsDefined() && !node.IsNull();
  return node.IsMap() && hasPath(node[path[i]], path, i + 1);
}

TEST(Scenario, ResolvedHoldsEveryKey) {
  const Scenario s = parse("name: x\n");
  const std::vector<std::vector<std::string>> paths = {
      {"name"}, {"description"}, {"robot", "links"}, {"robot", "link_length"}, {"robot", "link_mass"},
      {"robot", "link_inertia"}, {"robot", "com_offset"}, {"robot", "plane"}, {"environment", "gravity"},
      {"environment", "ground", "model"}, {"environment", "ground", "mu_t"}, {"environment", "ground", "mu_n"},
      {"environment", "ground", "v_threshold"}, {"gait", "type"}, {"gait", "alpha"}, {"gait", "K_n"},
      {"gait", "body_length"}, {"gait", "speed"}, {"gait", "accel"}, {"gait", "profile_T"}, {"controller", "type"},
      {"controller", "kp"}, {"controller", "kd"}, {"controller", "tau_limit"}, {"integrator", "method"},
      {"integrator", "dt"}, {"integrator", "rtol"}, {"integrator", "atol"}, {"initial", "pose"},
      {"initial", "joints"}, {"initial", "base_velocity"}, {"run", "duration"}, {"output", "rate"},
      {"output", "forward"}};
  for (const auto& p : paths) {
    std::string joined;
    for (const auto& k : p) joined += "." + k;
    EXPECT_TRUE(hasPath(s.resolved, p)) << joined;
  }
  EXPECT_EQ(s.resolved["robot"]["link_inertia"].as<std::string>(), "rod");
  EXPECT_EQ(s.resolved["output"]["forward"].as<std::string>(), "initial");
}

TEST(Scenario, ResolvedNumbersAreShortestRoundTrip) {
  const Scenario s = parse("gait: {alpha: 0.1}\nintegrator: {dt: 1.0e-4}\n");
  EXPECT_EQ(s.resolved["gait"]["alpha"].as<std::string>(), "0.1");
  EXPECT_EQ(s.resolved["integrator"]["dt"].as<std::string>(), "0.0001");
  EXPECT_EQ(resolvedYaml(s).find("0.1000000"), std::string::npos);
}

TEST(Scenario, ResolvedYamlLoadsBackToTheSameScenario) {
  for (const char* text : {kFull, "name: x\n", "environment: {ground: {model: coulomb_static}}\ngait: {type: sinusoid}\n",
                           "environment: {ground: {model: viscous, isotropic: 2}}\ngait: {type: torque_wave}\n"}) {
    const Scenario a = parse(text);
    const Scenario b = parseScenario(resolvedYaml(a), kFile);
    EXPECT_EQ(resolvedYaml(a), resolvedYaml(b)) << text;
    EXPECT_EQ(a.robot.length, b.robot.length);
    EXPECT_EQ(a.run.forward.has_value(), b.run.forward.has_value());
  }
}

TEST(Scenario, ResolvedShowsOverrides) {
  const Scenario s = parse("name: x\n", {parseOverride("robot.link_mass=[0.1, 0.2, 0.3]"),
                                         parseOverride("robot.links=3")});
  EXPECT_NE(resolvedYaml(s).find("link_mass: [0.1, 0.2, 0.3]"), std::string::npos) << resolvedYaml(s);
}

TEST(Scenario, DescribeNamesTheEssentials) {
  const std::string d = describeScenario(parse(kFull));
  EXPECT_EQ(d.rfind("demo_serpentine_002 (4 links", 0), 0u) << d;
  EXPECT_NE(d.find("coulomb"), std::string::npos);
  EXPECT_NE(d.find("serpenoid"), std::string::npos);
  EXPECT_NE(d.find("pd_torque"), std::string::npos);
  EXPECT_NE(d.find("dormand_prince"), std::string::npos);
}

// ---- building the System --------------------------------------------------------

TEST(Scenario, BuildSystemUsesEveryRobotValue) {
  const Scenario s = parse(kFull);
  const auto sys = buildSystem(s);
  const Model& m = sys->model();
  ASSERT_EQ(m.nlink, 4);
  for (int i = 0; i < 4; ++i) {
    const int b = m.link_body[i];
    EXPECT_EQ(m.link_length[i], s.robot.length[i]);
    EXPECT_EQ(m.mass[b], 0.2);
    EXPECT_EQ(m.inertia_com[b], 0.001);
    EXPECT_EQ(m.com[b].x(), s.robot.com_offset[i]);
  }
  EXPECT_EQ(m.g, 9.5);
  ASSERT_EQ(sys->elements().size(), 1u);
  const auto* ground = dynamic_cast<const GroundFriction*>(sys->elements()[0].get());
  ASSERT_NE(ground, nullptr);
  EXPECT_EQ(std::get<CoulombFriction>(ground->law()).mu_n, 0.6);
  EXPECT_EQ(sys->controller().type(), "pd_torque");
  EXPECT_EQ(sys->gaitSpec().get<SerpenoidGait>().K_n, 2.0);
}

TEST(Scenario, BuildSystemRodInertiaAndNoGround) {
  const Scenario s = parse("robot: {links: 3, link_length: 0.2, link_mass: 0.3}\nenvironment: {ground: {model: none}}\n");
  const auto sys = buildSystem(s);
  EXPECT_TRUE(sys->elements().empty());
  const int b = sys->model().link_body[1];
  EXPECT_DOUBLE_EQ(sys->model().inertia_com[b], 0.3 * 0.2 * 0.2 / 12.0);
  EXPECT_DOUBLE_EQ(sys->model().com[b].x(), 0.1);
}

TEST(Scenario, InitialDataStartsOnTheReference) {
  const Scenario s = parse("robot: {links: 5}\ninitial: {pose: [1, 2, 0.3]}\n");
  const auto sys = buildSystem(s);
  const Data d = initialData(s, *sys);
  EXPECT_EQ(d.q[0], 1.0);
  EXPECT_EQ(d.q[1], 2.0);
  EXPECT_EQ(d.q[2], 0.3);
  JointReference ref;
  ref.resize(4);
  sys->reference(0.0, ref);
  for (int j = 0; j < 4; ++j) EXPECT_DOUBLE_EQ(d.q[sys->model().joint_dof[j]], ref.phi[j]);
}

// ---- the experiment files hold the papers' values ----------------------------------

std::string experiment(const std::string& name) {
  return (std::filesystem::path(SNAKESIM_SOURCE_DIR) / "experiments" / (name + ".yaml")).string();
}

TEST(Experiments, Paper002FilesHoldTaguchiRowOne) {
  for (const char* name : {"demo_serpentine_002", "paper002_coulomb", "paper002_viscous"}) {
    const Scenario s = loadScenario(experiment(name));
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.robot.links, 16) << name;
    EXPECT_EQ(s.robot.length, std::vector<double>{0.08}) << name;
    EXPECT_EQ(s.robot.mass, std::vector<double>{0.1}) << name;
    const auto& g = s.gait.get<SerpenoidGait>();
    EXPECT_EQ(g.alpha, 0.4) << name;
    EXPECT_EQ(g.K_n, 1.0) << name;
    EXPECT_EQ(controllerTag(s), "computed_torque") << name;
  }
  const Scenario demo = loadScenario(experiment("demo_serpentine_002"));
  const auto& c = demo.ground.get<CoulombFriction>();
  EXPECT_EQ(c.mu_t, 0.01);
  EXPECT_EQ(c.mu_n, 0.55);
  EXPECT_EQ(loadScenario(experiment("paper002_coulomb")).ground.get<CoulombFriction>().mu_n, 0.55);
  const Scenario viscous = loadScenario(experiment("paper002_viscous"));
  const auto& v = viscous.ground.get<ViscousFriction>();
  EXPECT_EQ(v.c_t, 1.0);
  EXPECT_EQ(v.c_n, 5.5);
}

TEST(Experiments, Paper004FilesHoldItsCases) {
  const Scenario c1 = loadScenario(experiment("paper004_case1"));
  const Scenario c2 = loadScenario(experiment("paper004_case2"));
  for (const Scenario* s : {&c1, &c2}) {
    EXPECT_EQ(s->robot.links, 20);
    const auto& g = s->gait.get<SerpenoidGait>();
    EXPECT_NEAR(g.alpha, 60.0 * std::numbers::pi / 180.0, 1e-15);
    EXPECT_EQ(g.K_n, 1.0);
    EXPECT_EQ(g.accel, 1.0);
    EXPECT_EQ(g.profile_T, 8.0);
    EXPECT_EQ(s->run.duration, 8.0);
  }
  const auto& p1 = c1.ground.get<StaticCoulombFriction>();
  EXPECT_EQ(p1.mu_t, 0.001);
  EXPECT_EQ(p1.mu_n, 0.5);
  EXPECT_EQ(p1.l_t, 1e-5);
  EXPECT_EQ(p1.f_s_t, 5.0);
  EXPECT_EQ(p1.l_n, 0.0);
  EXPECT_EQ(p1.f_s_n, 0.0);
  const auto& p2 = c2.ground.get<StaticCoulombFriction>();
  EXPECT_EQ(p2.mu_t, 0.2);
  EXPECT_EQ(p2.mu_n, 0.5);
  EXPECT_EQ(p2.f_s_t, 4.0);
  const Scenario tw = loadScenario(experiment("paper004_torque_wave"));
  EXPECT_EQ(tw.gait.get<TorqueWaveGait>().tau_max, 0.8);
  EXPECT_EQ(controllerTag(tw), "open_loop");
  const auto& p3 = tw.ground.get<StaticCoulombFriction>();
  EXPECT_EQ(p3.mu_t, 0.001);
  EXPECT_EQ(p3.mu_n, 0.9);
}

// ---- bad input (issue 2 item 9) --------------------------------------------------

TEST(InputError, MessageFormat) {
  EXPECT_STREQ(InputError("f.yaml", 3, "robot.links", "bad").what(), "f.yaml:3: robot.links: bad");
  EXPECT_STREQ(InputError("--set", 0, "robot.links", "bad").what(), "--set: robot.links: bad");
  EXPECT_STREQ(InputError("f.yaml", 2, "", "bad").what(), "f.yaml:2: bad");
  const InputError e("f.yaml", 3, "k", "what");
  EXPECT_EQ(e.file(), "f.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "k");
  EXPECT_EQ(e.problem(), "what");
}

struct BadCase {
  const char* label;
  const char* yaml;
  std::vector<std::string> sets;
  const char* file;  // where the message says the problem is
  int line;
  const char* key;
  const char* says;  // part of the explanation
};

// One row per kind of bad input: the message must name the file, the line and the key.
const std::vector<BadCase> kBadCases = {
    {"unknown top-level key", "name: x\nrobt:\n  links: 6\n", {}, kFile, 2, "robt", "unknown key (did you mean 'robot'?)"},
    {"unknown nested key", "name: x\nrobot:\n  links: 6\n  lnks: 3\n", {}, kFile, 4, "robot.lnks", "unknown key"},
    {"key of another ground model", "environment:\n  ground:\n    model: coulomb\n    c_n: 5\n", {}, kFile, 4,
     "environment.ground.c_n", "of ground model 'coulomb'"},
    {"key of another gait", "gait:\n  type: serpenoid\n  omega: 3\n", {}, kFile, 3, "gait.omega",
     "of gait type 'serpenoid'"},
    {"wrong type: text for integer", "robot:\n  links: six\n", {}, kFile, 2, "robot.links", "expected an integer"},
    {"wrong type: fraction for integer", "robot:\n  links: 6.5\n", {}, kFile, 2, "robot.links", "expected an integer"},
    {"wrong type: list for number", "gait:\n  alpha: [1, 2]\n", {}, kFile, 2, "gait.alpha", "expected a number"},
    {"wrong type: quoted number", "gait:\n  alpha: \"0.5\"\n", {}, kFile, 2, "gait.alpha", "expected a number"},
    {"wrong type: empty value", "gait:\n  alpha:\nrun: {duration: 1}\n", {}, kFile, 2, "gait.alpha",
     "expected a number, got nothing"},
    {"wrong type: scalar for section", "name: x\nrobot: 5\n", {}, kFile, 2, "robot", "expected a map"},
    {"wrong type: map for enum", "integrator:\n  method: {a: 1}\n", {}, kFile, 2, "integrator.method", "expected one of"},
    {"wrong type: text for pose", "initial:\n  pose: here\n", {}, kFile, 2, "initial.pose", "expected a list of 3"},
    {"not finite", "gait:\n  alpha: nan\n", {}, kFile, 2, "gait.alpha", "finite"},
    {"N < 2", "robot:\n  links: 1\n", {}, kFile, 2, "robot.links", "from 2"},
    {"zero mass", "robot:\n  link_mass: 0\n", {}, kFile, 2, "robot.link_mass", "must be > 0"},
    {"negative mass", "robot:\n  link_mass: -0.1\n", {}, kFile, 2, "robot.link_mass", "must be > 0, got -0.1 kg"},
    {"negative mass in a list", "robot:\n  links: 3\n  link_mass:\n    - 0.1\n    - -0.2\n    - 0.1\n", {}, kFile, 5,
     "robot.link_mass[1]", "must be > 0"},
    {"zero length", "robot:\n  link_length: 0\n", {}, kFile, 2, "robot.link_length", "must be > 0"},
    {"negative inertia", "robot:\n  link_inertia: -1\n", {}, kFile, 2, "robot.link_inertia", "must be > 0"},
    {"CoM beyond the link", "robot:\n  link_length: 0.1\n  com_offset: 0.2\n", {}, kFile, 3, "robot.com_offset",
     "beyond the end of link 1"},
    {"list length != N", "robot:\n  links: 3\n  link_mass: [0.1, 0.2]\n", {}, kFile, 3, "robot.link_mass",
     "expected 3 values"},
    {"dt = 0", "integrator:\n  dt: 0\n", {}, kFile, 2, "integrator.dt", "must be > 0"},
    {"dt < 0", "integrator:\n  dt: -1.0e-4\n", {}, kFile, 2, "integrator.dt", "must be > 0"},
    {"dt longer than the run", "integrator:\n  dt: 2\nrun:\n  duration: 1\n", {}, kFile, 2, "integrator.dt",
     "longer than run.duration"},
    {"negative tolerance", "integrator:\n  rtol: -1\n", {}, kFile, 2, "integrator.rtol", "must be > 0"},
    {"negative friction coefficient", "environment:\n  ground:\n    mu_t: -0.01\n", {}, kFile, 3,
     "environment.ground.mu_t", "must be >= 0"},
    {"negative viscous coefficient", "environment:\n  ground:\n    model: viscous\n    c_n: -5\n", {}, kFile, 4,
     "environment.ground.c_n", "must be >= 0"},
    {"negative static force", "environment:\n  ground:\n    model: coulomb_static\n    f_static_t: -1\n", {}, kFile,
     4, "environment.ground.f_static_t", "must be >= 0"},
    {"zero velocity threshold", "environment:\n  ground:\n    v_threshold: 0\n", {}, kFile, 3,
     "environment.ground.v_threshold", "must be > 0"},
    {"negative isotropic", "environment:\n  ground:\n    isotropic: -1\n", {}, kFile, 3,
     "environment.ground.isotropic", "must be >= 0"},
    {"isotropic and mu_t", "environment:\n  ground:\n    mu_t: 0.1\n    isotropic: 0.2\n", {}, kFile, 4,
     "environment.ground.isotropic", "either isotropic or mu_t"},
    {"negative gravity", "environment:\n  gravity: -9.81\n", {}, kFile, 2, "environment.gravity", "must be >= 0"},
    {"duration = 0", "run:\n  duration: 0\n", {}, kFile, 2, "run.duration", "must be > 0"},
    {"duration < 0", "run:\n  duration: -1\n", {}, kFile, 2, "run.duration", "must be > 0"},
    {"rate < 0", "output:\n  rate: -1\n", {}, kFile, 2, "output.rate", "must be >= 0"},
    {"zero forward", "output:\n  forward: [0, 0]\n", {}, kFile, 2, "output.forward", "non-zero"},
    {"unknown integrator", "integrator:\n  method: rk5\n", {}, kFile, 2, "integrator.method",
     "unknown value 'rk5' (did you mean 'rk4'?)"},
    {"unknown ground model", "environment:\n  ground:\n    model: ice\n", {}, kFile, 3, "environment.ground.model",
     "unknown value 'ice'"},
    {"unknown gait", "gait:\n  type: serpentine\n", {}, kFile, 2, "gait.type", "did you mean 'serpenoid'?"},
    {"unknown controller", "controller:\n  type: pid\n", {}, kFile, 2, "controller.type", "unknown value 'pid'"},
    {"unknown plane", "robot:\n  plane: diagonal\n", {}, kFile, 2, "robot.plane", "unknown value 'diagonal'"},
    {"unknown pattern", "gait:\n  type: sinusoid\n  pattern: eel\n", {}, kFile, 3, "gait.pattern", "unknown value"},
    {"unknown initial joints", "initial:\n  joints: bent\n", {}, kFile, 2, "initial.joints", "unknown value"},
    {"duplicate key", "robot:\n  links: 6\n  links: 7\n", {}, kFile, 3, "robot.links", "duplicate key (first given on line 2)"},
    {"bad name", "name: my run\n", {}, kFile, 1, "name", "plain name"},
    {"ground friction on a vertical plane", "robot:\n  plane: vertical\nenvironment:\n  ground:\n    model: coulomb\n", {},
     kFile, 5, "environment.ground.model", "on a vertical plane the ground is terrain contact"},
    {"vertical plane with the default ground", "robot:\n  plane: vertical\n", {}, kFile, 2, "robot.plane",
     "on a vertical plane the ground is terrain contact"},
    {"torque gait with a tracking controller", "gait:\n  type: torque_wave\ncontroller:\n  type: computed_torque\n", {},
     kFile, 4, "controller.type", "use open_loop"},
    {"angle gait open loop", "gait:\n  type: serpenoid\ncontroller:\n  type: open_loop\n", {}, kFile, 4,
     "controller.type", "use computed_torque or pd_torque"},
    {"YAML syntax error", "name: x\nrobot: [1, 2\ngait: {}\n", {}, kFile, 3, "", "YAML syntax error"},
    {"tab indentation", "name: x\ngait:\n\talpha: 1\n", {}, kFile, 3, "", "YAML syntax error"},
    {"two documents", "name: x\n---\nname: y\n", {}, kFile, 3, "", "more than one YAML document"},
    {"top level a list", "- a\n- b\n", {}, kFile, 1, "", "expected a map"},
    {"empty scenario", "", {}, kFile, 0, "", "the scenario is empty"},
    {"--set unknown key", "name: x\n", {"robot.lnks=3"}, "--set", 0, "robot.lnks", "unknown key"},
    {"--set unknown section", "name: x\n", {"robt.links=3"}, "--set", 0, "robt", "unknown key"},
    {"--set non-physical", "robot:\n  links: 6\n", {"robot.links=1"}, "--set", 0, "robot.links", "from 2"},
    {"--set wrong type", "name: x\n", {"gait.alpha=abc"}, "--set", 0, "gait.alpha", "expected a number"},
    {"--set list length", "robot:\n  links: 3\n", {"robot.link_mass=[1, 2]"}, "--set", 0, "robot.link_mass",
     "expected 3 values"},
    {"--set bad YAML", "name: x\n", {"gait.alpha=[1, 2"}, "--set", 0, "gait.alpha", "cannot read the value"},
    {"--set into a value", "robot:\n  links: 6\n", {"robot.links.x=1"}, "--set", 0, "robot.links.x", "not a map"},
    {"--set key of another model", "name: x\n", {"environment.ground.c_t=1"}, "--set", 0, "environment.ground.c_t",
     "of ground model 'coulomb'"},
    // a file problem is still reported in the file when an override touches something else
    {"file error beside an override", "robot:\n  links: 6\n  link_mass: 0\n", {"robot.links=4"}, kFile, 3,
     "robot.link_mass", "must be > 0"},
};

TEST(ScenarioBadInput, EveryCaseNamesFileLineAndKey) {
  for (const auto& c : kBadCases) {
    std::vector<Override> ovs;
    for (const auto& s : c.sets) ovs.push_back(parseOverride(s));
    try {
      parse(c.yaml, ovs);
      ADD_FAILURE() << c.label << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), c.file) << c.label << ": " << msg;
      EXPECT_EQ(e.line(), c.line) << c.label << ": " << msg;
      EXPECT_EQ(e.key(), c.key) << c.label << ": " << msg;
      // "FILE:LINE: KEY: what", LINE left out when there is none, KEY when there is none
      std::string head = c.file;
      if (c.line > 0) head += ":" + std::to_string(c.line);
      head += ": ";
      if (*c.key) head += std::string(c.key) + ": ";
      EXPECT_EQ(msg.rfind(head, 0), 0u) << c.label << ": " << msg;
      EXPECT_NE(msg.find(c.says), std::string::npos) << c.label << ": " << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << c.label << ": one line: " << msg;
    }
  }
}

TEST(ScenarioBadInput, MissingFile) {
  const auto path = scratch("no_such_file.yaml");
  std::filesystem::remove(path);
  try {
    loadScenario(path.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(std::string(e.what()), path.string() + ": cannot open the scenario file: no such file");
  }
}

TEST(ScenarioBadInput, DirectoryIsNotAScenario) {
  const auto dir = scratch("a_folder.yaml");
  std::filesystem::create_directories(dir);
  EXPECT_THROW(loadScenario(dir.string()), InputError);
}

TEST(ScenarioBadInput, LineNumbersComeFromTheFileOnDisk) {
  const auto path = scratch("lines.yaml");
  std::ofstream(path) << "# comment\n\nname: x\nrobot:\n  links: 6\n\n  link_mass: -1\n";
  try {
    loadScenario(path.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path.string() + ":7: robot.link_mass: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace snakesim

namespace snakesim {
namespace {

// Quoted numbers are refused, quoted names are not: YAML users quote text.
TEST(Scenario, QuotedNamesAndKeywordsAreText) {
  const Scenario s = parseScenario(
      "name: \"quoted\"\nrobot: {links: 3, link_inertia: 'rod'}\ngait: {type: \"sinusoid\", pattern: 'eel_like'}\n",
      "q.yaml");
  EXPECT_EQ(s.name, "quoted");
  EXPECT_TRUE(s.robot.inertia.empty());
  EXPECT_EQ(s.gait.get<SinusoidGait>().scaling, SinusoidGait::Scaling::kEelLike);
  EXPECT_THROW(parseScenario("gait: {alpha: \"0.5\"}\n", "q.yaml"), InputError);
}

// Every section keeps the reader's promise (issue 9): duplicate keys are
// refused in the terrain, water and actuator sections as in the core ones.
TEST(Scenario, DuplicateKeysAreRefusedInEverySection) {
  for (const char* yaml :
       {"robot: {plane: vertical}\nenvironment: {ground: {model: none}, terrain: {contact: {k: 1000, k: -5}}}\n",
        "environment: {ground: {model: none}, water: {c_t: 0.2, c_t: 0.3}}\n",
        "robot: {actuators: {type: series_elastic, gear: 100, gear: 10}}\n"}) {
    try {
      parseScenario(yaml, "dup.yaml");
      ADD_FAILURE() << yaml << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace snakesim
