// The ground models scenario files can name (environment.ground.model).
// Adding one: a friction law with its parameter struct and describe() (its
// own ForceElement, or a GroundFriction alternative) and one line here.
#include "snakesim/environment/ground.hpp"

namespace snakesim {

void describe(Archive&, NoGround&) {}

Registry<GroundEntry>& groundRegistry() {
  static Registry<GroundEntry> registry = [] {
    Registry<GroundEntry> r("ground model");
    GroundEntry none;
    none.tag = NoGround::kTag;
    none.meaning = "no ground friction (a vertical plane's ground is environment.terrain)";
    describeWith<NoGround>(none);
    none.build = [](const std::any&) { return std::unique_ptr<ForceElement>(); };
    r.add(std::move(none));
    r.add(makeGroundEntry<ViscousFriction>("anisotropic viscous friction (paper 002 eq 16)"));
    r.add(makeGroundEntry<CoulombFriction>("anisotropic Coulomb friction with a velocity threshold (paper 002 eq 15)"));
    r.add(makeGroundEntry<StaticCoulombFriction>("Coulomb friction with a static/dynamic transition (paper 004 eq 4)"));
    return r;
  }();
  return registry;
}

}  // namespace snakesim
