#pragma once
/// Ground friction on every link of the snake (horizontal plane): normal load
/// m g per link, friction in the link's tangential and normal axes at the CoM.
#include <any>
#include <functional>
#include <memory>
#include <variant>

#include "snakesim/environment/force_element.hpp"
#include "snakesim/environment/friction.hpp"
#include "snakesim/schema/registry.hpp"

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

/// No ground friction (environment.ground.model: none).
struct NoGround {
  static constexpr const char* kTag = "none";
};
void describe(Archive& a, NoGround& p);

/// A registered ground model: its keys and the force element it adds
/// (nullptr for none). Ground friction acts on a horizontal plane.
struct GroundEntry : RegistryEntryBase {
  std::function<std::unique_ptr<ForceElement>(const std::any& params)> build;
};

/// The ground models by tag (src/environment/registry.cpp, one line each).
Registry<GroundEntry>& groundRegistry();

/// Makes the entry of friction law P (P::kTag, describe) acting through GroundFriction.
template <class P>
GroundEntry makeGroundEntry(std::string meaning) {
  GroundEntry e;
  e.tag = P::kTag;
  e.meaning = std::move(meaning);
  describeWith<P>(e);
  e.build = [](const std::any& p) -> std::unique_ptr<ForceElement> {
    return std::make_unique<GroundFriction>(std::any_cast<const P&>(p));
  };
  return e;
}

}  // namespace snakesim
