#include "snakesim/environment/ground.hpp"

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

int GroundFriction::numStates(const Model& model) const {
  // paper 004 eq 4 keeps a displacement per link and direction
  return std::holds_alternative<StaticCoulombFriction>(law_) ? 2 * model.nlink : 0;
}

Vec2 GroundFriction::linkForce_L(const Model& model, const Data& data, int link, int act_offset) const {
  const int b = model.link_body[link];
  const Vec2 v_L = comVelocityBody(model, data, b);
  const double m = model.mass[b];
  // normal load on flat horizontal ground: m g
  const double N = m * model.g;
  if (const auto* p = std::get_if<ViscousFriction>(&law_)) return viscousFriction_L(v_L, *p, m);
  if (const auto* p = std::get_if<CoulombFriction>(&law_)) return coulombFriction_L(v_L, *p, N);
  const auto& p = std::get<StaticCoulombFriction>(law_);
  const Vec2 z(data.act[act_offset + 2 * link], data.act[act_offset + 2 * link + 1]);
  return staticCoulombFriction_L(z, v_L, p, N);
}

void GroundFriction::apply(const Model& model, Data& data, int act_offset) const {
  const auto* stat = std::get_if<StaticCoulombFriction>(&law_);
  for (int i = 0; i < model.nlink; ++i) {
    const int b = model.link_body[i];
    // force at the CoM in link axes, as a wrench at the link origin
    const Vec2 F = linkForce_L(model, data, i, act_offset);
    data.f_ext[b] += wrenchAtOrigin(model.com[b], F);
    if (stat) {
      const Vec2 v_L = comVelocityBody(model, data, b);
      const Vec2 z(data.act[act_offset + 2 * i], data.act[act_offset + 2 * i + 1]);
      const Vec2 z_dot = staticCoulombFrictionRate(z, v_L, *stat);
      data.act_dot[act_offset + 2 * i] = z_dot.x();
      data.act_dot[act_offset + 2 * i + 1] = z_dot.y();
    }
  }
}

}  // namespace snakesim
