#include "snakesim/model/data.hpp"

#include <cmath>
#include <cstring>

#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace snakesim {

Data::Data(const Model& model) {
  const int nb = model.nbody;
  const int nv = model.nv;
  q = Eigen::VectorXd::Zero(nv);
  v = Eigen::VectorXd::Zero(nv);
  qfrc_actuator = Eigen::VectorXd::Zero(nv);
  qfrc_passive = Eigen::VectorXd::Zero(nv);
  f_ext.assign(nb, Vec3::Zero());
  X_parent.assign(nb, Transform2{});
  X_world.assign(nb, Transform2{});
  V.assign(nb, Vec3::Zero());
  qacc = Eigen::VectorXd::Zero(nv);
  // M stays empty: crba() sizes it (memory linear in nv on the step path)
  c.assign(nb, Vec3::Zero());
  a.assign(nb, Vec3::Zero());
  IA.assign(nb, Mat3::Zero());
  pA.assign(nb, Vec3::Zero());
  U.assign(nb, Vec3::Zero());
  D_inv = Eigen::VectorXd::Zero(nb);
  u = Eigen::VectorXd::Zero(nb);
  f.assign(nb, Vec3::Zero());
  Ic.assign(nb, Mat3::Zero());
  prescribed.assign(nb, 0);
  ref.resize(model.njoint());
  ref_ctl.resize(model.njoint());
  qacc_cmd = Eigen::VectorXd::Zero(nv);
  tau_hybrid = Eigen::VectorXd::Zero(nv);
  stage.q = Eigen::VectorXd::Zero(nv);
  stage.v = Eigen::VectorXd::Zero(nv);
  resizeAct(model.na);
  resizeMemory(model.nmemory);
}

Data::Data(int nv, int na, int njoint) {
  q = Eigen::VectorXd::Zero(nv);
  v = Eigen::VectorXd::Zero(nv);
  qacc = Eigen::VectorXd::Zero(nv);
  qfrc_actuator = Eigen::VectorXd::Zero(nv);
  qfrc_passive = Eigen::VectorXd::Zero(nv);
  ref.resize(njoint);
  ref_ctl.resize(njoint);
  stage.q = Eigen::VectorXd::Zero(nv);
  stage.v = Eigen::VectorXd::Zero(nv);
  resizeAct(na);
  resizeMemory(0);
}

namespace {

// "what has n entries, the model needs m (size)" when n != m
bool misfit(std::string& out, const char* what, long long n, long long m, const char* size) {
  if (n == m) return false;
  out = fmt::format("{} has {} entries, the model needs {} ({})", what, n, m, size);
  return true;
}

}  // namespace

std::string dataMismatch(const Model& model, const Data& d, bool with_states) {
  std::string out;
  const long long nv = model.nv, nb = model.nbody, nj = model.njoint();
  const auto n = [](const auto& a) { return static_cast<long long>(a.size()); };
  // state, inputs and stage outputs sized nv
  const std::pair<const char*, const Eigen::VectorXd*> by_nv[] = {
      {"q", &d.q},           {"v", &d.v},
      {"qacc", &d.qacc},     {"qfrc_actuator", &d.qfrc_actuator},
      {"qfrc_passive", &d.qfrc_passive}, {"qacc_cmd", &d.qacc_cmd},
      {"tau_hybrid", &d.tau_hybrid},     {"stage.q", &d.stage.q},
      {"stage.v", &d.stage.v}};
  for (const auto& [name, a] : by_nv)
    if (misfit(out, name, n(*a), nv, "nv")) return out;
  // body arrays and workspace sized nbody
  if (misfit(out, "f_ext", n(d.f_ext), nb, "nbody") || misfit(out, "X_parent", n(d.X_parent), nb, "nbody") ||
      misfit(out, "X_world", n(d.X_world), nb, "nbody") || misfit(out, "V", n(d.V), nb, "nbody") ||
      misfit(out, "c", n(d.c), nb, "nbody") || misfit(out, "a", n(d.a), nb, "nbody") ||
      misfit(out, "IA", n(d.IA), nb, "nbody") || misfit(out, "pA", n(d.pA), nb, "nbody") ||
      misfit(out, "U", n(d.U), nb, "nbody") || misfit(out, "D_inv", n(d.D_inv), nb, "nbody") ||
      misfit(out, "u", n(d.u), nb, "nbody") || misfit(out, "f", n(d.f), nb, "nbody") ||
      misfit(out, "Ic", n(d.Ic), nb, "nbody") || misfit(out, "prescribed", n(d.prescribed), nb, "nbody"))
    return out;
  // the joint references sized njoint
  for (const auto* r : {&d.ref, &d.ref_ctl}) {
    const char* which = r == &d.ref ? "ref" : "ref_ctl";
    const std::pair<const char*, const Eigen::VectorXd*> parts[] = {
        {"phi", &r->phi}, {"phi_dot", &r->phi_dot}, {"phi_ddot", &r->phi_ddot}, {"tau", &r->tau}};
    for (const auto& [name, a] : parts)
      if (n(*a) != nj) return fmt::format("{}.{} has {} entries, the model needs {} (njoint)", which, name, n(*a), nj);
  }
  // the mass matrix: empty until crba() sizes it nv x nv
  if (d.M.size() != 0 && (d.M.rows() != nv || d.M.cols() != nv))
    return fmt::format("M is {} x {}, the model needs {} x {} (nv) or empty", d.M.rows(), d.M.cols(), nv, nv);
  if (!with_states) return out;
  // the force elements' and controller's states
  const long long na = model.na, nm = model.nmemory;
  if (misfit(out, "act", n(d.act), na, "na") || misfit(out, "act_dot", n(d.act_dot), na, "na") ||
      misfit(out, "stage.act", n(d.stage.act), na, "na") || misfit(out, "memory", n(d.memory), nm, "nmemory") ||
      misfit(out, "stage.memory", n(d.stage.memory), nm, "nmemory"))
    return out;
  return out;
}

void check(const Model& model, const Data& data) {
  if (std::string why = dataMismatch(model, data); !why.empty())
    throw std::invalid_argument("Data does not fit the model: " + why);
}

void checkDynamics(const Model& model, const Data& data) {
  if (std::string why = dataMismatch(model, data, false); !why.empty())
    throw std::invalid_argument("Data does not fit the model: " + why);
}

namespace {

// equal sizes and equal bits (NaN memory entries, -0.0 != 0.0: a conservative "changed")
bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0);
}

}  // namespace

bool stageCurrent(const Data& d) {
  return d.stage.valid && std::memcmp(&d.stage.time, &d.time, sizeof(double)) == 0 && sameBits(d.stage.q, d.q) &&
         sameBits(d.stage.v, d.v) && sameBits(d.stage.act, d.act) && sameBits(d.stage.memory, d.memory);
}

void markStageCurrent(Data& d) {
  d.stage.time = d.time;
  d.stage.q = d.q;
  d.stage.v = d.v;
  d.stage.act = d.act;
  d.stage.memory = d.memory;
  d.stage.serial = 0;
  d.stage.valid = true;
}

void JointReference::resize(int njoint) {
  phi = Eigen::VectorXd::Zero(njoint);
  phi_dot = Eigen::VectorXd::Zero(njoint);
  phi_ddot = Eigen::VectorXd::Zero(njoint);
  tau = Eigen::VectorXd::Zero(njoint);
}

void Data::resizeMemory(int nmemory) {
  memory = Eigen::VectorXd::Constant(nmemory, std::nan(""));
  stage.memory = Eigen::VectorXd::Zero(nmemory);
  stage.valid = false;
}

void Data::resizeAct(int na) {
  act = Eigen::VectorXd::Zero(na);
  act_dot = Eigen::VectorXd::Zero(na);
  stage.act = Eigen::VectorXd::Zero(na);
  stage.valid = false;
}

}  // namespace snakesim
