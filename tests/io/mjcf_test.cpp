// MJCF export (io/mjcf.hpp) checked by MuJoCo 2.2.2 itself: every
// experiment's export loads with mj_loadXML; MuJoCo's mass matrix (mj_fullM)
// equals snakesim's CRBA at random configurations; free motion in vacuum
// from the same state agrees over 1 s of RK4 on both sides; the CLI command
// reports what MuJoCo cannot express and refuses an unwritable path; the
// example of docs/mjcf.md is the file that ctest runs.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "snakesim/actuators/series_elastic.hpp"
#include "snakesim/dynamics/crba.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/environment/ground.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/io/mjcf.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "test_util.hpp"

namespace snakesim {
namespace {

namespace fs = std::filesystem;

// mj_fullM against crba, relative to the largest entry of M
constexpr double kMassMatrixRelTol = 1e-12;
constexpr int kRandomConfigurations = 20;
// free motion in vacuum: both sides RK4 at the same step for 1 s
constexpr double kFreeMotionDuration = 1.0;   // s
constexpr double kFreeMotionStep = 1e-3;      // s
constexpr double kFreeMotionTol = 1e-9;       // m, rad, m/s, rad/s (snakesim's coordinates)
constexpr double kInitialRateSpread = 0.5;    // rad/s (or m/s) added to the scenario's initial rates
// the free motion must move the joints at least this much (rad), so the comparison can fail
constexpr double kMinJointMotion = 1e-2;
// a short passive run of every export in MuJoCo (s)
constexpr double kShortRun = 0.1;
// sliding on the floor: settling time at rest (s), initial speed (m/s), sliding
// time (s), and the tolerance on the end speed (m/s): 10 % of what mu_t g
// takes off along the links in that time
constexpr double kSettleTime = 0.2;
constexpr double kSlideSpeed = 0.1;
constexpr double kSlideTime = 0.2;
constexpr double kSlideTol = 2e-3;
// keyframe values are written as shortest round-trip text
constexpr double kKeyframeTol = 0.0;

std::vector<fs::path> experimentFiles() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(SNAKESIM_SOURCE_DIR) / "experiments"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

fs::path scratch() {
  const fs::path dir = fs::path(SNAKESIM_TEST_TMP) / "mjcf_test";
  fs::create_directories(dir);
  return dir;
}

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

// Loads a file with mj_loadXML; fails the test with MuJoCo's message.
MjModelPtr loadXml(const fs::path& path) {
  char error[1000] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  EXPECT_NE(m, nullptr) << path << ": " << error;
  return m;
}

// One experiment: the scenario, its export on disk and loaded in MuJoCo,
// and the index maps between the two.
struct Exported {
  Scenario sc;
  std::unique_ptr<System> system;
  MjcfExport ex;
  MjModelPtr m;
  std::vector<int> qadr, dadr;  // (nv) MuJoCo qpos / dof address of each snakesim dof
  int z_dof = -1;               // MuJoCo dof of base_z, or -1

  explicit Exported(const fs::path& file) : sc(loadScenario(file.string())) {
    system = buildSystem(sc);
    ex = exportMjcf(sc);
    const fs::path xml = scratch() / (sc.name + ".xml");
    saveMjcf(ex, xml.string());
    m = loadXml(xml);
    if (!m) return;
    for (const auto& name : ex.joint_name) {
      const int j = mj_name2id(m.get(), mjOBJ_JOINT, name.c_str());
      EXPECT_GE(j, 0) << sc.name << ": no joint " << name;
      qadr.push_back(j < 0 ? 0 : m->jnt_qposadr[j]);
      dadr.push_back(j < 0 ? 0 : m->jnt_dofadr[j]);
    }
    if (!ex.normal_slide.empty()) z_dof = m->jnt_dofadr[mj_name2id(m.get(), mjOBJ_JOINT, ex.normal_slide.c_str())];
  }
  void setState(mjData* d, const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
    mj_resetData(m.get(), d);
    for (int k = 0; k < static_cast<int>(qadr.size()); ++k) {
      d->qpos[qadr[k]] = ex.qpos_scale[k] * q[k];
      d->qvel[dadr[k]] = ex.qpos_scale[k] * v[k];
    }
  }
};

// The robot without its environment: the system's model less the inertia
// the environment added (MuJoCo's mass matrix holds the rigid bodies).
Model rigidModel(const System& system) {
  Model model = system.model();
  for (auto& I : model.inertia_added) I.setZero();
  return model;
}

bool contains(const std::vector<std::string>& items, const std::string& word) {
  return std::any_of(items.begin(), items.end(), [&](const std::string& s) { return s.find(word) != std::string::npos; });
}

TEST(MjcfExport, EveryExperimentLoadsInMujocoWithItsKeyframeAndTheUnsupportedListed) {
  const auto files = experimentFiles();
  ASSERT_GE(files.size(), 12u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const Exported e(file);
    ASSERT_TRUE(e.m);
    const Model& model = e.system->model();
    EXPECT_EQ(e.m->nv, model.nv + (e.z_dof >= 0 ? 1 : 0));
    EXPECT_EQ(e.m->nu, model.njoint());
    EXPECT_EQ(e.m->nbody, model.nbody);  // world and plane for snakesim's two virtual bodies
    // the keyframe is the scenario's initial state
    ASSERT_EQ(e.m->nkey, 1);
    const Data d0 = initialData(e.sc, *e.system);
    MjDataPtr d(mj_makeData(e.m.get()));
    mj_resetDataKeyframe(e.m.get(), d.get(), 0);
    for (int k = 0; k < model.nv; ++k) {
      EXPECT_NEAR(d->qpos[e.qadr[k]], e.ex.qpos_scale[k] * d0.q[k], kKeyframeTol) << e.ex.joint_name[k];
      EXPECT_NEAR(d->qvel[e.dadr[k]], e.ex.qpos_scale[k] * d0.v[k], kKeyframeTol) << e.ex.joint_name[k];
    }
    // every unsupported feature is named at the top of the file
    const std::string head = e.ex.xml.substr(0, e.ex.xml.find("<compiler"));
    for (const auto& u : e.ex.unsupported) EXPECT_NE(head.find(u), std::string::npos) << u;
    EXPECT_TRUE(contains(e.ex.unsupported, "controller")) << "the controller is never in the file";
  }
}

TEST(MjcfExport, EveryExportRunsInMujocoFromItsKeyframe) {
  for (const auto& file : experimentFiles()) {
    SCOPED_TRACE(file.string());
    const Exported e(file);
    ASSERT_TRUE(e.m);
    MjDataPtr d(mj_makeData(e.m.get()));
    mj_resetDataKeyframe(e.m.get(), d.get(), 0);
    const long steps = std::lround(kShortRun / e.m->opt.timestep);
    for (long s = 0; s < steps; ++s) mj_step(e.m.get(), d.get());
    for (int k = 0; k < e.m->nq; ++k) EXPECT_TRUE(std::isfinite(d->qpos[k])) << k;
    for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d->warning[w].number, 0) << "MuJoCo warning " << w;
  }
}

// Ground friction keeps its anisotropy in MuJoCo: a straight snake sliding
// along its axis decelerates by mu_t g, sliding across it by mu_n g.
TEST(MjcfExport, FloorPairsCarryTangentialAndNormalCoulombCoefficients) {
  const Scenario sc = loadScenario((fs::path(SNAKESIM_SOURCE_DIR) / "experiments" / "demo_serpentine_002.yaml").string());
  const auto system = buildSystem(sc);
  const auto* ground = dynamic_cast<const GroundFriction*>(system->elements().at(0).get());
  ASSERT_NE(ground, nullptr);
  const CoulombFriction mu = std::get<CoulombFriction>(ground->law());
  const Exported e(fs::path(SNAKESIM_SOURCE_DIR) / "experiments" / "demo_serpentine_002.yaml");
  ASSERT_TRUE(e.m);
  const Model& model = system->model();
  for (int axis = 0; axis < 2; ++axis) {
    SCOPED_TRACE(axis == 0 ? "along the links" : "across the links");
    MjDataPtr d(mj_makeData(e.m.get()));
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv), v = Eigen::VectorXd::Zero(model.nv);
    e.setState(d.get(), q, v);
    // settle on the floor at rest first, so that the contacts carry the weight
    for (long s = 0; s < std::lround(kSettleTime / e.m->opt.timestep); ++s) mj_step(e.m.get(), d.get());
    d->qvel[e.dadr[axis]] = kSlideSpeed;  // base_x is along the straight snake, base_y across it
    for (long s = 0; s < std::lround(kSlideTime / e.m->opt.timestep); ++s) mj_step(e.m.get(), d.get());
    const double v_end = d->qvel[e.dadr[axis]];
    const double decel = (axis == 0 ? mu.mu_t : mu.mu_n) * model.g;
    const double expected = std::max(0.0, kSlideSpeed - decel * kSlideTime);
    EXPECT_NEAR(v_end, expected, kSlideTol);
    std::printf("  sliding %s: %.4f m/s after %.2f s (expected %.4f from mu g = %.4f m/s^2)\n",
                axis == 0 ? "along " : "across", v_end, kSlideTime, expected, decel);
  }
}

TEST(MjcfExport, WhatMujocoCannotExpressIsNamedPerEnvironment) {
  const fs::path dir = fs::path(SNAKESIM_SOURCE_DIR) / "experiments";
  const auto list = [&](const char* name) { return exportMjcf(loadScenario((dir / name).string())).unsupported; };
  EXPECT_TRUE(contains(list("paper002_viscous.yaml"), "viscous ground friction (paper 002 eq 16"));
  EXPECT_TRUE(contains(list("paper002_coulomb.yaml"), "per-axis saturation of paper 002 eq 15"));
  EXPECT_TRUE(contains(list("paper004_case1.yaml"), "paper 004 eq 4"));
  const auto water = list("paper001_complex.yaml");
  EXPECT_TRUE(contains(water, "paper 001's fluid law"));
  EXPECT_TRUE(contains(water, "added mass mu_n"));
  EXPECT_TRUE(contains(water, "integrator dormand_prince"));
  EXPECT_TRUE(contains(list("paper001_control_oriented.yaml"), "model: control_oriented"));
  const auto stair = list("paper000_stair.yaml");
  EXPECT_TRUE(contains(stair, "paper 000 eqs 29-30"));
  EXPECT_TRUE(contains(stair, "2N+1 points themselves"));
  // water: MuJoCo's fluid model is on, and the file says it is not paper 001's law
  const std::string xml = exportMjcf(loadScenario((dir / "paper001_complex.yaml").string())).xml;
  EXPECT_NE(xml.find("density=\"1000\""), std::string::npos);
  EXPECT_NE(xml.find("NOT paper 001's law"), std::string::npos);
  // the stair's ground and block are boxes (both polygons are rectangles)
  const std::string stair_xml = exportMjcf(loadScenario((dir / "paper000_stair.yaml").string())).xml;
  EXPECT_NE(stair_xml.find("name=\"terrain1\" type=\"box\""), std::string::npos);
}

TEST(MjcfExport, NonRectangularTerrainIsListedNotDropped) {
  Scenario sc = loadScenario((fs::path(SNAKESIM_SOURCE_DIR) / "experiments" / "paper000_flat.yaml").string(),
                             {parseOverride("environment.terrain.polygons=[[[0.3,0],[0.5,0],[0.4,0.05],[0.3,0]]]")});
  const MjcfExport ex = exportMjcf(sc);
  EXPECT_TRUE(contains(ex.unsupported, "terrain polygon 1 (3 vertices) is not a rectangle"));
  EXPECT_EQ(ex.xml.find("name=\"terrain1\""), std::string::npos);
  EXPECT_NE(ex.xml.find("name=\"terrain0\""), std::string::npos);
}

TEST(MjcfExport, MujocoMassMatrixEqualsCrbaAtRandomConfigurations) {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const auto& file : experimentFiles()) {
    SCOPED_TRACE(file.string());
    const Exported e(file);
    ASSERT_TRUE(e.m);
    const Model model = rigidModel(*e.system);
    Data data(model);
    MjDataPtr d(mj_makeData(e.m.get()));
    const int nv_mj = e.m->nv;
    std::vector<mjtNum> M_mj(static_cast<size_t>(nv_mj) * nv_mj);
    double worst = 0.0;
    for (int trial = 0; trial < kRandomConfigurations; ++trial) {
      for (int k = 0; k < model.nv; ++k) data.q[k] = u(rng);
      data.v.setZero();
      forwardKinematics(model, data);
      crba(model, data);
      e.setState(d.get(), data.q, data.v);
      if (e.z_dof >= 0) d->qpos[e.m->jnt_qposadr[mj_name2id(e.m.get(), mjOBJ_JOINT, "base_z")]] = u(rng);
      mj_forward(e.m.get(), d.get());
      mj_fullM(e.m.get(), M_mj.data(), d->qM);
      const double scale = data.M.cwiseAbs().maxCoeff();
      double err = 0.0;
      // M_snakesim = S^T M_mujoco S with S = diag(qpos_scale) (MuJoCo's rotor angle = gear * beta)
      for (int a = 0; a < model.nv; ++a)
        for (int b = 0; b < model.nv; ++b) {
          const double mj = e.ex.qpos_scale[a] * e.ex.qpos_scale[b] * M_mj[e.dadr[a] * nv_mj + e.dadr[b]];
          err = std::max(err, std::abs(mj - data.M(a, b)));
        }
      EXPECT_LE(err, kMassMatrixRelTol * scale) << "trial " << trial;
      worst = std::max(worst, err / scale);
      // the vertical slide carries the whole mass and couples to nothing in the plane
      if (e.z_dof >= 0) {
        EXPECT_NEAR(M_mj[e.z_dof * nv_mj + e.z_dof], model.totalMass(), kMassMatrixRelTol * scale);
        for (int a = 0; a < model.nv; ++a) EXPECT_NEAR(M_mj[e.z_dof * nv_mj + e.dadr[a]], 0.0, kMassMatrixRelTol * scale);
      }
    }
    std::printf("  %-28s nv %2d: max |S^T M_mj S - M_crba| / max |M| = %.2e\n", e.sc.name.c_str(), model.nv, worst);
  }
}

TEST(MjcfExport, FreeMotionInVacuumAgreesWithMujocoOverOneSecondOfRk4) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-kInitialRateSpread, kInitialRateSpread);
  for (const auto& file : experimentFiles()) {
    SCOPED_TRACE(file.string());
    const Exported e(file);
    ASSERT_TRUE(e.m);
    // snakesim in vacuum: the rigid robot with its series elastic springs, no torques
    std::vector<std::unique_ptr<ForceElement>> springs;
    for (const auto& el : e.system->elements())
      if (const auto* s = dynamic_cast<const SeriesElasticSpring*>(el.get())) {
        std::vector<double> K, c;
        for (int j = 0; j < e.system->model().njoint(); ++j) K.push_back(s->stiffness(j)), c.push_back(s->damping(j));
        springs.push_back(std::make_unique<SeriesElasticSpring>(K, c));
      }
    const OpenLoopControl open_loop;
    const System vacuum(rigidModel(*e.system), std::move(springs), NoGait{}, open_loop);
    // the scenario's initial state, with random rates added so that everything moves
    const Data d0 = initialData(e.sc, *e.system);
    Data data = vacuum.makeData();
    data.q = d0.q;
    data.v = d0.v;
    for (int k = 0; k < data.v.size(); ++k) data.v[k] += u(rng);
    // MuJoCo in vacuum: no contact, no fluid, zero ctrl, RK4 at the same step
    e.m->opt.timestep = kFreeMotionStep;
    e.m->opt.integrator = mjINT_RK4;
    e.m->opt.disableflags |= mjDSBL_CONTACT;
    e.m->opt.density = 0.0;
    e.m->opt.viscosity = 0.0;
    for (int k = 0; k < 3; ++k) e.m->opt.wind[k] = 0.0;
    MjDataPtr d(mj_makeData(e.m.get()));
    e.setState(d.get(), data.q, data.v);
    const Eigen::VectorXd q_start = data.q;

    IntegratorParams ip;
    ip.type = IntegratorParams::Type::kRK4;
    ip.dt = kFreeMotionStep;
    auto rk4 = makeIntegrator(ip, vacuum);
    const long steps = std::lround(kFreeMotionDuration / kFreeMotionStep);
    vacuum.forward(data);
    for (long s = 0; s < steps; ++s) {
      rk4->step(vacuum, data, kFreeMotionStep);
      mj_step(e.m.get(), d.get());
    }
    double err = 0.0, motion = 0.0;
    for (int k = 0; k < vacuum.model().nv; ++k) {
      err = std::max(err, std::abs(d->qpos[e.qadr[k]] / e.ex.qpos_scale[k] - data.q[k]));
      err = std::max(err, std::abs(d->qvel[e.dadr[k]] / e.ex.qpos_scale[k] - data.v[k]));
    }
    for (int j = 0; j < vacuum.model().njoint(); ++j) {
      const int k = vacuum.model().joint_dof[j];
      motion = std::max(motion, std::abs(data.q[k] - q_start[k]));
    }
    EXPECT_LE(err, kFreeMotionTol);
    EXPECT_GE(motion, kMinJointMotion);
    std::printf("  %-28s after %.0f s: max state difference %.2e (joints moved up to %.3f rad)\n", e.sc.name.c_str(),
                kFreeMotionDuration, err, motion);
    EXPECT_NEAR(d->time, kFreeMotionDuration, kFreeMotionStep * 1e-6);
  }
}

// ---- the CLI ------------------------------------------------------------------------

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int code = -1;
  std::string out, err;
};

CliResult runCli(const std::string& args) {
  // one pair of files per test: ctest runs the tests of this file in parallel
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = scratch();
  const std::string stem = fmt::format("cli_{}.{}", info->test_suite_name(), info->name());
  const fs::path out = dir / (stem + ".stdout"), err = dir / (stem + ".stderr");
  const std::string cmd = fmt::format("'{}' {} > '{}' 2> '{}' < /dev/null", SNAKESIM_BINARY, args, out.string(), err.string());
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

size_t countLines(const std::string& s) { return static_cast<size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST(MjcfCli, ExportWritesTheFileAndNamesTheUnsupportedOnStderr) {
  const fs::path scenario = fs::path(SNAKESIM_SOURCE_DIR) / "experiments" / "paper002_viscous.yaml";
  const fs::path xml = scratch() / "cli_viscous.xml";
  fs::remove(xml);
  const CliResult r = runCli(fmt::format("export mjcf '{}' -o '{}' --set robot.links=5", scenario.string(), xml.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const MjcfExport ex = exportMjcf(loadScenario(scenario.string(), {parseOverride("robot.links=5")}));
  EXPECT_EQ(slurp(xml), ex.xml);
  EXPECT_EQ(countLines(r.err), ex.unsupported.size());
  EXPECT_NE(r.err.find("snakesim: not in the MJCF: viscous ground friction"), std::string::npos);
  const MjModelPtr m = loadXml(xml);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nu, 4);
}

TEST(MjcfCli, UnwritableOutputIsOneLineAndExit2) {
  const fs::path scenario = fs::path(SNAKESIM_SOURCE_DIR) / "experiments" / "demo_serpentine_002.yaml";
  const fs::path xml = scratch() / "no_such_folder" / "robot.xml";
  const CliResult r = runCli(fmt::format("export mjcf '{}' -o '{}'", scenario.string(), xml.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(countLines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("snakesim: error: -o: cannot write '", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(xml));
}

TEST(MjcfCli, BadScenarioInputIsExit2AndWritesNothing) {
  const fs::path scenario = fs::path(SNAKESIM_SOURCE_DIR) / "experiments" / "demo_serpentine_002.yaml";
  const fs::path xml = scratch() / "bad_input.xml";
  fs::remove(xml);
  const CliResult r = runCli(fmt::format("export mjcf '{}' -o '{}' --set robot.links=-3", scenario.string(), xml.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(countLines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("robot.links"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(xml));
}

// docs/mjcf.md shows examples/mjcf/mjcf_example.cpp verbatim; ctest builds and runs that file.
TEST(MjcfDocs, TheDocExampleIsTheFileThatCtestRuns) {
  const std::string doc = slurp(fs::path(SNAKESIM_SOURCE_DIR) / "docs" / "mjcf.md");
  const std::string example = slurp(fs::path(SNAKESIM_SOURCE_DIR) / "examples" / "mjcf" / "mjcf_example.cpp");
  ASSERT_FALSE(example.empty());
  EXPECT_NE(doc.find("```cpp\n" + example + "```"), std::string::npos);
}

}  // namespace
}  // namespace snakesim
