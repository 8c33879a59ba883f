#include "snakesim/metrics/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "snakesim/dynamics/kinematics.hpp"

namespace snakesim {

Vec2 tailToHead(const Model& model, const Data& data) {
  const int head = model.link_body.back();
  const Vec2 tip = data.X_world[head].transformPoint(Vec2(model.link_length.back(), 0.0));
  const Vec2 tail = data.X_world[model.link_body.front()].r;
  const Vec2 d = tip - tail;
  return d.norm() > 0.0 ? Vec2(d / d.norm()) : Vec2(Vec2::UnitX());
}

LocomotionSample locomotionSample(const Model& model, const Data& data) { return locomotionSample(model, data, {}); }

LocomotionSample locomotionSample(const Model& model, const Data& data, std::span<const JointActuatorRef> actuators) {
  LocomotionSample s;
  s.com = centerOfMass(model, data);
  for (int j = 0; j < model.njoint(); ++j) {
    // the actuator's own dof: the rotor of a series elastic actuator, else the joint
    const int d = model.actuatorDof(j);
    double tau = data.qfrc_actuator[d];
    double power = tau * data.v[d];
    if (!actuators.empty()) {
      // actuator force elements (muscles) act about the joint itself:
      // power tau_m phi_i' (paper 003: eq 38's moment times the joint rate = sum F (-d'))
      double tau_m = 0.0;
      for (const JointActuatorRef& a : actuators) tau_m += a.element->actuatorTorque(model, data, a.act_offset, j);
      tau += tau_m;
      power += tau_m * data.v[model.joint_dof[j]];
    }
    // paper 001 eq 27 integrand |u_i phi_i'|, and the net power u_i phi_i'
    s.power_abs += std::abs(power);
    s.power_net += power;
    // paper 002 eq 14 as printed: tau_i times the absolute rate of link i (signed)
    s.power_printed += tau * data.V[model.link_body[j]][0];
    // paper 004 eq 13: square-sum of torques
    s.tau_sq += tau * tau;
  }
  // normal-direction slip: mean over links of |v_n| at the CoM
  for (int i = 0; i < model.nlink; ++i) s.slip += std::abs(comVelocityBody(model, data, model.link_body[i]).y());
  s.slip /= model.nlink;
  return s;
}

MetricsAccumulator::MetricsAccumulator(const LocomotionSample& s0, double t0, const Vec2& forward,
                                       std::optional<double> period)
    : t0_(t0), t_prev_(t0), prev_(s0), period_(period) {
  m_.com_start_m = s0.com;
  m_.forward_direction = forward.normalized();
}

MetricsAccumulator::MetricsAccumulator(const Model& model, const Data& data0, std::optional<Vec2> forward,
                                       std::optional<double> period)
    : MetricsAccumulator(locomotionSample(model, data0), data0.time,
                         forward ? Vec2(forward->normalized()) : tailToHead(model, data0), period) {}

void MetricsAccumulator::update(double t, const LocomotionSample& s) {
  const double h = t - t_prev_;
  // trapezoidal rule over the step
  const double de_abs = 0.5 * h * (s.power_abs + prev_.power_abs);
  e_abs_ += de_abs;
  e_net_ += 0.5 * h * (s.power_net + prev_.power_net);
  e_printed_ += 0.5 * h * (s.power_printed + prev_.power_printed);
  tau_sq_int_ += 0.5 * h * (s.tau_sq + prev_.tau_sq);
  slip_int_ += 0.5 * h * (s.slip + prev_.slip);
  // energy at the end of each whole gait cycle (linear within the step)
  if (period_ && *period_ > 0.0) {
    // a cycle boundary within 1e-9 of a period counts as reached (round-off)
    // (whole cycles counted from the start of the run, t0)
    while (h > 0.0 && t >= t0_ + (cycles_ + 1) * *period_ - 1e-9 * *period_) {
      const double t_cycle = std::min(t, t0_ + (cycles_ + 1) * *period_);
      const double frac = std::clamp((t_cycle - t_prev_) / h, 0.0, 1.0);
      prev_cycle_energy_ = cycle_energy_;
      prev_cycle_time_ = cycle_time_;
      cycle_energy_ = e_abs_ - de_abs + frac * de_abs;
      cycle_time_ = t_cycle - t0_;
      ++cycles_;
    }
  }
  t_prev_ = t;
  prev_ = s;
}

void MetricsAccumulator::selfIntersection(double t, bool crossing) {
  if (crossing_prev_) {
    // trapezoidal rule on the 0/1 indicator between checks
    cross_time_ += 0.5 * (t - t_cross_prev_) * ((*crossing_prev_ ? 1.0 : 0.0) + (crossing ? 1.0 : 0.0));
    if (crossing && !*crossing_prev_) ++cross_events_;
  } else if (crossing) {
    ++cross_events_;
  }
  crossing_prev_ = crossing;
  t_cross_prev_ = t;
}

Metrics MetricsAccumulator::finish(double t, const LocomotionSample& s, double weight) const {
  Metrics m = m_;
  // averages over the run's own duration (it may start at t0 != 0)
  const double T = t - t0_;
  m.duration_s = T;
  m.com_end_m = s.com;
  const Vec2 dp = m.com_end_m - m.com_start_m;
  m.com_displacement_m = dp.norm();
  m.forward_distance_m = dp.dot(m.forward_direction);
  m.energy_abs_J = e_abs_;
  m.energy_net_J = e_net_;
  if (T > 0.0) {
    // paper 001 eq 24
    m.average_speed_m_per_s = m.com_displacement_m / T;
    m.forward_velocity_m_per_s = m.forward_distance_m / T;
    // paper 001 eq 28 over the run
    m.average_power_W = e_abs_ / T;
    m.mean_square_torque_N2m2 = tau_sq_int_ / T;
    m.mean_normal_slip_m_per_s = slip_int_ / T;
  }
  m.gait_cycles = cycles_;
  if (cycles_ > 0 && cycle_time_ > 0.0) m.average_power_cycles_W = cycle_energy_ / cycle_time_;
  // paper 001 eq 28 with T = the last whole gait cycle
  if (cycles_ > 0 && cycle_time_ > prev_cycle_time_)
    m.power_last_cycle_W = (cycle_energy_ - prev_cycle_energy_) / (cycle_time_ - prev_cycle_time_);
  m.normal_slip_distance_m = slip_int_;
  if (m.com_displacement_m > 0.0) {
    // paper 002 eq 14: energy over distance travelled
    m.energy_per_distance_J_per_m = e_abs_ / m.com_displacement_m;
    // paper 002 eq 14, the other two readings: as printed (signed link rates) and net joint work
    m.energy_per_distance_printed_J_per_m = e_printed_ / m.com_displacement_m;
    m.energy_per_distance_net_J_per_m = e_net_ / m.com_displacement_m;
    m.cost_of_transport = e_abs_ / (weight * m.com_displacement_m);
  }
  // paper 004 eq 13, as derived (the extraction lost the formula): distance
  // over the product of the normal slip and the mean square torque
  if (m.normal_slip_distance_m > 0.0 && m.mean_square_torque_N2m2 > 0.0)
    m.locomotive_efficiency = m.com_displacement_m / (m.normal_slip_distance_m * m.mean_square_torque_N2m2);
  if (crossing_prev_) {
    m.self_intersection_events = cross_events_;
    m.self_intersection_time_s = cross_time_;
  }
  return m;
}

std::vector<std::pair<std::string, double>> metricValues(const Metrics& m) {
  return {{"duration_s", m.duration_s},
          {"average_speed_m_per_s", m.average_speed_m_per_s},
          {"forward_velocity_m_per_s", m.forward_velocity_m_per_s},
          {"com_displacement_m", m.com_displacement_m},
          {"forward_distance_m", m.forward_distance_m},
          {"energy_abs_J", m.energy_abs_J},
          {"energy_net_J", m.energy_net_J},
          {"average_power_W", m.average_power_W},
          {"average_power_cycles_W", m.average_power_cycles_W.value_or(std::nan(""))},
          {"power_last_cycle_W", m.power_last_cycle_W.value_or(std::nan(""))},
          {"gait_cycles", static_cast<double>(m.gait_cycles)},
          {"energy_per_distance_J_per_m", m.energy_per_distance_J_per_m},
          {"energy_per_distance_printed_J_per_m", m.energy_per_distance_printed_J_per_m},
          {"energy_per_distance_net_J_per_m", m.energy_per_distance_net_J_per_m},
          {"cost_of_transport", m.cost_of_transport},
          {"mean_square_torque_N2m2", m.mean_square_torque_N2m2},
          {"mean_normal_slip_m_per_s", m.mean_normal_slip_m_per_s},
          {"normal_slip_distance_m", m.normal_slip_distance_m},
          {"locomotive_efficiency", m.locomotive_efficiency},
          {"joint_limit_energy_J", m.joint_limit_energy_J},
          {"self_intersection_events",
           m.self_intersection_events ? static_cast<double>(*m.self_intersection_events) : std::nan("")},
          {"self_intersection_time_s", m.self_intersection_time_s.value_or(std::nan(""))},
          // the flag of a sweep's results.csv: 1 when the body crossed itself at any check
          {"self_intersecting",
           m.self_intersection_events ? (*m.self_intersection_events > 0 ? 1.0 : 0.0) : std::nan("")},
          {"climbed", m.climbed},
          {"climb_time_s", m.climb_time_s},
          {"stuck_time_s", m.stuck_time_s},
          {"climbing_speed_m_per_s", m.climbing_speed_m_per_s}};
}

StairCrossing stairCrossing(const std::vector<double>& t, const std::vector<double>& com_x,
                            const std::vector<double>& tail_x, const StairRule& rule) {
  StairCrossing c;
  if (t.empty()) return c;
  double t_anchor = t[0], x_anchor = com_x[0];
  for (size_t i = 0; i < t.size(); ++i) {
    // climbed: the tail tip past the far edge
    if (!c.climbed && tail_x[i] > rule.x_far) {
      c.climbed = true;
      c.climb_time_s = t[i];
    }
    // a new anchor wherever the CoM has advanced more than stall_advance_m since the last one
    if (com_x[i] > x_anchor + rule.stall_advance_m) {
      t_anchor = t[i];
      x_anchor = com_x[i];
    } else if (std::isnan(c.stuck_time_s) && t[i] - t_anchor >= rule.stall_window_s) {
      c.stuck_time_s = t_anchor;
    }
  }
  return c;
}

}  // namespace snakesim
