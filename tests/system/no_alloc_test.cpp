// "A step allocates nothing" (issue 2 item 2): count heap allocations made
// by integrator steps (System::forward, ABA, friction, gait, control).
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "snakesim/environment/ground.hpp"
#include "snakesim/integrators/integrator.hpp"
#include "snakesim/system/system.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace snakesim {
namespace {

long allocationsDuringSteps(IntegratorParams::Type type, GroundFrictionLaw law, const ComponentSpec& ctrl,
                            const ComponentSpec& gait) {
  SnakeParams p;
  p.links = 8;
  std::vector<std::unique_ptr<ForceElement>> env;
  env.push_back(std::make_unique<GroundFriction>(law));
  const System sys(buildSnake(p), std::move(env), gait, ctrl);
  Data data = sys.makeData();
  sys.setInitialState(data, 0.0, Vec3::Zero(), true, true);
  IntegratorParams ip;
  ip.type = type;
  ip.dt = 1e-3;
  auto integ = makeIntegrator(ip, sys);
  sys.forward(data);
  integ->step(sys, data, 1.0);  // first step outside the count
  const long before = g_allocations.load();
  for (int k = 0; k < 200; ++k) integ->step(sys, data, 1.0);
  return g_allocations.load() - before;
}

TEST(NoAllocation, StepsAllocateNothing) {
  using T = IntegratorParams::Type;
  for (T t : {T::kRK4, T::kSemiImplicitEuler, T::kDormandPrince}) {
    EXPECT_EQ(allocationsDuringSteps(t, CoulombFriction{}, ComputedTorqueControl{}, SerpenoidGait{}), 0)
        << integratorName(t);
    EXPECT_EQ(allocationsDuringSteps(t, ViscousFriction{}, PdTorqueControl{}, SinusoidGait{}), 0) << integratorName(t);
    EXPECT_EQ(allocationsDuringSteps(t, StaticCoulombFriction{}, OpenLoopControl{}, TorqueWaveGait{}), 0)
        << integratorName(t);
  }
}

TEST(NoAllocation, CounterSeesAllocations) {
  // the counter itself works: a vector allocation is counted
  const long before = g_allocations.load();
  std::vector<double>* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 2);
}

}  // namespace
}  // namespace snakesim
