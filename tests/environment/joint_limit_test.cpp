// Joint limits [lo, hi] (environment/joint_limit.hpp) on every joint type:
// a joint pressed past a bound by a steady torque settles at the bound plus
// the stop's static deflection tau / k, each bound its own (asymmetric), the
// stops' energy closes the energy balance, and the same stop holds series
// elastic and pneumatic muscle joints. Each test fails for a limit that never
// engages, or that uses one bound for both sides.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "scenario_util.hpp"
#include "snakesim/scenario/scenario.hpp"
#include "snakesim/sim/run_scenario.hpp"

namespace snakesim {
namespace {

using std::numbers::pi;

// settled joint angle against the static deflection, rad (the deflection here is 8.7e-3 rad)
constexpr double kSettledTol_rad = 1e-3;
// the last part of the run, taken as settled (s)
constexpr double kSettledFrom_s = 3.0;
// the work-energy balance, relative to the work put in (trapezoidal work vs the stop's RK4 state)
constexpr double kEnergyBalanceRelTol = 1e-3;
// a bound of the penetration while the joint hits the stop: the spring energy k x^2 / 2 cannot exceed
// the work of the applied torques, |tau| (travel + x) summed over the joints, with x at most this (rad)
constexpr double kOvershootCap_rad = 0.2;
// muscle joints (stop 20 N m/rad, muscle torques up to about 0.5 N m): a joint held by a stop stays
// within this of its bound, where without the tighter stop it reaches the muscles' +-0.52 rad
constexpr double kMuscleNear_rad = 0.1;

// a torque read back from the trajectory
constexpr double kTorqueRoundOff_Nm = 1e-12;

constexpr double kLo = -0.3, kHi = 0.8;    // rad, the asymmetric range
constexpr double kStiffness = 10.0;        // N m/rad
constexpr double kTauMax = 0.1;            // N m; 3 links: tau_1 = +0.0866, tau_2 = -0.0866 (omega 0)

// Three links, no ground: torque_wave with omega 0 is a steady torque,
// tau_i = tau_max sin(2 pi i / 3), pushing joint 1 to hi and joint 2 to lo.
std::string steadyYaml(const std::string& actuators, const std::string& limit, double duration = 4.0) {
  return "robot: {links: 3, link_length: 0.1, link_mass: 0.1" + limit + actuators + R"(}
environment: {ground: {model: none}}
gait: {type: torque_wave, tau_max: 0.1, omega: 0}
controller: {type: open_loop}
initial: {joints: straight, base_velocity: zero}
run: {duration: )" + std::to_string(duration) + R"(}
output: {rate: 100}
)";
}
const std::string kLimit = ", joint_limit: [-0.3, 0.8], joint_limit_stiffness: 10, joint_limit_damping: 0.05";

RunResult run(const std::string& yaml, const std::vector<Override>& ov = {}) {
  return testutil::runYaml(yaml, "jl.yaml", ov);
}

double colMax(const Table& T, const std::string& c, double from = -1.0) {
  double m = -1e300;
  for (size_t i = 0; i < T.rows(); ++i)
    if (T.at(i, 0) >= from) m = std::max(m, T.at(i, T.column(c)));
  return m;
}
double colMin(const Table& T, const std::string& c, double from = -1.0) {
  double m = 1e300;
  for (size_t i = 0; i < T.rows(); ++i)
    if (T.at(i, 0) >= from) m = std::min(m, T.at(i, T.column(c)));
  return m;
}
double last(const Table& T, const std::string& c) { return T.at(T.rows() - 1, T.column(c)); }

void expectHeldAtBounds(const RunResult& r, double settled_from) {
  const Table& T = r.trajectory;
  const double tau = kTauMax * std::sin(2.0 * pi / 3.0);
  const double delta = tau / kStiffness;  // the static deflection
  // settled: joint 1 at hi + delta, joint 2 at lo - delta (a symmetric stop puts joint 2 at -0.8)
  for (const auto& [col, target] : {std::pair{"phi_1_rad", kHi + delta}, std::pair{"phi_2_rad", kLo - delta}}) {
    EXPECT_NEAR(colMax(T, col, settled_from), target, kSettledTol_rad) << col;
    EXPECT_NEAR(colMin(T, col, settled_from), target, kSettledTol_rad) << col;
  }
  // on the way: never past the bound by more than the energy the torques can put into the stop
  const double work = tau * (kHi + kOvershootCap_rad) + tau * (-kLo + kOvershootCap_rad);
  const double x_max = std::sqrt(2.0 * work / kStiffness);
  ASSERT_LE(x_max, kOvershootCap_rad);
  EXPECT_LE(colMax(T, "phi_1_rad"), kHi + x_max);
  EXPECT_GE(colMin(T, "phi_2_rad"), kLo - x_max);
}

TEST(JointLimitRange, SteadyTorqueSettlesAtEachBoundPlusStaticDeflection) {
  // without the limit the same torques turn the joints far past both bounds
  const RunResult free = run(steadyYaml("", ""));
  EXPECT_GT(colMax(free.trajectory, "phi_1_rad"), kHi + kOvershootCap_rad);
  EXPECT_LT(colMin(free.trajectory, "phi_2_rad"), kLo - kOvershootCap_rad);
  const RunResult held = run(steadyYaml("", kLimit));
  expectHeldAtBounds(held, kSettledFrom_s);
  // a list of one pair per joint is the same range
  const RunResult listed = run(steadyYaml("", kLimit), {parseOverride("robot.joint_limit=[[-0.3, 0.8], [-0.3, 0.8]]")});
  EXPECT_EQ(last(listed.trajectory, "phi_2_rad"), last(held.trajectory, "phi_2_rad"));
  // per joint: joint 2's lower bound moved to -0.5 moves only joint 2
  const RunResult per = run(steadyYaml("", kLimit), {parseOverride("robot.joint_limit=[[-0.3, 0.8], [-0.5, 0.8]]")});
  EXPECT_NEAR(last(per.trajectory, "phi_1_rad"), last(held.trajectory, "phi_1_rad"), kSettledTol_rad);
  EXPECT_NEAR(last(per.trajectory, "phi_2_rad"), last(held.trajectory, "phi_2_rad") - 0.2, kSettledTol_rad);
}

TEST(JointLimitRange, StopEnergyPlusKineticEqualsWorkIn) {
  // no ground: friction takes nothing, so the work of the joint torques is the
  // kinetic energy gained plus what the stops took (spring held + damper lost)
  for (const auto& [yaml, ov] :
       {std::pair{steadyYaml("", kLimit), std::vector<Override>{}},
        // moving at the end: a 6-link torque wave hitting a 0.4 rad stop again and again
        std::pair{steadyYaml("", kLimit), std::vector<Override>{
                      parseOverride("robot.links=6"), parseOverride("robot.joint_limit=0.4"),
                      parseOverride("gait.omega=3"), parseOverride("gait.tau_max=0.05"),
                      parseOverride("robot.joint_limit_damping=0.02")}}}) {
    const RunResult r = run(yaml, ov);
    const Table& T = r.trajectory;
    const double stop = last(T, "joint_limit_energy_J");
    const double dke = last(T, "kinetic_energy_J") - T.at(0, T.column("kinetic_energy_J"));
    const double work = r.metrics.energy_net_J;
    EXPECT_GT(colMax(T, "joint_limit_engaged"), 0.0);
    EXPECT_GT(stop, 0.0);
    EXPECT_NEAR(stop + dke, work, kEnergyBalanceRelTol * std::abs(work));
    // summary.json's metric is the trajectory's last value
    EXPECT_EQ(r.metrics.joint_limit_energy_J, stop);
  }
}

TEST(JointLimitRange, HoldsSeriesElasticJointsNotTheirRotors) {
  // the steady torque acts on the rotors; the springs pass it to the joints
  // (rotor, spring and body settle in about 7 s)
  constexpr double kSeaRun_s = 10.0, kSeaSettled_s = 8.0;
  const std::string sea = ", actuators: {type: series_elastic, damping: 0.1}";
  const RunResult free = run(steadyYaml(sea, ""));
  EXPECT_GT(colMax(free.trajectory, "phi_1_rad"), kHi + kOvershootCap_rad);
  const RunResult held = run(steadyYaml(sea, kLimit, kSeaRun_s));
  expectHeldAtBounds(held, kSeaSettled_s);
  // the actuator torque is the rotor's (tau_1_Nm), the spring carries it to the joint
  EXPECT_NEAR(last(held.trajectory, "tau_1_Nm"), kTauMax * std::sin(2.0 * pi / 3.0), kTorqueRoundOff_Nm);
  // the rotor winds on until its spring carries the torque: beta - phi = tau / K (K = 5)
  const double tau = kTauMax * std::sin(2.0 * pi / 3.0);
  EXPECT_NEAR(last(held.trajectory, "beta_1_rad") - last(held.trajectory, "phi_1_rad"), tau / 5.0, kSettledTol_rad);
}

std::string experiment(const std::string& name) {
  std::ifstream in(std::filesystem::path(SNAKESIM_SOURCE_DIR) / "experiments" / name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(JointLimitRange, PneumaticMuscleStopIsTheRobotsJointLimit) {
  const std::string yaml = experiment("paper003_locomotion.yaml");
  const std::vector<Override> short_run = {parseOverride("run.duration=3")};
  auto range = [](const RunResult& r) {
    double lo = 1e300, hi = -1e300;
    for (int j = 1; j <= 5; ++j) {
      lo = std::min(lo, colMin(r.trajectory, "phi_" + std::to_string(j) + "_rad"));
      hi = std::max(hi, colMax(r.trajectory, "phi_" + std::to_string(j) + "_rad"));
    }
    return std::pair{lo, hi};
  };

  // the muscles' +-30 deg (robot.actuators.joint_limit) is the robot's stop: its columns, its energy
  const RunResult own = run(yaml, short_run);
  EXPECT_GE(own.trajectory.column("joint_limit_energy_J"), 0);
  EXPECT_LT(own.trajectory.column("stop_work_J"), 0) << "one stop, not two";
  const auto [lo0, hi0] = range(own);
  EXPECT_GE(lo0, -pi / 6 - kMuscleNear_rad);
  EXPECT_LE(hi0, pi / 6 + kMuscleNear_rad);
  EXPECT_LT(lo0, -pi / 6);  // the muscles drive their joints onto the stop on both sides
  EXPECT_GT(hi0, pi / 6);
  // a tighter, asymmetric robot.joint_limit holds the muscle joints
  constexpr double lo = -0.2, hi = 0.1;
  std::vector<Override> ov = short_run;
  ov.push_back(parseOverride("robot.joint_limit=[-0.2, 0.1]"));
  const RunResult held = run(yaml, ov);
  const auto [lo1, hi1] = range(held);
  ASSERT_LT(lo0, lo - kMuscleNear_rad);  // the muscles' own stop lets them past the tighter range
  ASSERT_GT(hi0, hi + kMuscleNear_rad);
  EXPECT_GE(lo1, lo - kMuscleNear_rad);
  EXPECT_LE(hi1, hi + kMuscleNear_rad);
  EXPECT_LT(lo1, lo);  // engaged on both sides
  EXPECT_GT(hi1, hi);
  EXPECT_GT(held.metrics.joint_limit_energy_J, 0.0);
  // beyond the muscles' own range: refused (their geometry is checked up to it)
  ov.back() = parseOverride("robot.joint_limit=0.6");
  EXPECT_THROW(parseScenario(yaml, "p3.yaml", ov), InputError);
}

}  // namespace
}  // namespace snakesim
