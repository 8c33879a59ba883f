#pragma once
/// Stiff integration with SUNDIALS 6 (Debian 12: libsundials-dev 6.4.1).
/// Paper 001 used Matlab's ode23tb (TR-BDF2) at rtol = atol = 1e-4.
///  - kTrBdf2: ARKODE's ARKStep, fully implicit with the TR-BDF2 Butcher
///    table ARKODE_TRBDF2_3_3_2 (an ESDIRK, order 2 with an embedded order-3
///    error estimate), Newton iterations on a dense SUNMatrix with a
///    finite-difference Jacobian.
///  - kBdf: CVODE, variable-order BDF (1-5), the same Newton/dense setup.
/// Both step in one-step mode with a stop time, so every step() call returns
/// after one internal step or at the requested time, never beyond it.
#include <functional>
#include <memory>

#include <Eigen/Core>

#include "snakesim/integrators/integrator.hpp"

namespace snakesim {

/// x' = f(t, x); writes xdot (size of x). Must not throw through SUNDIALS:
/// the solver catches exceptions and reports them as an RHS failure.
using OdeRhs = std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot)>;

/// A SUNDIALS solver on a plain ODE (x as one vector), used behind the
/// Integrator subclasses and by tests on closed-form ODEs.
class StiffOdeSolver {
 public:
  enum class Method { kTrBdf2, kBdf };
  /// n: state size; params: rtol, atol (> 0), dt (first step), dt_max (0 = none).
  /// Throws std::invalid_argument on a tolerance <= 0.
  StiffOdeSolver(Method method, int n, const IntegratorParams& params, OdeRhs rhs);
  ~StiffOdeSolver();
  StiffOdeSolver(const StiffOdeSolver&) = delete;
  StiffOdeSolver& operator=(const StiffOdeSolver&) = delete;

  /// (Re)starts at (t0, x0): the next step is a fresh start (order 1, first step dt).
  void reset(double t0, const Eigen::VectorXd& x0);
  /// One internal step, stopping at t_stop if the step would pass it. Writes
  /// the state into x and returns its time. Throws std::runtime_error with
  /// SUNDIALS' flag when the solver fails.
  double step(double t_stop, Eigen::VectorXd& x);
  /// Right-hand-side evaluations, including those of the finite-difference Jacobian.
  long rhsEvaluations() const;
  /// Steps rejected by the error test.
  long errorTestFailures() const;
  double time() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The Integrator for an OdeSystem (created by makeIntegrator for
/// IntegratorParams::Type::kTrBdf2 and kBdf). step(): one internal SUNDIALS
/// step, not beyond dt_max; on exit data holds the state and forward()'s
/// outputs at the returned time. A state changed by the caller between
/// steps restarts the solver.
std::unique_ptr<Integrator> makeSundialsIntegrator(const IntegratorParams& params, const OdeSystem& system);

}  // namespace snakesim
