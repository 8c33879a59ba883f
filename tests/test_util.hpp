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
