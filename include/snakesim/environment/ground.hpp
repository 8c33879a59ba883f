#pragma once
/// Ground friction on every link of the snake (horizontal plane): normal load
/// m g per link, friction in the link's tangential and normal axes at the CoM.
#include <variant>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/environment/friction.hpp"

namespace snakesim {

using GroundFrictionLaw = std::variant<ViscousFriction, CoulombFriction, StaticCoulombFriction>;

class GroundFriction final : public ForceElement {
 public:
  explicit GroundFriction(GroundFrictionLaw law) : law_(law) {}
  std::string name() const override { return "ground_friction"; }
  int numStates(const Model& model) const override;
  void apply(const Model& model, Data& data, int act_offset) const override;
  const GroundFrictionLaw& law() const { return law_; }

  /// Friction force on link i in link axes (N) for the current data; the same
  /// force apply() adds. Needs forwardKinematics.
  Vec2 linkForce_L(const Model& model, const Data& data, int link, int act_offset) const;

 private:
  GroundFrictionLaw law_;
};

}  // namespace snakesim
