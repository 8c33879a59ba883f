// A Data of another System is refused at every entry with the array and
// both sizes (issue 18 item 4): the case, two systems that differ only
// in the ground model (coulomb: no force-law states; coulomb_static: its
// stick states), in both directions. And Data's stage (item 3): the copy of
// the state its outputs were made for.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {
namespace {

Scenario groundScenario(const std::string& model) {
  return parseScenario("robot: {links: 8}\nenvironment: {ground: {model: " + model + "}}\nrun: {duration: 0.01}\n",
                       "data_of_another_system_test");
}

// The message of the std::invalid_argument f throws ("" when it throws none).
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class DataOfAnotherSystem : public ::testing::TestWithParam<bool> {};

TEST_P(DataOfAnotherSystem, IsRefusedWithTheArrayAndBothSizes) {
  const Scenario coulomb = groundScenario("coulomb"), stat = groundScenario("coulomb_static");
  const auto a = buildSystem(coulomb), b = buildSystem(stat);
  ASSERT_EQ(a->model().nv, b->model().nv);
  ASSERT_EQ(a->model().na, 0);
  ASSERT_GT(b->model().na, 0);
  // GetParam(): coulomb's Data to the coulomb_static System, else the reverse
  const System& owner = GetParam() ? *a : *b;
  const System& user = GetParam() ? *b : *a;
  const Scenario& user_sc = GetParam() ? stat : coulomb;
  Data d = owner.makeData();
  owner.setInitialState(d, 0.0, Vec3::Zero(), true, false);
  const Eigen::VectorXd q0 = d.q;
  const std::string sizes = "act has " + std::to_string(owner.model().na) + " entries, the model needs " +
                            std::to_string(user.model().na) + " (na)";
  const std::string expected = "Data does not belong to this System: " + sizes;
  EXPECT_EQ(refusal([&] { user.check(d); }), expected);
  EXPECT_EQ(refusal([&] { user.setInitialState(d, 0.0, Vec3::Zero(), true, false); }), expected);
  EXPECT_EQ(refusal([&] { simulate(user, d, user_sc.integrator, user_sc.run); }), expected);
  EXPECT_EQ(refusal([&] { runScenario(user_sc, user, d); }), expected);
  EXPECT_EQ(refusal([&] { check(user.model(), d); }), "Data does not fit the model: " + sizes);
#ifndef NDEBUG
  // the hot path asserts in debug builds only
  EXPECT_EQ(refusal([&] { user.forward(d); }), expected);
  EXPECT_EQ(refusal([&] { user.acceptStep(d); }), expected);
#endif
  EXPECT_EQ(d.q, q0);  // nothing was written
  // its own System takes it
  EXPECT_EQ(refusal([&] { owner.check(d); }), "");
  EXPECT_TRUE(simulate(owner, d, user_sc.integrator, user_sc.run).completed);
}

INSTANTIATE_TEST_SUITE_P(BothDirections, DataOfAnotherSystem, ::testing::Bool());

TEST(DataCheck, NamesEveryModelSizedArray) {
  const auto sys = buildSystem(groundScenario("coulomb_static"));
  const Model& m = sys->model();
  ASSERT_GT(m.nmemory + m.na, 0);
  const Data good = sys->makeData();
  EXPECT_EQ(dataMismatch(m, good), "");
  // one array at a time, each of the wrong size, is named with both sizes
  struct Case {
    const char* want;
    void (*spoil)(Data&);
  };
  const Case cases[] = {
      {"q has", [](Data& d) { d.q.resize(d.q.size() + 1); }},
      {"qacc has", [](Data& d) { d.qacc.resize(1); }},
      {"qfrc_passive has", [](Data& d) { d.qfrc_passive.resize(1); }},
      {"tau_hybrid has", [](Data& d) { d.tau_hybrid.resize(1); }},
      {"X_parent has", [](Data& d) { d.X_parent.pop_back(); }},
      {"IA has", [](Data& d) { d.IA.pop_back(); }},
      {"prescribed has", [](Data& d) { d.prescribed.push_back(0); }},
      {"D_inv has", [](Data& d) { d.D_inv.resize(2); }},
      {"ref_ctl.tau has", [](Data& d) { d.ref_ctl.tau.resize(0); }},
      {"M is 2 x 2", [](Data& d) { d.M.resize(2, 2); }},
      {"act has", [](Data& d) { d.act.resize(d.act.size() + 1); }},
      {"act_dot has", [](Data& d) { d.act_dot.resize(d.act_dot.size() + 1); }},
      {"memory has", [](Data& d) { d.memory.resize(d.memory.size() + 1); }},
      {"stage.q has", [](Data& d) { d.stage.q.resize(0); }},
  };
  for (const Case& c : cases) {
    Data d = good;
    c.spoil(d);
    const std::string why = dataMismatch(m, d);
    EXPECT_EQ(why.rfind(c.want, 0), 0u) << c.want << " / " << why;
    EXPECT_NE(why.find("the model needs"), std::string::npos) << why;
  }
  // the dynamics' check leaves the force elements' states out (elements used on their own)
  Data d = good;
  d.act.resize(d.act.size() + 1);
  EXPECT_EQ(dataMismatch(m, d, false), "");
  EXPECT_NO_THROW(checkDynamics(m, d));
  EXPECT_THROW(check(m, d), std::invalid_argument);
}

TEST(DataStage, IsCurrentUntilAnyPartOfTheStateIsWritten) {
  const Scenario sc = parseScenario("robot: {links: 5}\nrun: {duration: 0.01}\n", "data_of_another_system_test");
  const auto sys = buildSystem(sc);
  Data d = initialData(sc, *sys);
  EXPECT_FALSE(stageCurrent(d));  // never made current
  EXPECT_TRUE(prepareState(*sys, d));
  EXPECT_TRUE(stageCurrent(d));
  EXPECT_FALSE(prepareState(*sys, d));  // nothing written since: nothing recomputed
  const Eigen::VectorXd qacc = d.qacc;
  // every part of the state counts, bit for bit
  for (int part = 0; part < 4; ++part) {
    Data e = d;
    if (part == 0) e.time = std::nextafter(e.time, 1.0);
    if (part == 1) e.q[4] += 1e-3;
    if (part == 2) e.v[3] = -e.v[3] - 1e-12;
    if (part == 3) e.stage.valid = false;
    EXPECT_FALSE(stageCurrent(e)) << part;
    EXPECT_TRUE(prepareState(*sys, e)) << part;
    EXPECT_TRUE(stageCurrent(e)) << part;
  }
  // a changed joint angle changes the accelerations prepareState makes
  Data e = d;
  e.q[4] += 0.1;
  prepareState(*sys, e);
  EXPECT_NE(e.qacc, qacc);
  // and prepareState is exactly simulate()'s start: forward, then the accepted state
  Data f = d;
  f.q[4] += 0.1;
  sys->forward(f);
  sys->acceptStep(f);
  EXPECT_EQ(f.qacc, e.qacc);
}

}  // namespace
}  // namespace snakesim
