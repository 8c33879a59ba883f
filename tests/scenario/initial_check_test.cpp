// checkInitialState (src/scenario/initial_check.cpp, issue 18 item 5): a run
// that starts inside the terrain, or with two non-adjacent links crossing,
// is refused with one line naming the link, the face, the depth and the keys
// that place them; every experiment file passes, at both of the ledger's
// link lengths for paper 000's stair (the stair 5 cm ahead of the head).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "snakesim/scenario/scenario.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

const fs::path kExperiments = fs::path(SNAKESIM_SOURCE_DIR) / "experiments";
const std::string kStair = (kExperiments / "paper000_stair.yaml").string();

std::vector<Override> overridesOf(const std::vector<std::string>& sets) {
  std::vector<Override> ovs;
  for (const auto& s : sets) ovs.push_back(parseOverride(s));
  return ovs;
}

// The InputError of building and placing the scenario `load` reads, or "" when it is accepted.
std::string refusalOf(const std::function<Scenario()>& load, InputError* out) {
  try {
    const Scenario sc = load();
    const auto system = buildSystem(sc);
    (void)initialData(sc, *system);
  } catch (const InputError& e) {
    if (out) *out = e;
    return e.what();
  }
  return "";
}

// The same for the file `file` with `sets`.
std::string refusal(const std::string& file, const std::vector<std::string>& sets, InputError* out = nullptr) {
  return refusalOf([&] { return loadScenario(file, overridesOf(sets)); }, out);
}

// A 4-link robot in the vertical plane over flat ground, with a stair block.
const char* kBlock = R"(name: block
robot: {links: 4, link_length: 0.1, plane: vertical}
initial: {joints: straight}
environment:
  ground: {model: none}
  terrain:
    stair: {x0: 0.25, height: 0.06, width: 0.11}
run: {duration: 0.01}
)";

std::string blockRefusal(const std::vector<std::string>& sets, InputError* out = nullptr) {
  return refusalOf([&] { return parseScenario(kBlock, "block.yaml", overridesOf(sets)); }, out);
}

TEST(InitialCheck, EveryExperimentFileStartsClear) {
  int files = 0;
  for (const auto& f : fs::directory_iterator(kExperiments)) {
    if (f.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_EQ(refusal(f.path().string(), {}), "") << f.path();
  }
  EXPECT_GE(files, 10);
}

TEST(InitialCheck, StairAtTheLedgersPositionsForBothLinkLengthsStartsClear) {
  // experiments/ledger.py stairX0: 6 links, the front face 5 cm ahead of the head tip, spread +-2 cm
  for (double L : {0.07, 0.14})
    for (double d : {-0.02, 0.0, 0.02}) {
      const double x0 = 6 * L + 0.05 + d;
      EXPECT_EQ(refusal(kStair, {fmt::format("robot.link_length={}", L), fmt::format("environment.terrain.stair.x0={}", x0)}), "")
          << "L " << L << " x0 " << x0;
    }
}

TEST(InitialCheck, LongLinksUnderTheStairAreRefusedNamingLinkFaceDepthAndKeys) {
  // the issue's case: 0.14 m links put the head tip at 0.84 m, the stair's front face is at 0.47 m
  InputError e("", 0, "", "");
  const std::string why = refusal(kStair, {"robot.link_length=0.14"}, &e);
  ASSERT_NE(why, "");
  EXPECT_NE(why.find("link 4"), std::string::npos) << why;  // links 4-6 lie on the block's line: 4 is the first in
  // 55 mm deep at x = 0.525 m, midway between the corners where the block meets the ground (0.47, 0.58 m)
  EXPECT_NE(why.find("starts 55 mm inside the stair"), std::string::npos) << why;
  EXPECT_NE(why.find("from the nearest free surface, the corner at (0."), std::string::npos) << why;
  EXPECT_NE(why.find("initial.pose"), std::string::npos) << why;
  EXPECT_NE(why.find("environment.terrain.stair"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  // the --set that moved the robot is the key blamed
  EXPECT_EQ(e.file(), "--set");
  EXPECT_EQ(e.key(), "robot.link_length");
}

TEST(InitialCheck, DepthIsTheDeepestPointAlongTheLinks) {
  // from x = 0.2 at y = 0.03, links 1 and 2 run through the block (0.25..0.36 m, 0.06 m high) 30 mm
  // under its top, which is their nearest face at x in [0.28, 0.33]; link 1 is named first
  InputError e("", 0, "", "");
  const std::string why = blockRefusal({"initial.pose=[0.2, 0.03, 0.0]"}, &e);
  ASSERT_NE(why, "");
  EXPECT_NE(why.find("link 1 (and 1 more) starts 30 mm inside the stair"), std::string::npos) << why;
  EXPECT_NE(why.find("the top at y = 0.06 m"), std::string::npos) << why;
  EXPECT_EQ(e.key(), "initial.pose");
}

TEST(InitialCheck, ToleranceIsAKeyAndIsHonoured) {
  // 0.5 mm inside the flat ground: accepted at the default 1 mm, refused at 0.1 mm
  const std::string below = "initial.pose=[-1.0, -0.0005, 0.0]";
  const std::vector<std::string> ground = {"environment.terrain.ground=flat"};
  std::vector<std::string> sets = ground;
  sets.push_back(below);
  EXPECT_EQ(blockRefusal(sets), "");
  sets.push_back("environment.terrain.max_initial_depth=1.0e-4");
  const std::string why = blockRefusal(sets);
  EXPECT_NE(why.find("0.5 mm inside the ground"), std::string::npos) << why;
  EXPECT_NE(why.find("the top at y = 0 m"), std::string::npos) << why;
}

TEST(InitialCheck, ABuriedStartIsRefused) {
  // 5 cm below the ground (the issue's second case) and inside a 2 m block
  EXPECT_NE(refusal(kStair, {"initial.pose=[0.0, -0.05, 0.0]"}).find("50 mm inside the ground"), std::string::npos);
  const std::string why =
      refusal(kStair, {"environment.terrain.polygons=[[[-1, -1], [1, -1], [1, 2], [-1, 2], [-1, -1]]]"});
  EXPECT_NE(why.find("polygon 1 of environment.terrain.polygons"), std::string::npos) << why;
}

TEST(InitialCheck, ContactRadiusCountsAsDepth) {
  // the centre line on the ground with a 10 mm capsule is 10 mm in; lifted by the radius it is clear
  const std::vector<std::string> ex = {"environment.terrain.contact.mode=exact", "environment.terrain.contact.radius=0.01"};
  std::vector<std::string> on = ex;
  on.push_back("initial.pose=[0.0, 0.0, 0.0]");
  EXPECT_NE(refusal(kStair, on).find("starts 10 mm inside the ground"), std::string::npos) << refusal(kStair, on);
  std::vector<std::string> lifted = ex;
  lifted.push_back("initial.pose=[0.0, 0.01, 0.0]");
  EXPECT_EQ(refusal(kStair, lifted), "");
}

TEST(InitialCheck, CrossingLinksAreRefused) {
  // 5 links of 0.1 m folded by 1.8 rad at every joint: link 4 crosses link 1
  const Scenario sc = parseScenario("name: fold\nrobot: {links: 5, link_length: 0.1}\nrun: {duration: 0.01}\n", "fold.yaml");
  const auto system = buildSystem(sc);
  Data d = initialData(sc, *system);
  const int base = system->model().nv - (sc.robot.links - 1);  // joints follow the floating base
  for (int j = 0; j < sc.robot.links - 1; ++j) d.q[base + j] = 1.8;
  InputError e("", 0, "", "");
  std::string why;
  try {
    checkInitialState(sc, *system, d);
  } catch (const InputError& err) {
    why = err.what();
    e = err;
  }
  EXPECT_NE(why.find("links 1 and 4 cross"), std::string::npos) << why;
  EXPECT_EQ(e.key(), "initial.joints");
  // folded by 1.2 rad the body stays open
  for (int j = 0; j < sc.robot.links - 1; ++j) d.q[base + j] = 1.2;
  EXPECT_NO_THROW(checkInitialState(sc, *system, d));
}

}  // namespace
}  // namespace snakesim
