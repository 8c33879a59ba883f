#pragma once
/// A snakesim chain as a MuJoCo 2.2 model, for benchmarks that compare the two
/// engines on the same robot (crawling on a plane, or swimming).
///
/// The MJCF comes from the library's writer (snakesim/io/mjcf.hpp, the one
/// `snakesim export mjcf` uses), so masses, centres of mass, rotational
/// inertias and lengths are the same by construction, ground friction is one
/// explicit contact pair per link carrying (mu_t, mu_n), and the joints are
/// base_x, base_y, (base_z), base_heading, joint1..joint<n-1>.
///
/// Only for bench/: needs <mujoco/mujoco.h> and libmujoco (bench/CMakeLists.txt
/// links it into every *mujoco*_bench).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "snakesim/control/joint_control.hpp"
#include "snakesim/dynamics/kinematics.hpp"
#include "snakesim/io/mjcf.hpp"
#include "snakesim/model/model.hpp"

namespace snakesim::bench {

/// What the MJCF adds to the snakesim model: contact geometry, friction,
/// integrator and step. Gravity is the model's (model.g along -z).
struct MjcfSnakeOptions {
  double timestep = 1e-4;                   ///< s
  mjtIntegrator integrator = mjINT_EULER;   ///< mjINT_EULER (semi-implicit) or mjINT_RK4
  bool ground = true;                       ///< floor plane + contact pairs + vertical slide
  double mu_t = 0.01;                       ///< friction along the link (pair friction[0])
  double mu_n = 0.55;                       ///< friction across the link (pair friction[1])
  double radius = 0.01;                     ///< capsule radius (m); sets no mass
};

/// The library's MJCF of a snakesim chain with these options.
inline MjcfExport snakeMjcf(const Model& model, const MjcfSnakeOptions& o) {
  if (o.integrator != mjINT_EULER && o.integrator != mjINT_RK4)
    throw std::invalid_argument("snakeMjcf: integrator must be mjINT_EULER or mjINT_RK4");
  MjcfOptions mo;
  mo.name = "snakesim_snake_" + std::to_string(model.nlink);
  mo.timestep = o.timestep;
  mo.integrator = o.integrator == mjINT_RK4 ? MjcfOptions::Integrator::kRK4 : MjcfOptions::Integrator::kEuler;
  mo.floor = o.ground;
  mo.mu_t = o.mu_t;
  mo.mu_n = o.mu_n;
  mo.radius = {o.radius};
  return writeMjcf(model, mo);
}

/// Compiles MJCF text through MuJoCo's virtual file system (nothing on disk).
/// Throws std::runtime_error with MuJoCo's message.
inline mjModel* loadMjcfString(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "snakesim_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("loadMjcfString: could not make a VFS file");
  const int k = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[k], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("mj_loadXML: ") + error);
  return m;
}

/// A MuJoCo model + data of a snakesim chain, with its coordinates mapped to
/// snakesim's: base x, y, heading of the tail link, then joint angles.
class MujocoSnake {
 public:
  MujocoSnake(const Model& model, const MjcfSnakeOptions& options)
      : nlink_(model.nlink), export_(snakeMjcf(model, options)) {
    for (int r : model.rotor_dof)
      if (r >= 0) throw std::invalid_argument("MujocoSnake: rotors are not supported");
    m_ = loadMjcfString(export_.xml);
    d_ = mj_makeData(m_);
    if (!d_) throw std::runtime_error("mj_makeData failed");
    auto adr = [&](const std::string& joint) {
      const int id = mj_name2id(m_, mjOBJ_JOINT, joint.c_str());
      if (id < 0) throw std::runtime_error("MujocoSnake: no joint " + joint);
      return std::pair<int, int>(m_->jnt_qposadr[id], m_->jnt_dofadr[id]);
    };
    for (int k = 0; k < 3; ++k) {
      const auto [qa, da] = adr(export_.joint_name[k]);
      base_qpos_.push_back(qa);
      base_dof_.push_back(da);
    }
    for (int j = 0; j < nlink_ - 1; ++j) {
      const auto [qa, da] = adr(export_.joint_name[model.joint_dof[j]]);
      joint_qpos_.push_back(qa);
      joint_dof_.push_back(da);
    }
    root_body_ = mj_name2id(m_, mjOBJ_BODY, "link0");
  }
  ~MujocoSnake() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoSnake(const MujocoSnake&) = delete;
  MujocoSnake& operator=(const MujocoSnake&) = delete;

  mjModel* model() const { return m_; }
  mjData* data() const { return d_; }
  const std::string& xml() const { return export_.xml; }
  int njoint() const { return nlink_ - 1; }

  /// Sets the state from snakesim's q, v (size nv of a chain without rotors)
  /// and time; the vertical slide starts at rest on the floor. Runs mj_forward.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double time) {
    mj_resetData(m_, d_);
    for (int k = 0; k < 3; ++k) {
      d_->qpos[base_qpos_[k]] = q[k];
      d_->qvel[base_dof_[k]] = v[k];
    }
    for (int j = 0; j < njoint(); ++j) {
      d_->qpos[joint_qpos_[j]] = q[3 + j];
      d_->qvel[joint_dof_[j]] = v[3 + j];
    }
    d_->time = time;
    mj_forward(m_, d_);
  }
  double jointAngle(int j) const { return d_->qpos[joint_qpos_[j]]; }
  double jointRate(int j) const { return d_->qvel[joint_dof_[j]]; }
  double& jointTorque(int j) { return d_->ctrl[j]; }

  /// Torque PD on the joint error (snakesim's kPdTorque law) into ctrl, for
  /// reference phi*, phi*' (njoint). ctrl is held over the step (for RK4: over
  /// its four stages).
  void setPdTorques(const Eigen::VectorXd& phi_ref, const Eigen::VectorXd& phi_dot_ref, double kp, double kd) {
    for (int j = 0; j < njoint(); ++j)
      d_->ctrl[j] = pdTorque(phi_ref[j], phi_dot_ref[j], jointAngle(j), jointRate(j), kp, kd);
  }
  void step() { mj_step(m_, d_); }

  /// Centre of mass of the snake in the plane (m), at the positions of the
  /// last forward pass (mj_step computes it before integrating).
  Vec2 centerOfMass() const { return Vec2(d_->subtree_com[3 * root_body_], d_->subtree_com[3 * root_body_ + 1]); }

  /// Full copy of the physics state (qpos, qvel, act, ctrl, warm start, time),
  /// to restore a warmed-up state before each benchmark batch.
  struct State {
    std::vector<mjtNum> qpos, qvel, act, ctrl, qacc_warmstart;
    double time = 0.0;
  };
  State saveState() const {
    State s;
    s.qpos.assign(d_->qpos, d_->qpos + m_->nq);
    s.qvel.assign(d_->qvel, d_->qvel + m_->nv);
    s.act.assign(d_->act, d_->act + m_->na);
    s.ctrl.assign(d_->ctrl, d_->ctrl + m_->nu);
    s.qacc_warmstart.assign(d_->qacc_warmstart, d_->qacc_warmstart + m_->nv);
    s.time = d_->time;
    return s;
  }
  void restoreState(const State& s) {
    std::copy(s.qpos.begin(), s.qpos.end(), d_->qpos);
    std::copy(s.qvel.begin(), s.qvel.end(), d_->qvel);
    std::copy(s.act.begin(), s.act.end(), d_->act);
    std::copy(s.ctrl.begin(), s.ctrl.end(), d_->ctrl);
    std::copy(s.qacc_warmstart.begin(), s.qacc_warmstart.end(), d_->qacc_warmstart);
    d_->time = s.time;
    mj_forward(m_, d_);
  }
  /// True when qpos and qvel are finite.
  bool finite() const {
    for (int i = 0; i < m_->nq; ++i)
      if (!std::isfinite(d_->qpos[i])) return false;
    for (int i = 0; i < m_->nv; ++i)
      if (!std::isfinite(d_->qvel[i])) return false;
    return true;
  }

 private:
  int nlink_;
  MjcfExport export_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::vector<int> base_qpos_, base_dof_, joint_qpos_, joint_dof_;
  int root_body_ = -1;
};

}  // namespace snakesim::bench
