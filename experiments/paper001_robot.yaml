# Paper 001, the robot-like simulation (Mamba: Figs. 13-16, simulation
# panels): velocity and average power (eq 28) against alpha, omega and delta
# for lateral undulation and eel-like motion. experiments/paper001_run_all.sh
# runs:
#   --grid 'gait.pattern=[lateral_undulation,eel_like]' with
#   --grid gait.alpha=0.0872664626:1.0471975512:0.0872664626    (5..60 deg by 5)
#   --grid gait.omega=0.5235987756:3.6651914292:0.5235987756    (30..210 deg/s by 30)
#   --grid gait.delta=0.1745329252:1.5707963268:0.1745329252    (10..90 deg by 10)
# Power: average_power_cycles_W (eq 28 over whole gait cycles) and
# power_last_cycle_W (eq 28 over the last whole cycle, the steady state) in
# results.csv.
#
# Values the paper gives: n = 9, 2l = 0.18 m, m = 0.8 kg, 2a = 0.11 m,
# 2b = 0.10 m, rho = 1000 kg/m^3, C_f = 0.03, C_D = C_A = C_M = 1, k_p = 20,
# k_d = 5; the coefficients "by the equations of [2]" (here:
# c_t = 0.4453 N s/m, c_n = 9.9 N s/m, mu_n = 1.7106 kg, lambda1 = 5.26e-8
# kg m^2, lambda2 = 1.2024e-3 N m s, lambda3 = 8.116e-5 N m s^2, with
# l = 0.09 m; the nonlinear drag takes c_t and c_n as eq 8 writes it).
# Assumed, with the reason:
#  - the sweep ranges: the paper reports them only as figure axes; these
#    bracket them. The fixed gait values are the captions of Figs. 14-16
#    (omega 120 deg/s and delta 30 deg while alpha varies; alpha 30 deg and
#    delta 30 deg while omega varies; alpha 30 deg while delta varies, the
#    extraction lost that caption's omega: 120 deg/s as in panel a).
#  - 30 s runs and the integrator, as in paper001_complex.yaml.
name: paper001_robot
description: "Paper 001 robot-like case (Mamba): n 9, 2l 0.18 m, m 0.8 kg, elliptic 0.11 x 0.10 m section"

model: full
robot:
  links: 9
  link_length: 0.18          # m, 2l
  link_mass: 0.8             # kg
  link_inertia: rod
  com_offset: center
  plane: horizontal

environment:
  ground: {model: none}
  water:
    geometry: {a: 0.055, b: 0.05, rho: 1000, C_f: 0.03, C_D: 1, C_A: 1, C_M: 1}
    current: [0, 0]

gait:
  type: sinusoid
  pattern: lateral_undulation
  alpha: 0.5235987756        # 30 deg (Figs. 14-16 captions)
  omega: 2.0943951024        # 120 deg/s (Figs. 14-16 captions)
  delta: 0.5235987756        # 30 deg (Figs. 14-16 captions)
  phi0: 0

controller: {type: computed_torque, kp: 20, kd: 5}

# dt_max 1 ms: the energy and torque metrics are sums over the steps, which rtol does not
# control; with the cap every metric is within 1e-6 of RK4 at 1.25e-5 s (without it, at
# rtol 1e-6, 2e-3 off; docs/convergence.md)
integrator: {method: dormand_prince, dt: 1.0e-4, rtol: 1.0e-3, atol: 1.0e-3, dt_max: 1.0e-3}
initial: {pose: [0, 0, 0], joints: reference, base_velocity: zero_momentum}
run: {duration: 30}
output: {rate: 10, forward: initial}
