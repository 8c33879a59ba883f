#pragma once
// Shared helpers for tests: seeded random chains and states.
#include <random>

#include "snakesim/model/data.hpp"
#include "snakesim/model/model.hpp"

namespace snakesim::testutil {

/// A chain of n links with random lengths, masses, inertias and CoM offsets.
inline Model randomChain(int n, std::mt19937& rng, Plane plane) {
  std::uniform_real_distribution<double> L(0.05, 0.3), m(0.05, 1.0), r(0.2, 0.8), J(0.5, 2.0);
  SnakeParams p;
  p.links = n;
  p.plane = plane;
  p.length.clear();
  p.mass.clear();
  for (int i = 0; i < n; ++i) {
    p.length.push_back(L(rng));
    p.mass.push_back(m(rng));
    p.com_offset.push_back(r(rng) * p.length.back());
    p.inertia.push_back(J(rng) * p.mass.back() * p.length.back() * p.length.back() / 12.0);
  }
  return buildSnake(p);
}

/// Random q, v, applied torques and external wrenches.
inline void randomState(const Model& model, Data& data, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < model.nv; ++i) {
    data.q[i] = u(rng);
    data.v[i] = u(rng);
    data.qfrc_actuator[i] = model.body_kind[i] == BodyKind::kVirtual ? 0.0 : u(rng);
  }
  for (int i = 0; i < model.nbody; ++i)
    data.f_ext[i] = model.body_kind[i] == BodyKind::kVirtual ? Vec3::Zero() : Vec3(u(rng), u(rng), u(rng));
}

}  // namespace snakesim::testutil

// ---- Helpers for the numerical-verification tests (appended) ---------------
#include <algorithm>
#include <cmath>

#include "snakesim/integrators/integrator.hpp"

namespace snakesim::testutil {

/// Adds a force F_W (world axes, N) at the CoM of body b, plus a moment n
/// (N m), to data.f_ext[b] as the wrench wrenchAtOrigin(com, F_body) in body
/// coordinates. Needs forwardKinematics.
inline void addComForceWorld(const Model& model, Data& data, int b, const Vec2& F_W, double n = 0.0) {
  data.f_ext[b] += wrenchAtOrigin(model.com[b], data.X_world[b].rotateInverse(F_W), n);
}

/// Runs system.forward at the current state, then steps the integrator until
/// data.time reaches t_end exactly (the last step is cut short). Returns the
/// number of steps taken.
inline long integrateTo(const OdeSystem& system, Data& data, Integrator& integrator, double t_end) {
  system.forward(data);
  long steps = 0;
  const double eps = 1e-12 * std::max(1.0, std::abs(t_end));
  while (data.time < t_end - eps) {
    integrator.step(system, data, t_end - data.time);
    system.acceptStep(data);
    ++steps;
  }
  return steps;
}

}  // namespace snakesim::testutil
