// The gaits scenario files can name (gait.type). Adding a gait: one file
// (its parameter struct, describe() and Gait class, as serpenoid.cpp) and
// one line here.
#include "builtin.hpp"

namespace snakesim {

namespace {

// No gait: every reference is zero.
class NoGaitImpl final : public Gait {
 public:
  NoGaitImpl(const NoGait&, const Model&) {}
  std::string type() const override { return NoGait::kTag; }
  GaitOutput output() const override { return GaitOutput::kNone; }
  void reference(double, JointReference& ref) const override {
    ref.phi.setZero();
    ref.phi_dot.setZero();
    ref.phi_ddot.setZero();
    ref.tau.setZero();
  }
  std::optional<double> period() const override { return std::nullopt; }
};

}  // namespace

void describe(Archive&, NoGait&) {}

GaitEntry noGaitEntry() {
  return makeGaitEntry<NoGait, NoGaitImpl>("no gait: joints held at 0 (or free with open_loop)", GaitOutput::kNone);
}

Registry<GaitEntry>& gaitRegistry() {
  static Registry<GaitEntry> registry = [] {
    Registry<GaitEntry> r("gait type");
    r.add(noGaitEntry());
    r.add(serpenoidGaitEntry());
    r.add(sinusoidGaitEntry());
    r.add(torqueWaveGaitEntry());
    r.add(pedalWaveGaitEntry());
    return r;
  }();
  return registry;
}

std::unique_ptr<Gait> makeGait(const ComponentSpec& spec, const Model& model) {
  const GaitEntry& e = gaitRegistry().at(spec.tag);
  return e.build(spec.params.has_value() ? spec.params : e.make_default(), model);
}

}  // namespace snakesim
