#include "snakesim/integrators/sundials.hpp"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace snakesim {

struct StiffOdeSolver::Impl {
  Method method;
  int n;
  IntegratorParams params;
  OdeRhs rhs;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  bool started = false;
  double t = 0.0;
  // copies of SUNDIALS' vectors for the callback (preallocated)
  Eigen::VectorXd x_in, xdot_out;
  std::string last_error;

  // SUNDIALS right-hand side: copy in, evaluate, copy out; exceptions become
  // an unrecoverable RHS failure (-1) with the message kept.
  static int rhsCallback(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->x_in = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y), self->n);
      self->rhs(t, self->x_in, self->xdot_out);
      if (!self->xdot_out.allFinite()) return 1;  // recoverable: SUNDIALS cuts the step
      Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(ydot), self->n) = self->xdot_out;
      return 0;
    } catch (const std::exception& e) {
      self->last_error = e.what();
      return -1;
    }
  }
  // SUNDIALS error messages: kept for the exception, not printed
  static void errHandler(int, const char*, const char* function, char* msg, void* user) {
    static_cast<Impl*>(user)->last_error = fmt::format("{}: {}", function, msg);
  }

  void check(int flag, const char* what) const {
    if (flag < 0) throw std::runtime_error(fmt::format("sundials {} failed (flag {}){}{}", what, flag,
                                                        last_error.empty() ? "" : ": ", last_error));
  }

  void create(double t0) {
    // solver memory, tolerances, dense Newton with a finite-difference Jacobian
    if (method == Method::kTrBdf2) {
      mem = ARKStepCreate(nullptr, &Impl::rhsCallback, t0, y, ctx);
      if (!mem) throw std::runtime_error("sundials: ARKStepCreate failed");
      check(ARKStepSetErrHandlerFn(mem, &Impl::errHandler, this), "ARKStepSetErrHandlerFn");
      check(ARKStepSetUserData(mem, this), "ARKStepSetUserData");
      check(ARKStepSetTableNum(mem, ARKODE_TRBDF2_3_3_2, ARKODE_ERK_NONE), "ARKStepSetTableNum(TRBDF2_3_3_2)");
      check(ARKStepSStolerances(mem, params.rtol, params.atol), "ARKStepSStolerances");
      check(ARKStepSetLinearSolver(mem, LS, A), "ARKStepSetLinearSolver");
      check(ARKStepSetMaxNumSteps(mem, 1000000), "ARKStepSetMaxNumSteps");
      check(ARKStepSetInitStep(mem, params.dt), "ARKStepSetInitStep");
      check(ARKStepSetMinStep(mem, params.dt_min), "ARKStepSetMinStep");
      if (params.dt_max > 0.0) check(ARKStepSetMaxStep(mem, params.dt_max), "ARKStepSetMaxStep");
    } else {
      mem = CVodeCreate(CV_BDF, ctx);
      if (!mem) throw std::runtime_error("sundials: CVodeCreate failed");
      check(CVodeSetErrHandlerFn(mem, &Impl::errHandler, this), "CVodeSetErrHandlerFn");
      check(CVodeInit(mem, &Impl::rhsCallback, t0, y), "CVodeInit");
      check(CVodeSetUserData(mem, this), "CVodeSetUserData");
      check(CVodeSStolerances(mem, params.rtol, params.atol), "CVodeSStolerances");
      check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
      check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps");
      check(CVodeSetInitStep(mem, params.dt), "CVodeSetInitStep");
      check(CVodeSetMinStep(mem, params.dt_min), "CVodeSetMinStep");
      if (params.dt_max > 0.0) check(CVodeSetMaxStep(mem, params.dt_max), "CVodeSetMaxStep");
    }
  }

  ~Impl() {
    if (mem) {
      if (method == Method::kTrBdf2)
        ARKStepFree(&mem);
      else
        CVodeFree(&mem);
    }
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

StiffOdeSolver::StiffOdeSolver(Method method, int n, const IntegratorParams& params, OdeRhs rhs)
    : impl_(std::make_unique<Impl>()) {
  if (!(params.rtol > 0.0) || !(params.atol > 0.0))
    throw std::invalid_argument(fmt::format("sundials integrators need rtol > 0 and atol > 0 (got {}, {})",
                                            params.rtol, params.atol));
  if (!(params.dt > 0.0)) throw std::invalid_argument("sundials integrators need a first step dt > 0");
  if (n < 1) throw std::invalid_argument("sundials: empty state");
  Impl& s = *impl_;
  s.method = method;
  s.n = n;
  s.params = params;
  s.rhs = std::move(rhs);
  s.x_in = Eigen::VectorXd::Zero(n);
  s.xdot_out = Eigen::VectorXd::Zero(n);
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw std::runtime_error("sundials: SUNContext_Create failed");
  s.y = N_VNew_Serial(n, s.ctx);
  s.A = SUNDenseMatrix(n, n, s.ctx);
  s.LS = SUNLinSol_Dense(s.y, s.A, s.ctx);
  if (!s.y || !s.A || !s.LS) throw std::runtime_error("sundials: could not allocate vectors or the dense solver");
}

StiffOdeSolver::~StiffOdeSolver() = default;

void StiffOdeSolver::reset(double t0, const Eigen::VectorXd& x0) {
  Impl& s = *impl_;
  if (x0.size() != s.n) throw std::invalid_argument("sundials reset: state size differs");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(s.y), s.n) = x0;
  s.last_error.clear();
  if (!s.mem) {
    s.create(t0);
  } else if (s.method == Method::kTrBdf2) {
    s.check(ARKStepReInit(s.mem, nullptr, &Impl::rhsCallback, t0, s.y), "ARKStepReInit");
  } else {
    s.check(CVodeReInit(s.mem, t0, s.y), "CVodeReInit");
  }
  s.t = t0;
  s.started = true;
}

double StiffOdeSolver::step(double t_stop, Eigen::VectorXd& x) {
  Impl& s = *impl_;
  if (!s.started) throw std::logic_error("sundials step before reset");
  realtype tret = s.t;
  // one internal step, never past t_stop (the stop time is cleared once reached)
  if (s.method == Method::kTrBdf2) {
    s.check(ARKStepSetStopTime(s.mem, t_stop), "ARKStepSetStopTime");
    s.check(ARKStepEvolve(s.mem, t_stop, s.y, &tret, ARK_ONE_STEP), "ARKStepEvolve");
  } else {
    s.check(CVodeSetStopTime(s.mem, t_stop), "CVodeSetStopTime");
    s.check(CVode(s.mem, t_stop, s.y, &tret, CV_ONE_STEP), "CVode");
  }
  s.t = tret;
  x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(s.y), s.n);
  return tret;
}

long StiffOdeSolver::rhsEvaluations() const {
  const Impl& s = *impl_;
  if (!s.mem) return 0;
  long nfe = 0, nfi = 0, nls = 0;
  if (s.method == Method::kTrBdf2) {
    ARKStepGetNumRhsEvals(s.mem, &nfe, &nfi);
    ARKStepGetNumLinRhsEvals(s.mem, &nls);
    return nfe + nfi + nls;
  }
  CVodeGetNumRhsEvals(s.mem, &nfe);
  CVodeGetNumLinRhsEvals(s.mem, &nls);
  return nfe + nls;
}

long StiffOdeSolver::errorTestFailures() const {
  const Impl& s = *impl_;
  if (!s.mem) return 0;
  long n = 0;
  if (s.method == Method::kTrBdf2)
    ARKStepGetNumErrTestFails(s.mem, &n);
  else
    CVodeGetNumErrTestFails(s.mem, &n);
  return n;
}

double StiffOdeSolver::time() const { return impl_->t; }

namespace {

// An OdeSystem integrated by SUNDIALS: x = (q, v, act), x' = (v, qacc, act_dot).
class SundialsIntegrator final : public Integrator {
 public:
  SundialsIntegrator(const IntegratorParams& p, const OdeSystem& s)
      : nv_(s.nv()), na_(s.na()), x_(2 * nv_ + na_), x_last_(2 * nv_ + na_),
        solver_(p.type == IntegratorParams::Type::kBdf ? StiffOdeSolver::Method::kBdf
                                                        : StiffOdeSolver::Method::kTrBdf2,
                2 * nv_ + na_, p, [this](double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) { rhs(t, x, xdot); }) {}

  double step(const OdeSystem& system, Data& data, double dt_max) override {
    system_ = &system;
    data_ = &data;
    pack(data, x_);
    // a state the solver did not produce (first call, or set by the caller): restart
    if (!started_ || data.time != t_last_ || x_ != x_last_) {
      solver_.reset(data.time, x_);
      started_ = true;
    }
    const double t0 = data.time;
    const double t = solver_.step(t0 + dt_max, x_);
    // the state and forward()'s outputs at the returned time
    unpack(x_, data);
    data.time = t;
    system.forward(data);
    ++own_evaluations_;
    t_last_ = t;
    x_last_ = x_;
    evaluations_ = solver_.rhsEvaluations() + own_evaluations_;
    rejected_ = solver_.errorTestFailures();
    return t - t0;
  }

 private:
  void pack(const Data& d, Eigen::VectorXd& x) const {
    x.segment(0, nv_) = d.q;
    x.segment(nv_, nv_) = d.v;
    x.segment(2 * nv_, na_) = d.act;
  }
  void unpack(const Eigen::VectorXd& x, Data& d) const {
    d.q = x.segment(0, nv_);
    d.v = x.segment(nv_, nv_);
    d.act = x.segment(2 * nv_, na_);
  }
  // the system right-hand side on the caller's Data
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) {
    unpack(x, *data_);
    data_->time = t;
    system_->forward(*data_);
    xdot.segment(0, nv_) = data_->v;
    xdot.segment(nv_, nv_) = data_->qacc;
    xdot.segment(2 * nv_, na_) = data_->act_dot;
  }

  int nv_, na_;
  Eigen::VectorXd x_, x_last_;
  StiffOdeSolver solver_;
  const OdeSystem* system_ = nullptr;
  Data* data_ = nullptr;
  bool started_ = false;
  double t_last_ = 0.0;
  long own_evaluations_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> makeSundialsIntegrator(const IntegratorParams& params, const OdeSystem& system) {
  return std::make_unique<SundialsIntegrator>(params, system);
}

}  // namespace snakesim
