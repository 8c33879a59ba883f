#include "snakesim/integrators/integrator.hpp"

#include "snakesim/integrators/dormand_prince.hpp"
#include "snakesim/integrators/sundials.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

std::string integratorName(IntegratorParams::Type type) {
  switch (type) {
    case IntegratorParams::Type::kRK4: return "rk4";
    case IntegratorParams::Type::kSemiImplicitEuler: return "semi_implicit_euler";
    case IntegratorParams::Type::kDormandPrince: return "dormand_prince";
    case IntegratorParams::Type::kTrBdf2: return "trbdf2";
    case IntegratorParams::Type::kBdf: return "bdf";
  }
  return "unknown";
}

bool isFixedStep(IntegratorParams::Type type) {
  return type == IntegratorParams::Type::kRK4 || type == IntegratorParams::Type::kSemiImplicitEuler;
}

std::optional<StepGridProblem> fixedStepGridProblem(const IntegratorParams& p, double duration, double output_rate) {
  if (!isFixedStep(p.type) || !(p.dt > 0.0)) return std::nullopt;
  // a span is a whole number of steps within round-off of the ratio
  auto steps = [&](double span) { return span / p.dt; };
  auto whole = [](double r) { return r >= 1.0 - 1e-9 && std::abs(r - std::round(r)) <= 1e-9 * std::max(1.0, r); };
  const std::string method = integratorName(p.type);
  if (output_rate > 0.0) {
    const double interval = 1.0 / output_rate;
    const double r = steps(interval);
    if (r < 1.0 - 1e-9)
      return StepGridProblem{"output.rate",
                             fmt::format("{} step integrator.dt = {} s is longer than the output interval 1/output.rate "
                                         "= {} s: a fixed-step method would cut its steps to {} s to write each row. "
                                         "Set output.rate to at most {} Hz (a whole number of steps per row) or a "
                                         "smaller integrator.dt",
                                         method, p.dt, interval, interval, 1.0 / p.dt)};
    if (!whole(r))
      return StepGridProblem{"output.rate",
                             fmt::format("the output interval 1/output.rate = {} s is {:.6g} steps of integrator.dt "
                                         "= {} s, not a whole number: a fixed-step ({}) run would take shorter steps "
                                         "to land on each row. Choose dt and output.rate so that 1/(rate dt) is a "
                                         "whole number",
                                         interval, r, p.dt, method)};
  }
  if (!whole(steps(duration)))
    return StepGridProblem{"run.duration",
                           fmt::format("run.duration = {} s is {:.6g} steps of integrator.dt = {} s, not a whole "
                                       "number: a fixed-step ({}) run would end on a shorter step. Choose a duration "
                                       "that is a whole number of steps",
                                       duration, steps(duration), p.dt, method)};
  return std::nullopt;
}

void describe(Archive& a, IntegratorParams& p) {
  enumeration(a, "method", p.type,
              {{"rk4", IntegratorParams::Type::kRK4},
               {"semi_implicit_euler", IntegratorParams::Type::kSemiImplicitEuler},
               {"dormand_prince", IntegratorParams::Type::kDormandPrince},
               {"trbdf2", IntegratorParams::Type::kTrBdf2},
               {"bdf", IntegratorParams::Type::kBdf}},
              {"", "fixed-step RK4, symplectic Euler, adaptive Dormand-Prince 5(4), SUNDIALS ARKODE TR-BDF2 "
                   "(paper 001's solver) or CVODE BDF",
               ""});
  a.number("dt", p.dt, Bound::kPositive, {"s", "step (first step of an adaptive method)", ""});
  a.number("rtol", p.rtol, Bound::kPositive, {"", "relative tolerance (adaptive methods)", ""});
  a.number("atol", p.atol, Bound::kPositive, {"", "absolute tolerance (adaptive methods)", ""});
  a.number("dt_min", p.dt_min, Bound::kPositive, {"s", "smallest adaptive step; below it the run fails", ""});
  a.number("dt_max", p.dt_max, Bound::kNonNegative, {"s", "largest adaptive step; 0 = the output interval", ""});
}

namespace {

// State x = (q, v, act) packed in one vector; its rate is (v, qacc, act_dot).
struct StateVector {
  int nv, na;
  void get(const Data& d, Eigen::VectorXd& x) const {
    x.segment(0, nv) = d.q;
    x.segment(nv, nv) = d.v;
    x.segment(2 * nv, na) = d.act;
  }
  void set(Data& d, const Eigen::VectorXd& x) const {
    d.q = x.segment(0, nv);
    d.v = x.segment(nv, nv);
    d.act = x.segment(2 * nv, na);
  }
  void rate(const Data& d, Eigen::VectorXd& k) const {
    k.segment(0, nv) = d.v;
    k.segment(nv, nv) = d.qacc;
    k.segment(2 * nv, na) = d.act_dot;
  }
  int size() const { return 2 * nv + na; }
};

// Classical fourth-order Runge-Kutta. On entry and exit data's stage outputs
// are forward() at its state, so k1 is free: 4 evaluations per step.
class RK4 final : public Integrator {
 public:
  RK4(const IntegratorParams& p, const OdeSystem& s)
      : dt_(p.dt), sv_{s.nv(), s.na()}, x0_(sv_.size()), xs_(sv_.size()), k_(sv_.size()), acc_(sv_.size()) {}

  double step(const OdeSystem& system, Data& data, double dt_max) override {
    const double h = std::min(dt_, dt_max);
    const double t0 = data.time;
    sv_.get(data, x0_);
    sv_.rate(data, k_);  // k1
    acc_ = k_;
    // k2 at t + h/2, x0 + h/2 k1
    xs_ = x0_ + 0.5 * h * k_;
    eval(system, data, t0 + 0.5 * h);
    acc_ += 2.0 * k_;
    // k3 at t + h/2, x0 + h/2 k2
    xs_ = x0_ + 0.5 * h * k_;
    eval(system, data, t0 + 0.5 * h);
    acc_ += 2.0 * k_;
    // k4 at t + h, x0 + h k3
    xs_ = x0_ + h * k_;
    eval(system, data, t0 + h);
    acc_ += k_;
    // x1 = x0 + h/6 (k1 + 2 k2 + 2 k3 + k4), then the outputs at x1
    xs_ = x0_ + (h / 6.0) * acc_;
    sv_.set(data, xs_);
    data.time = t0 + h;
    system.forward(data);
    ++evaluations_;
    return h;
  }

 private:
  void eval(const OdeSystem& system, Data& data, double t) {
    sv_.set(data, xs_);
    data.time = t;
    system.forward(data);
    ++evaluations_;
    sv_.rate(data, k_);
  }
  double dt_;
  StateVector sv_;
  Eigen::VectorXd x0_, xs_, k_, acc_;
};

// Semi-implicit (symplectic) Euler: v1 = v0 + h a(q0, v0); q1 = q0 + h v1.
class SemiImplicitEuler final : public Integrator {
 public:
  explicit SemiImplicitEuler(const IntegratorParams& p) : dt_(p.dt) {}
  double step(const OdeSystem& system, Data& data, double dt_max) override {
    const double h = std::min(dt_, dt_max);
    data.v += h * data.qacc;
    data.q += h * data.v;
    data.act += h * data.act_dot;
    data.time += h;
    system.forward(data);
    ++evaluations_;
    return h;
  }

 private:
  double dt_;
};

// Dormand-Prince 5(4) on the packed state; the stages run OdeSystem::forward.
class DormandPrince final : public Integrator {
 public:
  DormandPrince(const IntegratorParams& p, const OdeSystem& s)
      : sv_{s.nv(), s.na()}, dp_(p, sv_.size()), x_(sv_.size()), k0_(sv_.size()) {}

  double step(const OdeSystem& system, Data& data, double dt_max) override {
    double t = data.time;
    sv_.get(data, x_);
    sv_.rate(data, k0_);  // FSAL: the rate at the current state
    auto rhs = [&](double ts, const Eigen::VectorXd& xs, Eigen::VectorXd& k) {
      sv_.set(data, xs);
      data.time = ts;
      system.forward(data);
      ++evaluations_;
      sv_.rate(data, k);
    };
    // data is left at the last stage, which is the new state and its outputs
    const double h = dp_.step(rhs, t, x_, k0_, dt_max);
    data.time = t;
    rejected_ = dp_.rejected();
    return h;
  }

 private:
  StateVector sv_;
  DormandPrinceStepper dp_;
  Eigen::VectorXd x_, k0_;
};

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const IntegratorParams& params, const OdeSystem& system) {
  if (!(params.dt > 0.0)) throw std::invalid_argument("integrator dt must be > 0");
  switch (params.type) {
    case IntegratorParams::Type::kRK4: return std::make_unique<RK4>(params, system);
    case IntegratorParams::Type::kSemiImplicitEuler: return std::make_unique<SemiImplicitEuler>(params);
    case IntegratorParams::Type::kDormandPrince: return std::make_unique<DormandPrince>(params, system);
    case IntegratorParams::Type::kTrBdf2:
    case IntegratorParams::Type::kBdf: return makeSundialsIntegrator(params, system);
  }
  throw std::invalid_argument("unknown integrator");
}

}  // namespace snakesim
