// Adding a component is one file plus one registration line: a force law
// and a controller defined and registered here, in the test, run through a
// scenario file with the same checks as the built-in ones.
#include "snakesim/schema/registry.hpp"

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "snakesim/control/controller.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {
namespace {

// ---- a test-only force law: linear drag -b v at each link's CoM ----------------
struct TestDrag {
  static constexpr const char* kTag = "test_drag";
  double b = 0.5;  // N s/m
};
void describe(Archive& a, TestDrag& p) {
  a.number("b", p.b, Bound::kPositive, {"N s/m", "drag per link", "test only"});
}
class TestDragElement final : public ForceElement {
 public:
  explicit TestDragElement(const TestDrag& p) : p_(p) {}
  std::string name() const override { return "test_drag"; }
  void apply(const Model& m, Data& d, int) const override {
    for (int i = 0; i < m.nlink; ++i) {
      const int b = m.link_body[i];
      d.f_ext[b] += wrenchAtOrigin(m.com[b], -p_.b * comVelocityBody(m, d, b));
    }
  }

 private:
  TestDrag p_;
};

// ---- a test-only controller: joints held at zero by a passive PD ----------------
struct TestHold {
  static constexpr const char* kTag = "test_hold";
  double k = 2.0;  // N m/rad
};
void describe(Archive& a, TestHold& p) {
  a.number("k", p.k, Bound::kNonNegative, {"N m/rad", "stiffness towards phi = 0", "test only"});
}
class TestHoldController final : public Controller {
 public:
  TestHoldController(const TestHold& p, const ControlSetup&) : p_(p) {}
  std::string type() const override { return TestHold::kTag; }
  bool apply(const Model& m, Data& d, int) const override {
    for (int d_ : m.joint_dof) d.qfrc_actuator[d_] = -p_.k * d.q[d_] - 0.2 * p_.k * d.v[d_];
    return false;
  }

 private:
  TestHold p_;
};

// the registration lines
void registerTestComponents() {
  static const bool once = [] {
    GroundEntry g;
    g.tag = TestDrag::kTag;
    g.meaning = "test-only linear drag";
    describeWith<TestDrag>(g);
    g.build = [](const std::any& p) -> std::unique_ptr<ForceElement> {
      return std::make_unique<TestDragElement>(std::any_cast<const TestDrag&>(p));
    };
    groundRegistry().add(std::move(g));
    controllerRegistry().add(makeControllerEntry<TestHold, TestHoldController>(
        "test-only passive hold", [](const ControlUse&) { return std::string(); }));
    return true;
  }();
  (void)once;
}

constexpr const char* kYaml = R"(name: registered
robot: {links: 5}
environment:
  ground: {model: test_drag, b: 0.2}
gait: {type: sinusoid, alpha: 0.4, omega: 2.0, delta: 0.6}
controller: {type: test_hold, k: 0.05}
initial: {joints: reference, base_velocity: zero_momentum}
run: {duration: 3}
output: {rate: 10}
)";

TEST(Registry, ATestForceLawAndControllerRunThroughAScenario) {
  registerTestComponents();
  const Scenario sc = parseScenario(kYaml, "registered.yaml");
  EXPECT_EQ(sc.ground.tag, "test_drag");
  EXPECT_EQ(sc.ground.get<TestDrag>().b, 0.2);
  EXPECT_EQ(sc.controller.get<TestHold>().k, 0.05);
  const auto sys = buildSystem(sc);
  ASSERT_EQ(sys->elements().size(), 1u);
  EXPECT_EQ(sys->elements()[0]->name(), "test_drag");
  EXPECT_EQ(sys->controller().type(), "test_hold");
  Data d = initialData(sc, *sys);
  double phi0 = 0.0;
  for (int dof : sys->model().joint_dof) phi0 = std::max(phi0, std::abs(d.q[dof]));
  ASSERT_GT(phi0, 0.1);  // starts bent, on the gait's reference
  const RunResult r = runScenario(sc, *sys, d);
  ASSERT_TRUE(r.completed) << r.failure;
  // the passive hold straightens the joints; drag and the PD's damper only
  // take energy, so kinetic + hold-spring energy falls row by row
  double phi_end = 0.0;
  for (int dof : sys->model().joint_dof) phi_end = std::max(phi_end, std::abs(d.q[dof]));
  EXPECT_LT(phi_end, 0.2 * phi0);
  const Table& t = r.trajectory;
  auto energy = [&](size_t row) {
    double e = t.at(row, t.column("kinetic_energy_J"));
    for (int j = 1; j <= 4; ++j) e += 0.5 * 0.05 * std::pow(t.at(row, t.column(fmt::format("phi_{}_rad", j))), 2);
    return e;
  };
  ASSERT_GT(t.rows(), 20u);
  for (size_t row = 1; row < t.rows(); ++row) EXPECT_LT(energy(row), energy(row - 1)) << "row " << row;
  // the schema lists the new keys
  bool listed = false;
  for (const auto& k : scenarioKeys()) listed = listed || (k.key == "environment.ground.b" && k.when == "model: test_drag");
  EXPECT_TRUE(listed);
}

TEST(Registry, TheNewComponentsKeysAreCheckedLikeEveryOther) {
  registerTestComponents();
  try {
    parseScenario(std::string(kYaml), "registered.yaml", {parseOverride("environment.ground.b=-1")});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--set: environment.ground.b: must be > 0, got -1 N s/m");
  }
  try {
    parseScenario(std::string(kYaml) + "", "registered.yaml", {parseOverride("controller.kp=3")});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("--set: controller.kp: unknown key of controller type 'test_hold'", 0), 0u) << msg;
    EXPECT_NE(msg.find("expected one of: type, k"), std::string::npos) << msg;
  }
}

TEST(Registry, ATagIsRegisteredOnce) {
  registerTestComponents();
  GroundEntry again;
  again.tag = TestDrag::kTag;
  EXPECT_THROW(groundRegistry().add(again), std::logic_error);
  EXPECT_THROW(gaitRegistry().at("no_such_gait"), std::invalid_argument);
}

}  // namespace
}  // namespace snakesim
