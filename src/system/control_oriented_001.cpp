#include "snakesim/system/control_oriented_001.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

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

ControlOrientedSystem::ControlOrientedSystem(const ControlOrientedParams& params, const ControlOrientedRun& run)
    : model_(params), run_(run) {}

Data ControlOrientedSystem::makeData() const { return Data(nv(), na(), model_.N() - 1); }

Eigen::VectorXd ControlOrientedSystem::stateOf(const Data& data) const {
  const int N = model_.N(), nj = N - 1;
  Eigen::VectorXd x(model_.size());
  x.segment(model_.iPhi(), nj) = data.q.head(nj);
  x[model_.iTheta()] = data.q[nj];
  x[model_.iPx()] = data.q[nj + 1];
  x[model_.iPy()] = data.q[nj + 2];
  x.segment(model_.iVphi(), nj) = data.v.head(nj);
  x[model_.iVtheta()] = data.v[nj];
  // (v_t, v_n) = R(theta)^T (V_x, V_y)
  const double th = data.q[nj], c = std::cos(th), s = std::sin(th);
  const double Vx = data.v[nj + 1], Vy = data.v[nj + 2];
  x[model_.iVt()] = c * Vx + s * Vy;
  x[model_.iVn()] = -s * Vx + c * Vy;
  return x;
}

void ControlOrientedSystem::setInitialState(Data& data) const {
  const int nj = model_.N() - 1;
  data.time = 0.0;
  data.q.setZero();
  data.v.setZero();
  // initial state (eq 18): on the reference, or straight, at rest
  data.q[nj] = run_.initial_pose[2];
  data.q[nj + 1] = run_.initial_pose[0];
  data.q[nj + 2] = run_.initial_pose[1];
  if (run_.joints_on_reference) {
    sinusoidReference(run_.gait, model_.N(), 0.0, data.ref);
    data.q.head(nj) = model_.params().gait_scale * data.ref.phi;
    data.v.head(nj) = model_.params().gait_scale * data.ref.phi_dot;
  }
}

void ControlOrientedSystem::forward(Data& data) const {
  const int N = model_.N(), nj = N - 1;
  const Eigen::VectorXd x = stateOf(data);
  // the gait (eq 22) and the PD acceleration command (eq 23)
  sinusoidReference(run_.gait, N, data.time, data.ref);
  const double sc = model_.params().gait_scale;
  Eigen::VectorXd u_bar(nj), u(nj), xdot(model_.size());
  for (int j = 0; j < nj; ++j)
    // paper 001 eq 23
    u_bar[j] = pdAccelerationCommand(sc * data.ref.phi[j], sc * data.ref.phi_dot[j], sc * data.ref.phi_ddot[j],
                                     data.q[j], data.v[j], run_.controller.kp, run_.controller.kd);
  // paper 001 eqs 19-21 and the actuator forces of eq 20
  model_.rates(x, u_bar, xdot, &u);
  data.qacc.head(nj) = xdot.segment(model_.iVphi(), nj);
  data.qacc[nj] = xdot[model_.iVtheta()];
  // (V_x, V_y)' = R (v_t, v_n)' + theta' R' (v_t, v_n): the product rule
  const double th = data.q[nj], c = std::cos(th), s = std::sin(th), w = data.v[nj];
  const double vt_dot = xdot[model_.iVt()], vn_dot = xdot[model_.iVn()];
  data.qacc[nj + 1] = c * vt_dot - s * vn_dot - w * data.v[nj + 2];
  data.qacc[nj + 2] = s * vt_dot + c * vn_dot + w * data.v[nj + 1];
  data.qfrc_actuator.setZero();
  data.qfrc_actuator.head(nj) = u;
}

LocomotionSample ControlOrientedSystem::sample(const Data& data) const {
  const int nj = model_.N() - 1;
  LocomotionSample s;
  s.com = Vec2(data.q[nj + 1], data.q[nj + 2]);
  for (int j = 0; j < nj; ++j) {
    const double u = data.qfrc_actuator[j], v_phi = data.v[j];
    // paper 001 eq 27 integrand |u_i phi_i'|
    s.power_abs += std::abs(u * v_phi);
    s.power_net += u * v_phi;
    s.tau_sq += u * u;
  }
  s.slip = model_.linkNormalVelocities(stateOf(data)).cwiseAbs().mean();
  return s;
}

Vec2 ControlOrientedSystem::initialForward(const Data& data) const {
  const double th = data.q[model_.N() - 1];
  return {std::cos(th), std::sin(th)};
}

void ControlOrientedSystem::appendRow(const Data& data, const Vec2& fwd, std::vector<double>& out) const {
  const int N = model_.N(), nj = N - 1;
  const ControlOrientedParams& P = model_.params();
  const Eigen::VectorXd x = stateOf(data);
  const double th = x[model_.iTheta()], vt = x[model_.iVt()], vn = x[model_.iVn()];
  const Vec2 v(data.v[nj + 1], data.v[nj + 2]);
  out.push_back(data.time);
  out.push_back(x[model_.iPx()]);
  out.push_back(x[model_.iPy()]);
  out.push_back(th);
  out.push_back(x[model_.iPx()]);
  out.push_back(x[model_.iPy()]);
  out.push_back(v.x());
  out.push_back(v.y());
  out.push_back(v.dot(fwd));
  for (int j = 0; j < nj; ++j) out.push_back(x[model_.iPhi() + j]);
  for (int j = 0; j < nj; ++j) out.push_back(x[model_.iVphi() + j]);
  for (int j = 0; j < nj; ++j) out.push_back(data.qfrc_actuator[j]);
  for (int j = 0; j < nj; ++j) out.push_back(P.gait_scale * data.ref.phi[j]);
  out.push_back(sample(data).power_abs);
  // kinetic energy of the link translations, rigid and added mass
  const Eigen::VectorXd vn_links = model_.linkNormalVelocities(x);
  out.push_back(0.5 * P.m * N * vt * vt + 0.5 * (P.m + P.mu_n) * vn_links.squaredNorm());
  out.push_back(0.0);
  out.push_back(vt);
  out.push_back(vn);
  out.push_back(x[model_.iVtheta()]);
}

std::string ControlOrientedSystem::firstBadQuantity(const Data& data) const {
  const Eigen::VectorXd x = stateOf(data);
  for (int i = 0; i < x.size(); ++i)
    if (!soundValue(x[i])) return fmt::format("state[{}] = {}", i, x[i]);
  for (int i = 0; i < data.qacc.size(); ++i)
    if (!std::isfinite(data.qacc[i])) return fmt::format("acceleration[{}] = {}", i, data.qacc[i]);
  return "";
}

void describe(Archive& a, ControlOrientedParams& p) {
  a.number("c_t", p.c_t, Bound::kNonNegative, {"N s/m", "tangential drag (paper 001 Table 2: 0.45)", "paper 001 eq 16"});
  a.number("c_n", p.c_n, Bound::kNonNegative, {"N s/m", "normal drag (paper 001 Table 2: 5)", "paper 001 eq 16"});
  a.number("mu_n", p.mu_n, Bound::kNonNegative, {"kg", "added mass (paper 001 Table 2: 0.4)", "paper 001 eq 15"});
  a.number("lambda1", p.lambda1, Bound::kNonNegative, {"1/s", "lambda~_1, rotational drag", "paper 001 eqs 17, 19f"});
  a.number("lambda2", p.lambda2, Bound::kNonNegative, {"", "lambda~_2, joint-to-turning gain", "paper 001 eq 19f"});
  a.number("lambda3", p.lambda3, Bound::kNonNegative, {"", "lambda~_3, rotational added mass", "paper 001 eqs 17, 19f"});
  std::string l_reading = p.l_reading == ControlOrientedParams::LReading::kLinkLength ? "link_length" : "half_length";
  a.choice("l_reading", l_reading, {"half_length", "link_length"},
           {"", "l of eqs 15-20 from robot.link_length: half of it (Table 1's l, the complex model's; default) or "
                "all of it (Table 2: \"the length of a link\"); docs/reproduction.md runs both",
            "paper 001 Table 2, eqs 15-20"});
  p.l_reading = l_reading == "link_length" ? ControlOrientedParams::LReading::kLinkLength
                                           : ControlOrientedParams::LReading::kHalfLength;
  a.number("gait_scale", p.gait_scale, Bound::kAny,
           {"m/rad", "metres of joint coordinate per rad of the gait (default l = link_length / 2: a joint angle phi "
                     "moves the next link's CoM sideways by about l phi; 1 applies eq 22 unchanged)",
            "paper 001 eq 22"});
}

}  // namespace snakesim
