#pragma once
/// Integrators behind one interface. The state is (q, v, act) in a Data; the
/// right-hand side is OdeSystem::forward.
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "snakesim/schema/schema.hpp"
#include "snakesim/system/ode_system.hpp"

namespace snakesim {

struct IntegratorParams {
  /// kTrBdf2, kBdf: SUNDIALS ARKODE TR-BDF2 and CVODE BDF (integrators/sundials.hpp).
  enum class Type { kRK4, kSemiImplicitEuler, kDormandPrince, kTrBdf2, kBdf };
  Type type = Type::kRK4;
  double dt = 1e-4;      ///< fixed step, or first step of an adaptive method (s)
  double rtol = 1e-6;    ///< adaptive only
  double atol = 1e-8;    ///< adaptive only
  double dt_min = 1e-12; ///< adaptive only: below this the run fails
  double dt_max = 0.0;   ///< adaptive only; 0 = no limit beyond the output interval
};

std::string integratorName(IntegratorParams::Type type);

/// Whether the method takes steps of the one size dt (rk4, semi_implicit_euler).
bool isFixedStep(IntegratorParams::Type type);

/// Why a fixed-step method's dt cannot be honoured over a run of `duration`
/// (s) with trajectory rows at `output_rate` (Hz; 0 = every step): the output
/// interval 1/output_rate and the duration must each be a whole number of
/// steps, else the run would take shorter steps to land on them (a step
/// larger than the output interval would be cut to it). `key` is the one of
/// output.rate or run.duration the rule is against; empty for adaptive
/// methods and for a step that tiles both.
struct StepGridProblem {
  std::string key;   ///< "output.rate" or "run.duration"
  std::string what;  ///< one sentence naming integrator.dt, the other key and why
};
std::optional<StepGridProblem> fixedStepGridProblem(const IntegratorParams& params, double duration,
                                                    double output_rate);

/// Scenario keys (the `integrator` map).
void describe(Archive& a, IntegratorParams& p);

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// Advances data by at most dt_max (s) and returns the step taken (s). A
  /// fixed-step method takes min(dt, dt_max). data.qacc etc. are left at the
  /// last stage evaluated. Allocates nothing.
  virtual double step(const OdeSystem& system, Data& data, double dt_max) = 0;
  /// Right-hand side evaluations so far.
  long evaluations() const { return evaluations_; }
  /// Steps rejected by error control so far (adaptive methods).
  long rejected() const { return rejected_; }

 protected:
  long evaluations_ = 0;
  long rejected_ = 0;
};

/// Creates an integrator with its workspace sized for `system`.
std::unique_ptr<Integrator> makeIntegrator(const IntegratorParams& params, const OdeSystem& system);

}  // namespace snakesim
