#include "snakesim/dynamics/control_oriented_001.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "snakesim/integrators/dormand_prince.hpp"
#include "snakesim/integrators/sundials.hpp"

namespace snakesim {

namespace {

void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("control-oriented model: {} must be > 0, got {}", what, v));
}
void requireNonNegative(double v, const char* what) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("control-oriented model: {} must be >= 0, got {}", what, v));
}

}  // namespace

ControlOrientedModel::ControlOrientedModel(const ControlOrientedParams& p) : p_(p) {
  if (p.links < 2) throw std::invalid_argument(fmt::format("control-oriented model: links must be >= 2, got {}", p.links));
  requirePositive(p.l, "l");
  requirePositive(p.m, "m");
  requireNonNegative(p.c_t, "c_t");
  requireNonNegative(p.c_n, "c_n");
  requireNonNegative(p.mu_n, "mu_n");
  requireNonNegative(p.lambda1, "lambda1");
  requireNonNegative(p.lambda2, "lambda2");
  requireNonNegative(p.lambda3, "lambda3");
  requirePositive(p.g, "g");
  if (!std::isfinite(p.gait_scale)) throw std::invalid_argument("control-oriented model: gait_scale must be finite");
  const int N = p.links;
  // paper 001 eq 1: addition and difference matrices, (N-1) x N
  A_ = Eigen::MatrixXd::Zero(N - 1, N);
  D_ = Eigen::MatrixXd::Zero(N - 1, N);
  for (int i = 0; i < N - 1; ++i) {
    A_(i, i) = A_(i, i + 1) = 1.0;
    D_(i, i) = 1.0;
    D_(i, i + 1) = -1.0;
  }
  // D_bar = D^T (D D^T)^-1 (paper 001 after eq 16)
  const Eigen::MatrixXd DDt = D_ * D_.transpose();
  DDt_inv_ = DDt.inverse();
  Dbar_ = D_.transpose() * DDt_inv_;
  ADbar_ = A_ * Dbar_;
  ADt_ = A_ * D_.transpose();
}

Eigen::VectorXd ControlOrientedModel::linkNormalVelocities(const Eigen::VectorXd& x) const {
  const int N = p_.links;
  return Eigen::VectorXd::Constant(N, x[iVn()]) - Dbar_ * x.segment(iVphi(), N - 1);
}

void ControlOrientedModel::rates(const Eigen::VectorXd& x, const Eigen::VectorXd& u_bar, Eigen::VectorXd& xdot,
                                 Eigen::VectorXd* u) const {
  const int N = p_.links;
  const double Nd = N, m = p_.m, cn = p_.c_n, ct = p_.c_t, c_p = cp();
  const auto phi = x.segment(iPhi(), N - 1);
  const auto v_phi = x.segment(iVphi(), N - 1);
  const double theta = x[iTheta()], v_theta = x[iVtheta()], v_t = x[iVt()], v_n = x[iVn()];
  // paper 001 eq 19 constants: k_1 = mu_n / l, k_2 = N m + N mu_n, k_3 = 1 / (N m k_2 - (k_1 e^T phi)^2)
  const double k1 = p_.mu_n / p_.l;
  const double k2 = Nd * m + Nd * p_.mu_n;
  const double s = phi.sum();  // e_bar^T phi
  const double k3 = 1.0 / (Nd * m * k2 - (k1 * s) * (k1 * s));
  const double w_v = phi.dot(ADbar_ * v_phi);  // phi^T A D_bar v_phi
  const double w_a = phi.dot(ADbar_ * u_bar);  // phi^T A D_bar v_phi', v_phi' = u_bar (eq 21)
  // paper 001 eqs 19a-19d
  xdot.segment(iPhi(), N - 1) = v_phi;
  xdot[iTheta()] = v_theta;
  xdot[iPx()] = v_t * std::cos(theta) - v_n * std::sin(theta);
  xdot[iPy()] = v_t * std::sin(theta) + v_n * std::cos(theta);
  // paper 001 eq 21: the joints under eq 20 follow u_bar
  xdot.segment(iVphi(), N - 1) = u_bar;
  // paper 001 eq 19f
  xdot[iVtheta()] = -p_.lambda1 * v_theta / (1.0 + p_.lambda3) +
                    p_.lambda2 * v_t * s / ((Nd - 1.0) * (1.0 + p_.lambda3));
  // paper 001 eq 19g
  const double v_t_dot = k3 * (k1 * 2.0 * c_p * s * s - k2 * ct * Nd) * v_t +
                         k3 * (k2 * 2.0 * c_p * s - k1 * cn * Nd * s) * v_n -
                         k3 * (k2 * k1 * w_a / 2.0 + k2 * c_p * w_v);
  // paper 001 eq 19h (left side garbled in the extraction; derived, see header)
  const double v_n_dot = k3 * (Nd * m * 2.0 * c_p * s - k1 * ct * Nd * s) * v_t +
                         k3 * (k1 * 2.0 * c_p * s * s - Nd * Nd * m * cn) * v_n -
                         s * k3 * (k1 * c_p * w_v + k1 * k1 * w_a / 2.0);
  xdot[iVt()] = v_t_dot;
  xdot[iVn()] = v_n_dot;
  if (u) {
    // paper 001 eq 20: u = k_2/N (D D^T)^-1 (u_bar + c_n N/k_2 phi' - N/k_2 (k_1/2 A D^T v_t' + c_p A D^T v_t) phi)
    *u = (k2 / Nd) * (DDt_inv_ * (u_bar + (cn * Nd / k2) * v_phi -
                                  (Nd / k2) * (0.5 * k1 * v_t_dot + c_p * v_t) * (ADt_ * phi)));
  }
}

Eigen::VectorXd ControlOrientedModel::jointAcceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                                        double v_t_dot) const {
  const int N = p_.links;
  const double Nd = N;
  const auto phi = x.segment(iPhi(), N - 1);
  const auto v_phi = x.segment(iVphi(), N - 1);
  const double k1 = p_.mu_n / p_.l, k2 = Nd * p_.m + Nd * p_.mu_n;
  // paper 001 eq 19e
  return (-p_.c_n * Nd * v_phi + Nd * (0.5 * k1 * v_t_dot + cp() * x[iVt()]) * (ADt_ * phi) +
          Nd * (D_ * D_.transpose()) * u) /
         k2;
}

std::vector<std::string> controlOrientedColumns(const ControlOrientedModel& model) {
  std::vector<std::string> c = standardTrajectoryColumns(model.N() - 1);
  c.push_back("v_t_m_per_s");
  c.push_back("v_n_m_per_s");
  c.push_back("v_theta_rad_per_s");
  return c;
}

namespace {

// The closed loop: gait (eq 22), PD acceleration command (eq 23), rates (eqs 19-21).
class ClosedLoop {
 public:
  ClosedLoop(const ControlOrientedModel& model, const ControlOrientedRun& run)
      : model_(model), run_(run), ref_(), u_bar_(model.N() - 1), u_(model.N() - 1) {
    ref_.resize(model.N() - 1);
  }
  // x' at (t, x); keeps u_bar, u and the reference of that evaluation
  void operator()(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) {
    const int nj = model_.N() - 1;
    sinusoidReference(run_.gait, model_.N(), t, ref_);
    const double sc = model_.params().gait_scale;
    for (int j = 0; j < nj; ++j) {
      // paper 001 eq 23
      u_bar_[j] = pdAccelerationCommand(sc * ref_.phi[j], sc * ref_.phi_dot[j], sc * ref_.phi_ddot[j],
                                        x[model_.iPhi() + j], x[model_.iVphi() + j], run_.controller.kp,
                                        run_.controller.kd);
    }
    model_.rates(x, u_bar_, xdot, &u_);
    ++evaluations;
  }
  const Eigen::VectorXd& u() const { return u_; }
  const JointReference& ref() const { return ref_; }
  long evaluations = 0;

 private:
  const ControlOrientedModel& model_;
  const ControlOrientedRun& run_;
  JointReference ref_;
  Eigen::VectorXd u_bar_, u_;
};

// One stepper per integrator type, on the plain ODE.
class Stepper {
 public:
  virtual ~Stepper() = default;
  // advances (t, x) by at most dt_max; returns the step taken
  virtual double step(double& t, Eigen::VectorXd& x, double dt_max) = 0;
  long rejected = 0;
};

class Rk4Stepper final : public Stepper {
 public:
  Rk4Stepper(ClosedLoop& f, double h, int n) : f_(f), h_(h), k1_(n), k2_(n), k3_(n), k4_(n), xs_(n) {}
  double step(double& t, Eigen::VectorXd& x, double dt_max) override {
    const double h = std::min(h_, dt_max);
    f_(t, x, k1_);
    xs_ = x + 0.5 * h * k1_;
    f_(t + 0.5 * h, xs_, k2_);
    xs_ = x + 0.5 * h * k2_;
    f_(t + 0.5 * h, xs_, k3_);
    xs_ = x + h * k3_;
    f_(t + h, xs_, k4_);
    x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    t += h;
    return h;
  }

 private:
  ClosedLoop& f_;
  double h_;
  Eigen::VectorXd k1_, k2_, k3_, k4_, xs_;
};

class EulerStepper final : public Stepper {
 public:
  EulerStepper(ClosedLoop& f, double h, int n) : f_(f), h_(h), k_(n) {}
  double step(double& t, Eigen::VectorXd& x, double dt_max) override {
    const double h = std::min(h_, dt_max);
    f_(t, x, k_);
    x += h * k_;
    t += h;
    return h;
  }

 private:
  ClosedLoop& f_;
  double h_;
  Eigen::VectorXd k_;
};

// Dormand-Prince 5(4), the System's stepper (integrators/dormand_prince.hpp).
class DopriStepper final : public Stepper {
 public:
  DopriStepper(ClosedLoop& f, const IntegratorParams& p, int n) : f_(f), dp_(p, n), k0_(n) {}
  double step(double& t, Eigen::VectorXd& x, double dt_max) override {
    f_(t, x, k0_);
    const double h = dp_.step(f_, t, x, k0_, dt_max);
    rejected = dp_.rejected();
    return h;
  }

 private:
  ClosedLoop& f_;
  DormandPrinceStepper dp_;
  Eigen::VectorXd k0_;
};

class SundialsStepper final : public Stepper {
 public:
  SundialsStepper(ClosedLoop& f, const IntegratorParams& p, int n, double t0, const Eigen::VectorXd& x0)
      : solver_(p.type == IntegratorParams::Type::kBdf ? StiffOdeSolver::Method::kBdf
                                                        : StiffOdeSolver::Method::kTrBdf2,
                n, p, [&f](double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) { f(t, x, xdot); }) {
    solver_.reset(t0, x0);
  }
  double step(double& t, Eigen::VectorXd& x, double dt_max) override {
    const double t0 = t;
    t = solver_.step(t0 + dt_max, x);
    rejected = solver_.errorTestFailures();
    return t - t0;
  }

 private:
  StiffOdeSolver solver_;
};

// Metrics of simulate() for this model (metrics/metrics.hpp), trapezoidal
// on every step.
struct Accumulator {
  struct Sample { double power_abs = 0, power_net = 0, tau_sq = 0, slip = 0; };
  double e_abs = 0, e_net = 0, tau_sq = 0, slip = 0;
  double cycle_energy = 0, cycle_time = 0;
  int cycles = 0;
  double t_prev = 0;
  Sample prev;
  std::optional<double> period;

  void update(double t_rel, const Sample& s) {
    const double h = t_rel - t_prev;
    const double de = 0.5 * h * (s.power_abs + prev.power_abs);
    e_abs += de;
    e_net += 0.5 * h * (s.power_net + prev.power_net);
    tau_sq += 0.5 * h * (s.tau_sq + prev.tau_sq);
    slip += 0.5 * h * (s.slip + prev.slip);
    // energy at the end of each whole gait cycle (linear within the step)
    if (period && *period > 0.0) {
      while (h > 0.0 && t_rel >= (cycles + 1) * *period - 1e-9 * *period) {
        const double t_cycle = std::min(t_rel, (cycles + 1) * *period);
        const double frac = std::clamp((t_cycle - t_prev) / h, 0.0, 1.0);
        cycle_energy = e_abs - de + frac * de;
        cycle_time = t_cycle;
        ++cycles;
      }
    }
    t_prev = t_rel;
    prev = s;
  }
};

}  // namespace

RunResult simulateControlOriented(const ControlOrientedModel& model, const ControlOrientedRun& run,
                                  const IntegratorParams& ip, const RunOptions& options,
                                  const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (!(ip.dt > 0.0)) throw std::invalid_argument("integrator dt must be > 0");
  if (!(options.duration > 0.0)) throw std::invalid_argument("duration must be > 0");
  const int N = model.N(), nj = N - 1, n = model.size();
  const ControlOrientedParams& P = model.params();
  RunResult result;
  ClosedLoop f(model, run);
  // initial state (eq 18): on the reference, or straight, at rest
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), xdot(n);
  x[model.iPx()] = run.initial_pose[0];
  x[model.iPy()] = run.initial_pose[1];
  x[model.iTheta()] = run.initial_pose[2];
  double t = 0.0;
  if (run.joints_on_reference) {
    JointReference ref;
    ref.resize(nj);
    sinusoidReference(run.gait, N, t, ref);
    x.segment(model.iPhi(), nj) = P.gait_scale * ref.phi;
    x.segment(model.iVphi(), nj) = P.gait_scale * ref.phi_dot;
  }
  const Vec2 fwd = options.forward ? Vec2(options.forward->normalized())
                                   : Vec2(std::cos(run.initial_pose[2]), std::sin(run.initial_pose[2]));
  const Vec2 p0(x[model.iPx()], x[model.iPy()]);

  // one row / one metrics sample at (t, x): evaluates f for u and the reference
  auto sample = [&](double tt, const Eigen::VectorXd& xx) {
    f(tt, xx, xdot);
    Accumulator::Sample s;
    const auto v_phi = xx.segment(model.iVphi(), nj);
    for (int j = 0; j < nj; ++j) {
      // paper 001 eq 27 integrand |u_i phi_i'|
      s.power_abs += std::abs(f.u()[j] * v_phi[j]);
      s.power_net += f.u()[j] * v_phi[j];
      s.tau_sq += f.u()[j] * f.u()[j];
    }
    const Eigen::VectorXd vn = model.linkNormalVelocities(xx);
    s.slip = vn.cwiseAbs().mean();
    return s;
  };
  auto appendRow = [&](double tt, const Eigen::VectorXd& xx, const Accumulator::Sample& s) {
    auto& out = result.trajectory.values;
    const double th = xx[model.iTheta()], vt = xx[model.iVt()], vn = xx[model.iVn()];
    const Vec2 v(vt * std::cos(th) - vn * std::sin(th), vt * std::sin(th) + vn * std::cos(th));
    out.push_back(tt);
    out.push_back(xx[model.iPx()]);
    out.push_back(xx[model.iPy()]);
    out.push_back(th);
    out.push_back(xx[model.iPx()]);
    out.push_back(xx[model.iPy()]);
    out.push_back(v.x());
    out.push_back(v.y());
    out.push_back(v.dot(fwd));
    for (int j = 0; j < nj; ++j) out.push_back(xx[model.iPhi() + j]);
    for (int j = 0; j < nj; ++j) out.push_back(xx[model.iVphi() + j]);
    for (int j = 0; j < nj; ++j) out.push_back(f.u()[j]);
    for (int j = 0; j < nj; ++j) out.push_back(P.gait_scale * f.ref().phi[j]);
    out.push_back(s.power_abs);
    // kinetic energy of the link translations, rigid and added mass
    const Eigen::VectorXd vn_links = model.linkNormalVelocities(xx);
    out.push_back(0.5 * P.m * N * vt * vt + 0.5 * (P.m + P.mu_n) * vn_links.squaredNorm());
    out.push_back(0.0);
    out.push_back(vt);
    out.push_back(vn);
    out.push_back(xx[model.iVtheta()]);
  };
  auto firstBad = [&](const Eigen::VectorXd& xx) -> std::string {
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(xx[i])) return fmt::format("state[{}] = {}", i, xx[i]);
    return "";
  };

  std::unique_ptr<Stepper> stepper;
  switch (ip.type) {
    case IntegratorParams::Type::kRK4: stepper = std::make_unique<Rk4Stepper>(f, ip.dt, n); break;
    case IntegratorParams::Type::kSemiImplicitEuler: stepper = std::make_unique<EulerStepper>(f, ip.dt, n); break;
    case IntegratorParams::Type::kDormandPrince: stepper = std::make_unique<DopriStepper>(f, ip, n); break;
    case IntegratorParams::Type::kTrBdf2:
    case IntegratorParams::Type::kBdf: stepper = std::make_unique<SundialsStepper>(f, ip, n, t, x); break;
  }
  if (!stepper) throw std::invalid_argument("unknown integrator");

  result.trajectory.columns = controlOrientedColumns(model);
  const double out_dt = options.output_rate > 0.0 ? 1.0 / options.output_rate : 0.0;
  const double t_end = options.duration;
  Accumulator acc;
  acc.period = gaitPeriod(run.gait);
  acc.prev = sample(t, x);
  appendRow(t, x, acc.prev);
  long k_out = 1;
  double next_progress = 0.01;
  const double eps = 1e-9 * std::max(1.0, t_end);
  std::string bad = firstBad(x);
  while (bad.empty() && t < t_end - eps) {
    // land exactly on output times and on the end
    double limit = t_end - t;
    if (out_dt > 0.0) limit = std::min(limit, k_out * out_dt - t);
    if (limit <= eps) limit = std::min(t_end - t, out_dt > 0.0 ? out_dt : t_end - t);
    try {
      stepper->step(t, x, limit);
    } catch (const std::exception& e) {
      bad = e.what();
      break;
    }
    ++result.steps;
    bad = firstBad(x);
    if (!bad.empty()) break;
    const Accumulator::Sample s = sample(t, x);
    acc.update(t, s);
    const bool at_end = t >= t_end - eps;
    if (out_dt == 0.0 || t >= k_out * out_dt - eps || at_end) {
      appendRow(t, x, s);
      while (out_dt > 0.0 && k_out * out_dt <= t + eps) ++k_out;
    }
    if (progress && t / t_end >= next_progress) {
      progress(t / t_end);
      next_progress += 0.01;
    }
  }
  result.completed = bad.empty();
  if (!bad.empty()) {
    result.failure_time = t;
    result.failure = fmt::format("run diverged at t = {:.6g} s: {}", t, bad);
  }
  // metrics as metrics/metrics.hpp defines them
  Metrics& m = result.metrics;
  const double T = t;
  m.duration_s = T;
  m.com_start_m = p0;
  m.com_end_m = Vec2(x[model.iPx()], x[model.iPy()]);
  const Vec2 dp = m.com_end_m - m.com_start_m;
  m.com_displacement_m = dp.norm();
  m.forward_direction = fwd;
  m.forward_distance_m = dp.dot(fwd);
  m.energy_abs_J = acc.e_abs;
  m.energy_net_J = acc.e_net;
  if (T > 0.0) {
    // paper 001 eq 24 and eq 28 over the run
    m.average_speed_m_per_s = m.com_displacement_m / T;
    m.forward_velocity_m_per_s = m.forward_distance_m / T;
    m.average_power_W = acc.e_abs / T;
    m.mean_square_torque_N2m2 = acc.tau_sq / T;
    m.mean_normal_slip_m_per_s = acc.slip / T;
  }
  m.gait_cycles = acc.cycles;
  if (acc.cycles > 0 && acc.cycle_time > 0.0) m.average_power_cycles_W = acc.cycle_energy / acc.cycle_time;
  m.normal_slip_distance_m = acc.slip;
  if (m.com_displacement_m > 0.0) {
    m.energy_per_distance_J_per_m = acc.e_abs / m.com_displacement_m;
    m.cost_of_transport = acc.e_abs / (N * P.m * P.g * m.com_displacement_m);
  }
  if (m.normal_slip_distance_m > 0.0 && m.mean_square_torque_N2m2 > 0.0)
    m.locomotive_efficiency = m.com_displacement_m / (m.normal_slip_distance_m * m.mean_square_torque_N2m2);
  result.evaluations = f.evaluations;
  result.rejected = stepper->rejected;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace snakesim
