#include "snakesim/system/ode_system.hpp"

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

}  // namespace snakesim
