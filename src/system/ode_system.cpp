#include "snakesim/system/ode_system.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace snakesim {

std::vector<std::string> standardTrajectoryColumns(int nj) {
  std::vector<std::string> c = {"time_s",   "base_x_m",       "base_y_m",       "base_heading_rad",
                                "com_x_m",  "com_y_m",        "com_vx_m_per_s", "com_vy_m_per_s",
                                "forward_velocity_m_per_s"};
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("phi_{}_rad", i));
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("phi_dot_{}_rad_per_s", i));
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("tau_{}_Nm", i));
  for (int i = 1; i <= nj; ++i) c.push_back(fmt::format("phi_ref_{}_rad", i));
  c.push_back("power_abs_W");
  c.push_back("kinetic_energy_J");
  c.push_back("potential_energy_J");
  return c;
}

void OdeSystem::check(const Data& d) const {
  const auto fit = [](const char* what, Eigen::Index n, int m, const char* size) {
    if (n != m)
      throw std::invalid_argument(
          fmt::format("Data does not belong to this system: {} has {} entries, the system needs {} ({})", what, n, m,
                      size));
  };
  fit("q", d.q.size(), nv(), "nv");
  fit("v", d.v.size(), nv(), "nv");
  fit("qacc", d.qacc.size(), nv(), "nv");
  fit("act", d.act.size(), na(), "na");
  fit("act_dot", d.act_dot.size(), na(), "na");
}

bool prepareState(const OdeSystem& system, Data& data, bool always) {
  if (!always && stageCurrent(data)) return false;
  // simulate()'s start: the right-hand side, then the state is the first accepted one
  system.forward(data);
  if (system.firstBadQuantity(data).empty()) system.acceptStep(data);
  markStageCurrent(data);
  return true;
}

}  // namespace snakesim
