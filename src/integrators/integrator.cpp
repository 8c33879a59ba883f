#include "snakesim/integrators/integrator.hpp"
#include "snakesim/integrators/sundials.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  RK4(const IntegratorParams& p, const System& s)
      : dt_(p.dt), sv_{s.model().nv, s.na()}, x0_(sv_.size()), xs_(sv_.size()), k_(sv_.size()), acc_(sv_.size()) {}

  double step(const System& system, Data& data, double dt_max) override {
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
  void eval(const System& system, Data& data, double t) {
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
  double step(const System& system, Data& data, double dt_max) override {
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

// Dormand-Prince 5(4) with the FSAL property and standard step control
// (Hairer, Norsett, Wanner, Solving ODEs I, sec. II.4 and II.5).
class DormandPrince final : public Integrator {
 public:
  DormandPrince(const IntegratorParams& p, const System& s)
      : p_(p), h_(p.dt), sv_{s.model().nv, s.na()}, x0_(sv_.size()), xs_(sv_.size()), x5_(sv_.size()),
        err_(sv_.size()) {
    for (auto& k : k_) k = Eigen::VectorXd::Zero(sv_.size());
    if (!(p.rtol > 0.0) || !(p.atol > 0.0)) throw std::invalid_argument("dormand_prince needs rtol > 0 and atol > 0");
  }

  double step(const System& system, Data& data, double dt_max) override {
    static constexpr double c[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
    static constexpr double a[7][6] = {
        {},
        {1.0 / 5},
        {3.0 / 40, 9.0 / 40},
        {44.0 / 45, -56.0 / 15, 32.0 / 9},
        {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
        {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
        {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
    // error coefficients: 5th-order b minus embedded 4th-order b*
    static constexpr double e[7] = {71.0 / 57600, 0.0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200,
                                    22.0 / 525, -1.0 / 40};
    const double t0 = data.time;
    sv_.get(data, x0_);
    sv_.rate(data, k_[0]);  // FSAL: the rate at the current state
    for (;;) {
      const double h = std::min(h_, dt_max);
      if (h < p_.dt_min) throw std::runtime_error("dormand_prince: step size fell below dt_min");
      for (int s = 1; s < 7; ++s) {
        xs_ = x0_;
        for (int j = 0; j < s; ++j)
          if (a[s][j] != 0.0) xs_ += h * a[s][j] * k_[j];
        sv_.set(data, xs_);
        data.time = t0 + c[s] * h;
        system.forward(data);
        ++evaluations_;
        sv_.rate(data, k_[s]);
      }
      // stage 7 is at the 5th-order solution x5 (FSAL)
      x5_ = xs_;
      err_.setZero();
      for (int s = 0; s < 7; ++s)
        if (e[s] != 0.0) err_ += h * e[s] * k_[s];
      // RMS of the error scaled by atol + rtol |x|
      double sum = 0.0;
      for (int i = 0; i < err_.size(); ++i) {
        const double sc = p_.atol + p_.rtol * std::max(std::abs(x0_[i]), std::abs(x5_[i]));
        sum += (err_[i] / sc) * (err_[i] / sc);
      }
      const double err = std::sqrt(sum / std::max<Eigen::Index>(1, err_.size()));
      const double factor = err > 0.0 ? std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0) : 5.0;
      if (err <= 1.0 && std::isfinite(err)) {
        // accept: data already holds x5 and its outputs (the last stage)
        data.time = t0 + h;
        if (h >= h_ || factor < 1.0) h_ = h * factor;  // a step cut short by dt_max keeps h_
        if (p_.dt_max > 0.0) h_ = std::min(h_, p_.dt_max);
        return h;
      }
      ++rejected_;
      h_ = h * (std::isfinite(err) ? std::max(0.2, factor) : 0.2);
    }
  }

 private:
  IntegratorParams p_;
  double h_;
  StateVector sv_;
  Eigen::VectorXd x0_, xs_, x5_, err_;
  Eigen::VectorXd k_[7];
};

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const IntegratorParams& params, const System& system) {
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
