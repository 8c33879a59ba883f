// Export a scenario's robot as MuJoCo MJCF, load it in MuJoCo and run it there
// from the scenario's initial state; read the state back in snakesim's
// coordinates. Usage: mjcf_example SCENARIO.yaml OUT.xml
#include <cmath>
#include <cstdio>
#include <vector>

#include <mujoco/mujoco.h>

#include "snakesim/io/mjcf.hpp"
#include "snakesim/scenario/scenario.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml OUT.xml\n", argv[0]);
    return 2;
  }
  // 1. the MJCF of the scenario's robot, and what MuJoCo cannot express
  const snakesim::Scenario sc = snakesim::loadScenario(argv[1]);
  const snakesim::MjcfExport ex = snakesim::exportMjcf(sc);
  snakesim::saveMjcf(ex, argv[2]);
  for (const auto& item : ex.unsupported) std::printf("not in %s: %s\n", argv[2], item.c_str());

  // 2. MuJoCo loads the file and starts from keyframe "initial"
  char error[1000] = "";
  mjModel* m = mj_loadXML(argv[2], nullptr, error, sizeof(error));
  if (!m) {
    std::fprintf(stderr, "mj_loadXML: %s\n", error);
    return 1;
  }
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "initial"));

  // 3. half a second with the motors off (ctrl = 0): the snake coasts on its initial rates
  const double duration = 0.5;
  while (d->time < duration - 0.5 * m->opt.timestep) mj_step(m, d);

  // 4. snakesim's q (x, y, tail heading, joint angles, rotor angles) from MuJoCo's qpos
  std::vector<double> q(ex.joint_name.size());
  bool finite = true;
  for (size_t k = 0; k < q.size(); ++k) {
    const int joint = mj_name2id(m, mjOBJ_JOINT, ex.joint_name[k].c_str());
    q[k] = d->qpos[m->jnt_qposadr[joint]] / ex.qpos_scale[k];
    finite = finite && std::isfinite(q[k]);
  }
  std::printf("MuJoCo ran %s for %.2f s: tail at (%.4f, %.4f) m, heading %.4f rad, joint 1 at %.4f rad\n",
              sc.name.c_str(), d->time, q[0], q[1], q[2], q.size() > 3 ? q[3] : 0.0);
  mj_deleteData(d);
  mj_deleteModel(m);
  return finite ? 0 : 1;
}
